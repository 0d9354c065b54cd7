include(GoogleTest)
# GoogleTest's header and the standard headers nearly every test file
# includes, precompiled once per test program instead of parsed once per file:
# the test programs are most of each build's compile time, and CI makes three
# builds (docs/reliability.md). Forced first into each test file, so a file
# that forgets one of these includes still compiles here; the header checks
# below, which have no precompiled header, are what keep the public headers honest.
set(GF_TEST_PRECOMPILED <gtest/gtest.h> <algorithm> <cmath> <cstdint> <memory> <string> <vector>)
# One test executable per source tree; tests/<layer>/ mirrors lib/src/<layer>/.
set(GF_LIB_TEST_LAYERS core internal scene raycast field sources store viz render study scenes fuzz)
set(GF_LIB_TESTS)
foreach(layer ${GF_LIB_TEST_LAYERS})
  file(GLOB layer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  list(APPEND GF_LIB_TESTS ${layer_tests})
endforeach()
# The fuzz driver (tests/fuzz/), shared with the planners' fuzz tests; its
# seeds in fuzz/corpus/<loader>/, its findings kept in fuzz/regressions/.
set(GF_FUZZ_DRIVER fuzz/mutator.cpp fuzz/fuzz_driver.cpp)
set(GF_FUZZ_DEFINITIONS GF_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus"
  GF_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions")
add_executable(guidefield_lib_tests ${GF_LIB_TESTS} test_util.cpp scene_fixtures.cpp ${GF_FUZZ_DRIVER})
target_include_directories(guidefield_lib_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_precompile_headers(guidefield_lib_tests PRIVATE ${GF_TEST_PRECOMPILED})
target_link_libraries(guidefield_lib_tests PRIVATE guidefield guidefield_scenes guidefield_viz guidefield_render guidefield_study
  guidefield_internal gf_warnings GTest::gtest_main
  embree TBB::tbb nlohmann_json::nlohmann_json)
target_compile_definitions(guidefield_lib_tests PRIVATE GF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ${GF_FUZZ_DEFINITIONS})
gtest_discover_tests(guidefield_lib_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "GF_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")

# The command-line tool, run as a user would.
file(GLOB GF_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*_test.cpp)
if(GF_APP_TESTS AND TARGET guidefield_cli)
  add_executable(guidefield_app_tests ${GF_APP_TESTS} test_util.cpp scene_fixtures.cpp)
  target_include_directories(guidefield_app_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_precompile_headers(guidefield_app_tests PRIVATE ${GF_TEST_PRECOMPILED})
  target_link_libraries(guidefield_app_tests PRIVATE guidefield guidefield_cli_support guidefield_internal gf_warnings GTest::gtest_main
    nlohmann_json::nlohmann_json)
  target_compile_definitions(guidefield_app_tests PRIVATE
    GF_CLI_PATH="$<TARGET_FILE:guidefield_cli>")
  add_dependencies(guidefield_app_tests guidefield_cli)
  # A scratch folder of this build's own: other builds' runs on the same machine use theirs.
  gtest_discover_tests(guidefield_app_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "GF_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endif()

# Planners (tests/planners mirrors planners/src).
file(GLOB GF_PLANNER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planners/*_test.cpp)
if(GF_PLANNER_TESTS)
  add_executable(guidefield_planner_tests ${GF_PLANNER_TESTS} test_util.cpp scene_fixtures.cpp ${GF_FUZZ_DRIVER})
  target_compile_definitions(guidefield_planner_tests PRIVATE ${GF_FUZZ_DEFINITIONS})
  target_include_directories(guidefield_planner_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_precompile_headers(guidefield_planner_tests PRIVATE ${GF_TEST_PRECOMPILED})
  target_link_libraries(guidefield_planner_tests PRIVATE guidefield_planners guidefield_experiments
  guidefield_scenes guidefield_internal gf_warnings GTest::gtest_main)
  gtest_discover_tests(guidefield_planner_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "GF_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endif()

# The layering rules of docs/architecture.md, checked on the sources.
add_test(NAME Layout.RulesOfTheArchitectureHold
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.cmake)
# ... and each rule can fail: a tree made to break every one.
add_test(NAME Layout.EveryRuleCatchesItsViolation
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layout/violations -DEXPECT_EVERY_RULE_BROKEN=ON
          -P ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.cmake)

# Every public header compiles on its own: first in its translation unit (and
# twice, for the include guard), warning-free, with only the public include
# directories (lib/include, planners/include: what `cmake --install` installs).
set(GF_HEADER_TUS)
foreach(root ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_SOURCE_DIR}/planners/include)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${root} ${root}/guidefield/*.h)
  foreach(header ${headers})
    string(MAKE_C_IDENTIFIER ${header} name)
    set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_check/${name}.cpp)
    file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"${header}\"\n#include \"${header}\"\n")
    list(APPEND GF_HEADER_TUS ${tu})
  endforeach()
endforeach()
add_library(guidefield_header_check OBJECT ${GF_HEADER_TUS})
target_link_libraries(guidefield_header_check PRIVATE guidefield_experiments guidefield_study guidefield_scenes
  gf_warnings)

# The installed package, used from outside as a library user would
# (tests/cmake_export/): install this build into an empty prefix, configure
# and build a separate project against it with find_package(guidefield), and
# run the example programs it built on a scene made by the installed tool.
set(GF_EXPORT_DIR ${CMAKE_CURRENT_BINARY_DIR}/cmake_export)
set(GF_EXPORT_ARGS -DPREFIX=${GF_EXPORT_DIR}/prefix -DCONSUMER_DIR=${GF_EXPORT_DIR}/consumer
  -DSCENE_DIR=${GF_EXPORT_DIR}/scene)
# cmake_export.<step> runs that step of cmake_export/steps.cmake.
function(gf_export_test step)
  cmake_parse_arguments(arg "" "" "ARGS;SETUP;REQUIRES" ${ARGN})
  add_test(NAME cmake_export.${step} COMMAND ${CMAKE_COMMAND} -DSTEP=${step} ${GF_EXPORT_ARGS} ${arg_ARGS}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/steps.cmake)
  set_tests_properties(cmake_export.${step} PROPERTIES LABELS cmake_export TIMEOUT 900
    FIXTURES_SETUP "${arg_SETUP}" FIXTURES_REQUIRED "${arg_REQUIRES}")
endfunction()
# SANITIZE: a sanitizer build's libraries need the sanitizer's runtime in
# whatever links them, so the consumer is built with the same -fsanitize.
set(GF_EXPORT_TOOLS -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
  -DSANITIZE=${GF_SANITIZE})
gf_export_test(install ARGS -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONFIG=$<CONFIG> SETUP gf_installed)
gf_export_test(configure SETUP gf_consumer_configured REQUIRES gf_installed ARGS ${GF_EXPORT_TOOLS})
gf_export_test(build SETUP gf_consumer REQUIRES gf_consumer_configured)
gf_export_test(scene SETUP gf_scene REQUIRES gf_installed)
gf_export_test(evaluate REQUIRES "gf_consumer;gf_scene")
gf_export_test(evaluate_bad_args REQUIRES "gf_consumer;gf_scene")
# Scene 1 on the bathhouse made in memory (evaluate has covered loading a file).
gf_export_test(walk ARGS -DSCENE_DIR= REQUIRES gf_consumer)
# guidefield added to another project with add_subdirectory (configured only).
gf_export_test(subdirectory ARGS ${GF_EXPORT_TOOLS} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DCONSUMER_DIR=${GF_EXPORT_DIR}/subdirectory)
