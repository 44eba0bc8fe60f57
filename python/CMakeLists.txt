# The `hairfab` Python module: build/python/hairfab.cpython-*.so, so that
# PYTHONPATH=<build>/python makes `import hairfab` work. One .cpp per area
# (bindings.h), compiled in parallel; the layer libraries are static and
# position independent (cmake/HairfabLayer.cmake).
pybind11_add_module(hairfab_python MODULE NO_EXTRAS
  module.cpp convert.cpp core_types.cpp io_functions.cpp strand_functions.cpp pipelines.cpp
  render_functions.cpp appearance_functions.cpp)
set_target_properties(hairfab_python PROPERTIES
  OUTPUT_NAME hairfab
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(hairfab_python PRIVATE hairfab::io hairfab::strands hairfab::geometry hairfab::printable
                      hairfab::render hairfab::stylize hairfab::mvs hairfab::appearance)
target_compile_definitions(hairfab_python PRIVATE HAIRFAB_VERSION="${PROJECT_VERSION}")
hairfab_target_defaults(hairfab_python)

if(HAIRFAB_BUILD_TESTS)
  # pytest on Debian's interpreter (numpy, pytest, matplotlib), with the
  # module from this build; no cache or bytecode written into the source tree.
  set(python_test_env
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
      "PYTHONDONTWRITEBYTECODE=1"
      "HAIRFAB_SHARED_DATA=${HAIRFAB_SHARED_DATA}"
      "HAIRFAB_README=${PROJECT_SOURCE_DIR}/README.md"
      "MPLBACKEND=Agg")
  set(pytest ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider)
  add_test(NAME python COMMAND ${pytest} ${PROJECT_SOURCE_DIR}/tests/python/test_module.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # The README's ```python blocks under "## Python", run as written.
  add_test(NAME python_readme COMMAND ${pytest} ${PROJECT_SOURCE_DIR}/tests/python/test_readme.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # examples/strand_stats_and_render.py at a small size.
  add_test(NAME python_example COMMAND ${pytest} ${PROJECT_SOURCE_DIR}/tests/python/test_example.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python python_readme python_example PROPERTIES
                       ENVIRONMENT "${python_test_env}" TIMEOUT 900)
endif()
