# hairfab_add_layer(NAME PUBLIC_DEPS a b PRIVATE_DEPS c d)
#
# One static library per layer of DESIGN.md (hairfab::NAME) from every .cpp in
# src/hairfab/NAME that is not a test, and one GoogleTest executable
# (NAME_test, one ctest) from every *_test.cpp beside them.
function(hairfab_add_layer name)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS;TEST_DEPS" ${ARGN})
  set(dir "${CMAKE_CURRENT_SOURCE_DIR}/${name}")
  file(GLOB sources CONFIGURE_DEPENDS "${dir}/*.cpp")
  file(GLOB tests CONFIGURE_DEPENDS "${dir}/*_test.cpp")
  list(REMOVE_ITEM sources ${tests} "")
  add_library(hairfab_${name} STATIC ${sources})
  add_library(hairfab::${name} ALIAS hairfab_${name})
  target_include_directories(hairfab_${name} PUBLIC "${PROJECT_SOURCE_DIR}/src")
  # The Python module (a shared object) links these static libraries.
  set_target_properties(hairfab_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(hairfab_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  hairfab_target_defaults(hairfab_${name})
  if(HAIRFAB_BUILD_TESTS AND tests)
    add_executable(${name}_test ${tests})
    target_link_libraries(${name}_test PRIVATE hairfab_${name} ${ARG_TEST_DEPS}
                          hairfab::testing GTest::gtest GTest::gtest_main)
    hairfab_target_defaults(${name}_test)
    target_compile_definitions(${name}_test PRIVATE
        HAIRFAB_SHARED_DATA="${HAIRFAB_SHARED_DATA}")
    add_test(NAME ${name} COMMAND ${name}_test)
    set_tests_properties(${name} PROPERTIES TIMEOUT 600)
  endif()
endfunction()

function(hairfab_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter
                         # designated initializers of FieldInfo name only what they set
                         -Wno-missing-field-initializers)
  if(HAIRFAB_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
