add_executable(guidefield_cli
  guidefield/main.cpp
  guidefield/commands.cpp
  guidefield/cli_util.cpp
)
set_target_properties(guidefield_cli PROPERTIES OUTPUT_NAME guidefield
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(guidefield_cli PRIVATE guidefield guidefield_planners gf_warnings CLI11::CLI11
  nlohmann_json::nlohmann_json TBB::tbb)
