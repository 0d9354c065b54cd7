# Example programs (see README: Use it as a library). They use only the public
# API, through the same guidefield:: names an installed package gives; a
# separate project builds them against an installed prefix in the test suite
# (tests/cmake_export/).
add_executable(guidefield_example_evaluate evaluate_phi.cpp)
target_link_libraries(guidefield_example_evaluate PRIVATE guidefield::guidefield gf_warnings)

add_executable(guidefield_example_walk walk_scene1.cpp)
target_link_libraries(guidefield_example_walk PRIVATE guidefield::guidefield guidefield::planners guidefield::scenes
  gf_warnings)

set_target_properties(guidefield_example_evaluate guidefield_example_walk PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
