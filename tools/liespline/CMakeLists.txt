# The `liespline` command-line tool: a small main, one source file per subcommand. The commands
# that read a spline file of any type share loaded_spline.cpp, the one translation unit that
# instantiates the loadable spline types.
if(NOT TARGET liespline::fit)
  message(FATAL_ERROR "the liespline tool needs the fitter (liespline::fit): configure with LIESPLINE_BUILD_CERES=ON "
                      "or LIESPLINE_BUILD_TOOLS=OFF")
endif()
if(NOT TARGET liespline::vision)
  message(FATAL_ERROR "the liespline tool needs the vision layer (liespline::vision: detect, simulate --render): "
                      "configure with LIESPLINE_BUILD_VISION=ON or LIESPLINE_BUILD_TOOLS=OFF")
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(liespline
  main.cpp
  eval_command.cpp
  info_command.cpp
  loaded_spline.cpp
  simulate_command.cpp
  fit_command.cpp
  demo_command.cpp
  calibrate_command.cpp
  detect_command.cpp
  measurement_files.cpp
  simulation_scenario.cpp
  calibration_recording.cpp
  recording_detection.cpp
  rendered_recording.cpp
  image_detection.cpp
  calibration_report.cpp
  calibration_demo.cpp
  plot_script.cpp
  output_file.cpp
  output_paths.cpp
  output_set.cpp
  temporary_files.cpp
  sample_times.cpp)
target_link_libraries(liespline PRIVATE liespline::fit liespline::io liespline::vision CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(liespline PRIVATE LIESPLINE_VERSION="${PROJECT_VERSION}"
  LIESPLINE_SOURCE_PLOTS_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plots/liespline_plots.py")
install(TARGETS liespline RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `demo --plot` and `calibrate --plot` find their figure scripts beside an installed tool: PREFIX/share/liespline/.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plots/liespline_plots.py
                 ${PROJECT_SOURCE_DIR}/tools/plots/liespline_calibration_plots.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/liespline)
