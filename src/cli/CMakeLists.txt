file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(hairfab ${cli_sources})
target_link_libraries(hairfab PRIVATE hairfab::io hairfab::strands hairfab::geometry hairfab::printable hairfab::render
                      hairfab::stylize hairfab::mvs hairfab::appearance
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(hairfab PRIVATE HAIRFAB_VERSION="${PROJECT_VERSION}")
hairfab_target_defaults(hairfab)

if(HAIRFAB_BUILD_TESTS)
  add_test(NAME cli COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli_test.sh $<TARGET_FILE:hairfab>
           ${HAIRFAB_SHARED_DATA})
  set_tests_properties(cli PROPERTIES TIMEOUT 600)
  add_test(NAME capture_cli COMMAND bash ${PROJECT_SOURCE_DIR}/tests/capture_cli_test.sh
           $<TARGET_FILE:hairfab> ${HAIRFAB_SHARED_DATA})
  set_tests_properties(capture_cli PROPERTIES TIMEOUT 600)
  add_test(NAME stylize_cli COMMAND bash ${PROJECT_SOURCE_DIR}/tests/stylize_cli_test.sh
           $<TARGET_FILE:hairfab> ${HAIRFAB_SHARED_DATA})
  set_tests_properties(stylize_cli PROPERTIES TIMEOUT 600)
  add_test(NAME mvs_cli COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mvs_cli_test.sh
           $<TARGET_FILE:hairfab> ${HAIRFAB_SHARED_DATA})
  set_tests_properties(mvs_cli PROPERTIES TIMEOUT 600)
  add_test(NAME appearance_cli COMMAND bash ${PROJECT_SOURCE_DIR}/tests/appearance_cli_test.sh
           $<TARGET_FILE:hairfab> ${HAIRFAB_SHARED_DATA})
  set_tests_properties(appearance_cli PROPERTIES TIMEOUT 600)
  # A textured tpose32 capture calibrated by COLMAP's SfM (skips without colmap).
  add_test(NAME colmap_sfm COMMAND bash ${PROJECT_SOURCE_DIR}/tests/colmap_sfm_test.sh
           $<TARGET_FILE:hairfab> ${HAIRFAB_SHARED_DATA})
  set_tests_properties(colmap_sfm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  # The README's CLI tour, line by line, as a new user runs it.
  add_test(NAME readme_tour COMMAND bash ${PROJECT_SOURCE_DIR}/tests/readme_tour_test.sh
           $<TARGET_FILE:hairfab> ${PROJECT_SOURCE_DIR}/README.md ${HAIRFAB_SHARED_DATA})
  set_tests_properties(readme_tour PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()
