find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# The `conchrc` command: composition of every module. Nothing depends on app/.
add_executable(conchrc
  main.cc
  graph_command.cc
  cell_options.cc
  cell_commands.cc
  run_command.cc
  har_command.cc
)
target_link_libraries(conchrc PRIVATE conchrc::options CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(conchrc PRIVATE conchrc::planning)
target_link_libraries(conchrc PRIVATE conchrc::twin)
target_link_libraries(conchrc PRIVATE conchrc::perception)
target_compile_definitions(conchrc PRIVATE
  CONCHRC_VERSION="${PROJECT_VERSION}"
  CONCHRC_DEFAULT_MODELS_DIR="${CONCHRC_MODELS_DIR}")
