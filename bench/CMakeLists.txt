# Benchmarks of the lower layers link only those, so they build quickly.
set(point_index_bench_layers hairfab::strands)
set(self_intersection_bench_layers hairfab::geometry hairfab::strands)
set(stylize_bench_layers hairfab::stylize)
# The orientation filter bank (Luo et al. 2012 sec. 2) needs only its layer.
set(orient_bench_layers hairfab::orient)
# Bonneel et al. 2009's feature, EMD and search, with cv::EMD as the baseline.
set(appearance_bench_layers hairfab::appearance ${OpenCV_LIBS})

file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(DEFINED ${name}_layers)
    target_link_libraries(${name} PRIVATE ${${name}_layers} benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE hairfab::io hairfab::strands hairfab::printable
                          hairfab::render benchmark::benchmark)
  endif()
  target_compile_definitions(${name} PRIVATE HAIRFAB_SHARED_DATA="${HAIRFAB_SHARED_DATA}")
  hairfab_target_defaults(${name})
endforeach()
target_include_directories(appearance_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The comparison table of docs/printable.md (not a Google Benchmark program).
add_executable(printable_table printable_table.cpp)
target_link_libraries(printable_table PRIVATE hairfab::io hairfab::printable nlohmann_json::nlohmann_json)
target_compile_definitions(printable_table PRIVATE HAIRFAB_SHARED_DATA="${HAIRFAB_SHARED_DATA}")
hairfab_target_defaults(printable_table)

# The evaluation table of docs/stylize.md (not a Google Benchmark program).
add_executable(stylize_table stylize_table.cpp)
target_link_libraries(stylize_table PRIVATE hairfab::io hairfab::printable hairfab::render hairfab::stylize
                      nlohmann_json::nlohmann_json)
target_compile_definitions(stylize_table PRIVATE HAIRFAB_SHARED_DATA="${HAIRFAB_SHARED_DATA}")
target_include_directories(stylize_table PRIVATE "${PROJECT_SOURCE_DIR}/src")
hairfab_target_defaults(stylize_table)

# The evaluation table of docs/appearance.md (not a Google Benchmark program).
add_executable(appearance_table appearance_table.cpp)
target_link_libraries(appearance_table PRIVATE hairfab::io hairfab::appearance nlohmann_json::nlohmann_json)
hairfab_target_defaults(appearance_table)
