include(GoogleTest)
# One test executable per source tree; tests/<layer>/ mirrors lib/src/<layer>/.
set(GF_LIB_TEST_LAYERS core internal scene raycast field sources store viz study scenes)
set(GF_LIB_TESTS)
foreach(layer ${GF_LIB_TEST_LAYERS})
  file(GLOB layer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  list(APPEND GF_LIB_TESTS ${layer_tests})
endforeach()
add_executable(guidefield_lib_tests ${GF_LIB_TESTS} test_util.cpp scene_fixtures.cpp)
target_include_directories(guidefield_lib_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(guidefield_lib_tests PRIVATE guidefield guidefield_scenes guidefield_viz guidefield_study
  guidefield_internal gf_warnings GTest::gtest_main
  embree TBB::tbb nlohmann_json::nlohmann_json)
target_compile_definitions(guidefield_lib_tests PRIVATE GF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(guidefield_lib_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "GF_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")

# The command-line tool, run as a user would.
file(GLOB GF_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*_test.cpp)
if(GF_APP_TESTS)
  add_executable(guidefield_app_tests ${GF_APP_TESTS} test_util.cpp)
  target_include_directories(guidefield_app_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(guidefield_app_tests PRIVATE guidefield guidefield_cli_support guidefield_internal gf_warnings GTest::gtest_main
    nlohmann_json::nlohmann_json)
  target_compile_definitions(guidefield_app_tests PRIVATE
    GF_CLI_PATH="$<TARGET_FILE:guidefield_cli>")
  add_dependencies(guidefield_app_tests guidefield_cli)
  gtest_discover_tests(guidefield_app_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "GF_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endif()

# Planners (tests/planners mirrors planners/src).
file(GLOB GF_PLANNER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planners/*_test.cpp)
if(GF_PLANNER_TESTS)
  add_executable(guidefield_planner_tests ${GF_PLANNER_TESTS} test_util.cpp scene_fixtures.cpp)
  target_include_directories(guidefield_planner_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(guidefield_planner_tests PRIVATE guidefield_planners guidefield_experiments
  guidefield_scenes guidefield_internal gf_warnings GTest::gtest_main)
  gtest_discover_tests(guidefield_planner_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "GF_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endif()

# The layering rules of docs/architecture.md, checked on the sources.
add_test(NAME Layout.RulesOfTheArchitectureHold
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.cmake)
