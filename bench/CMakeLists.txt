add_executable(guidefield_bench field_bench.cpp)
set_target_properties(guidefield_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(guidefield_bench PRIVATE guidefield guidefield_scenes guidefield_internal gf_warnings benchmark::benchmark TBB::tbb embree)

add_executable(guidefield_gradient_bench gradient_bench.cpp)
set_target_properties(guidefield_gradient_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(guidefield_gradient_bench PRIVATE guidefield guidefield_scenes gf_warnings benchmark::benchmark)

add_executable(guidefield_planner_bench planner_bench.cpp)
set_target_properties(guidefield_planner_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(guidefield_planner_bench PRIVATE guidefield_planners guidefield guidefield_scenes gf_warnings benchmark::benchmark)

add_executable(guidefield_render_bench render_bench.cpp)
set_target_properties(guidefield_render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(guidefield_render_bench PRIVATE guidefield guidefield_render guidefield_scenes gf_warnings
  benchmark::benchmark TBB::tbb)

# Not a benchmark: writes the synthetic town bench/large_scene.sh measures.
add_executable(guidefield_large_scene large_scene.cpp)
set_target_properties(guidefield_large_scene PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(guidefield_large_scene PRIVATE guidefield gf_warnings)
