# A project that adds guidefield's source tree with add_subdirectory instead
# of installing it (tests/CMakeLists.txt: cmake_export.subdirectory, which
# only configures it, with GoogleTest, Google Benchmark and CLI11 made unfindable).
# guidefield's tests, benchmarks, examples and tool must then be off, and the
# guidefield:: names the same as an installed package's.
cmake_minimum_required(VERSION 3.20)
project(guidefield_parent LANGUAGES CXX)

add_subdirectory(${GF_SOURCE_DIR} guidefield)

foreach(option GF_BUILD_TESTS GF_BUILD_BENCH GF_BUILD_EXAMPLES GF_BUILD_TOOLS)
  if(${option})
    message(FATAL_ERROR "${option} is on in a subdirectory build")
  endif()
endforeach()
foreach(target guidefield_lib_tests guidefield_planner_tests guidefield_bench guidefield_example_walk guidefield_cli)
  if(TARGET ${target})
    message(FATAL_ERROR "${target} is defined in a subdirectory build")
  endif()
endforeach()
foreach(name guidefield planners scenes viz study experiments)
  if(NOT TARGET guidefield::${name})
    message(FATAL_ERROR "guidefield::${name} is missing")
  endif()
endforeach()

add_executable(walk ${GF_SOURCE_DIR}/examples/walk_scene1.cpp)
target_link_libraries(walk PRIVATE guidefield::guidefield guidefield::planners guidefield::scenes)
