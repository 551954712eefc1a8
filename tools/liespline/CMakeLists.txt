# The `liespline` command-line tool: a small main, one source file per subcommand.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(liespline
  main.cpp
  eval_command.cpp
  info_command.cpp
  simulate_command.cpp
  simulation_scenario.cpp
  output_file.cpp
  sample_times.cpp)
target_link_libraries(liespline PRIVATE liespline::io CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(liespline PRIVATE LIESPLINE_VERSION="${PROJECT_VERSION}")
install(TARGETS liespline RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
