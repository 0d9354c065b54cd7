# The command-line tool: parses arguments, calls the libraries, draws progress.
add_library(guidefield_cli_support STATIC guidefield/cli_util.cpp guidefield/progress_bar.cpp)
target_include_directories(guidefield_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/guidefield)
target_link_libraries(guidefield_cli_support PUBLIC guidefield PRIVATE guidefield_internal gf_warnings)

add_executable(guidefield_cli guidefield/main.cpp guidefield/commands.cpp guidefield/command_support.cpp
  guidefield/validation_commands.cpp guidefield/import_command.cpp guidefield/simplify_command.cpp)
set_target_properties(guidefield_cli PROPERTIES OUTPUT_NAME guidefield
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(guidefield_cli PRIVATE guidefield_cli_support guidefield guidefield_scenes guidefield_viz guidefield_render
  guidefield_study guidefield_planners guidefield_experiments guidefield_internal gf_warnings CLI11::CLI11
  nlohmann_json::nlohmann_json TBB::tbb)
install(TARGETS guidefield_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
