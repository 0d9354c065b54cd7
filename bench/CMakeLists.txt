add_executable(guidefield_bench field_bench.cpp)
set_target_properties(guidefield_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(guidefield_bench PRIVATE ${CMAKE_SOURCE_DIR}/lib/src)
target_link_libraries(guidefield_bench PRIVATE guidefield gf_warnings benchmark::benchmark TBB::tbb embree)

add_executable(guidefield_gradient_bench gradient_bench.cpp)
set_target_properties(guidefield_gradient_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(guidefield_gradient_bench PRIVATE guidefield gf_warnings benchmark::benchmark)
