find_package(GTest REQUIRED)
include(GoogleTest)
# Ceres is a test-only dependency of the core tests: ceres::Jet checks that automatic
# differentiation runs through every templated evaluation. The core itself never includes it.
find_package(Ceres REQUIRED)
liespline_native_ceres()

# One executable per test file keeps rebuilds small; each links the core and GoogleTest.
# Tests that read ../shared/data get its path from LIESPLINE_SHARED_DIR and skip without it.
#   liespline_add_test(NAME [libraries...] [LABEL label])
# The CTest label says what a test checks (ctest -L / -LE selects by it); one per test, as
# gtest_discover_tests would read a second one as a property name:
#   numerics      core arithmetic: groups, basis, spline evaluation, Jacobians, simulators
#   scalar_types  numerics of the core's templates over ceres::Jet and float, checked against
#                 their double instantiation, which the numerics tests check (pure fixed-size arithmetic)
#   io            spline files and the dataset readers and writers
#   fit           the Ceres layer and the fitter
#   cli           the command-line tool, run as a program
#   vision        AprilGrid rendering and detection (liespline::vision)
# Tests whose label is in LIESPLINE_TEST_LABELS_NOT_BUILT are neither built nor registered
# (scripts/test leaves scalar_types out of the sanitizer build, and says why).
set(LIESPLINE_TEST_LABELS_NOT_BUILT "" CACHE STRING "Test labels whose test executables are not built")
# The typed tests over spline orders at fewer orders: the lowest and highest of each group, and
# the residual tests at one order per pose model (the test_support headers say which); scripts/test
# sets it for the sanitizer suite, and says why.
option(LIESPLINE_TEST_FEWER_ORDERS "Typed tests over orders at fewer orders (sanitizer suite)" OFF)
# GoogleTest, Ceres and Eigen are parsed once for all test files, as one precompiled header (about
# 3.5 s of every test file's compile time otherwise). A precompiled header is valid only with the
# compile definitions it was built with, so every test links what its host links (Ceres brings
# GFLAGS_IS_A_DLL=0); the liespline headers stay out of it, so that each test file still has to
# include what it uses from the library.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/precompiled_headers_host.cpp "// the host of the tests' precompiled header\n")
add_library(liespline_test_headers OBJECT ${CMAKE_CURRENT_BINARY_DIR}/precompiled_headers_host.cpp)
target_link_libraries(liespline_test_headers PRIVATE liespline::core GTest::gtest Ceres::ceres)
target_precompile_headers(liespline_test_headers PRIVATE <gtest/gtest.h> <ceres/ceres.h> <Eigen/Core> <Eigen/Geometry>
  <random> <string> <vector>)
function(liespline_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LABEL" "")
  if(arg_LABEL IN_LIST LIESPLINE_TEST_LABELS_NOT_BUILT)
    return()
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE liespline::core GTest::gtest_main Ceres::ceres ${arg_UNPARSED_ARGUMENTS})
  target_precompile_headers(${name} REUSE_FROM liespline_test_headers)
  if(LIESPLINE_TEST_FEWER_ORDERS)
    target_compile_definitions(${name} PRIVATE LIESPLINE_TEST_FEWER_ORDERS)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120
    PROPERTIES ENVIRONMENT "LIESPLINE_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared" LABELS "${arg_LABEL}")
endfunction()

liespline_add_test(test_spline LABEL numerics)
liespline_add_test(test_spline_references LABEL numerics)
liespline_add_test(test_pose_splines LABEL numerics)
liespline_add_test(test_spline_jet Ceres::ceres LABEL scalar_types)
# The prior work's product rule (the comparison) lives in bench/baseline, not in the library.
foreach(name IN ITEMS test_spline_references test_spline_jet)
  if(TARGET ${name})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/bench)
  endif()
endforeach()
liespline_add_test(test_spline_api LABEL numerics)
liespline_add_test(test_jacobians LABEL numerics)
liespline_add_test(test_time_jacobians LABEL numerics)
liespline_add_test(test_left_perturbation_jacobians LABEL numerics)
liespline_add_test(test_jacobians_jet Ceres::ceres LABEL scalar_types)
liespline_add_test(test_pose_jacobians LABEL numerics)

# I/O layer (spline files) and the command-line tool.
liespline_add_test(test_io_roundtrip liespline::io LABEL io)
liespline_add_test(test_io_errors liespline::io LABEL io)
liespline_add_test(test_readers liespline::io LABEL io)
liespline_add_test(test_readers_data liespline::io LABEL io)
liespline_add_test(test_readers_layouts liespline::io LABEL io)
liespline_add_test(test_kalibr_camchain liespline::io LABEL io)
liespline_add_test(test_calibration_io liespline::io LABEL io)  # target yaml, corner observations
liespline_add_test(test_groups LABEL numerics)
liespline_add_test(test_groups_scalar_types Ceres::ceres LABEL scalar_types)
liespline_add_test(test_basis LABEL numerics)
liespline_add_test(test_initialisation LABEL numerics)

# Camera-IMU calibration initialisation (calibration/): planar target pose from bearings,
# camera-IMU rotation from angular rates, time offset by cross-correlation.
liespline_add_test(test_calibration_init LABEL numerics)

# Ceres layer: manifolds, cost functions, trajectory estimation.
if(TARGET liespline::ceres)
  liespline_add_test(test_ceres_manifolds liespline::ceres GTest::gmock LABEL fit)
  liespline_add_test(test_residuals liespline::ceres LABEL fit)
  target_include_directories(test_residuals PRIVATE ${PROJECT_SOURCE_DIR}/bench)
  liespline_add_test(test_imu_residuals liespline::ceres LABEL fit)
  liespline_add_test(test_corner_residuals liespline::ceres LABEL fit)
  liespline_add_test(test_residuals_solve liespline::ceres GTest::gmock LABEL fit)
  liespline_add_test(test_segment_batch liespline::ceres LABEL fit)
  # The benchmark's simulated trajectory-estimation experiment (bench/), at reduced size.
  liespline_add_test(test_trajectory_estimation liespline::ceres LABEL fit)
  target_include_directories(test_trajectory_estimation PRIVATE ${PROJECT_SOURCE_DIR}/bench)
endif()
if(TARGET liespline)
  liespline_add_test(test_cli liespline::io LABEL cli)
  target_compile_definitions(test_cli PRIVATE LIESPLINE_CLI_PATH="$<TARGET_FILE:liespline>"
                             LIESPLINE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples/data"
                             LIESPLINE_VERSION="${PROJECT_VERSION}")
  add_dependencies(test_cli liespline)
endif()

# Trajectory fitting (liespline::fit): simulation, bad input, real data.
if(TARGET liespline::fit)
  find_package(nlohmann_json 3.10 REQUIRED)  # test_fitter_input reads report_to_json
  liespline_add_test(test_fit_choice_names liespline::fit LABEL fit)
  liespline_add_test(test_fitter liespline::fit LABEL fit)
  liespline_add_test(test_fitter_input liespline::fit GTest::gmock nlohmann_json::nlohmann_json LABEL fit)
  liespline_add_test(test_fit_real_data liespline::fit LABEL fit)
  liespline_add_test(test_fit_defaults liespline::fit GTest::gmock LABEL fit)
  # The camera-IMU calibration problem on a simulated stereo recording, and its refusals.
  liespline_add_test(test_camera_imu_calibration liespline::fit LABEL fit)
endif()

# Sanitizer and unoptimised builds run 5-20x slower: the fitting tests then fit shorter excerpts
# and smaller problems (each test says which); the checks stay the same.
function(liespline_short_fits_in_slow_builds name)
  if(TARGET ${name} AND (LIESPLINE_SANITIZE OR CMAKE_BUILD_TYPE STREQUAL "Debug"))
    target_compile_definitions(${name} PRIVATE LIESPLINE_SHORT_FITS)
  endif()
endfunction()
liespline_short_fits_in_slow_builds(test_fit_real_data)
liespline_short_fits_in_slow_builds(test_fitter)
liespline_short_fits_in_slow_builds(test_fit_defaults)
liespline_short_fits_in_slow_builds(test_camera_imu_calibration)

# Simulators (header-only) and more end-to-end tests of the tool, one executable per subcommand family.
liespline_add_test(test_simulation LABEL numerics)
liespline_add_test(test_camera_models LABEL numerics)
# Calibration targets (corner numbering) and the calibration motion of the simulator.
liespline_add_test(test_calibration_targets LABEL numerics)
# The calibration recording simulator: corners per camera, IMU and truth (the CSV writer and reader
# from liespline::io check its output).
liespline_add_test(test_calibration_simulator liespline::io LABEL numerics)
if(TARGET liespline)
  find_package(nlohmann_json 3.10 REQUIRED)
  function(liespline_add_cli_test name)
    liespline_add_test(${name} liespline::io nlohmann_json::nlohmann_json ${ARGN} LABEL cli)
    target_compile_definitions(${name} PRIVATE LIESPLINE_CLI_PATH="$<TARGET_FILE:liespline>"
                               LIESPLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${name} liespline)
  endfunction()
  liespline_add_cli_test(test_cli_simulate)
  liespline_add_cli_test(test_cli_simulate_calibration)
  liespline_add_cli_test(test_cli_fit liespline::fit)  # fit_choice_names.hpp
  liespline_add_cli_test(test_cli_demo)
  liespline_add_cli_test(test_cli_readers)
  liespline_add_cli_test(test_cli_outputs liespline::fit)  # FitOptions{}: the defaults --help must show
  # simulate --calibration, then calibrate: the truth within the posterior sigma, the outputs, bad input.
  liespline_add_cli_test(test_cli_calibrate liespline::fit)  # CameraImuCalibrationOptions{}: --help's defaults
  # simulate --calibration --render: the ASL folder, its images detected (liespline::vision's detector).
  liespline_add_cli_test(test_cli_simulate_render liespline::vision)
  liespline_short_fits_in_slow_builds(test_cli_simulate_render)  # a shorter end-to-end recording
  liespline_short_fits_in_slow_builds(test_cli_demo)
  liespline_short_fits_in_slow_builds(test_cli_readers)
  liespline_short_fits_in_slow_builds(test_cli_calibrate)
endif()

# examples/cmake_consumer builds against the installed package (cmake --install to a fresh prefix).
if(TARGET liespline)
  set(consumer_flags "")
  if(LIESPLINE_SANITIZE)
    set(consumer_flags "-fsanitize=${LIESPLINE_SANITIZE} -fno-omit-frame-pointer")
  endif()
  add_test(NAME cmake_consumer COMMAND ${CMAKE_COMMAND}
    -DLIESPLINE_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/cmake_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cmake_consumer
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DCXX_FLAGS=${consumer_flags} -DLINKER_FLAGS=${consumer_flags}
    -DEXPECT_VISION=$<TARGET_EXISTS:liespline_vision>
    -P ${PROJECT_SOURCE_DIR}/examples/cmake_consumer/run_consumer_test.cmake)
  set_tests_properties(cmake_consumer PROPERTIES TIMEOUT 600 LABELS install)
endif()

# The vision layer (liespline::vision): AprilGrid rendering and detection on rendered images.
if(TARGET liespline::vision)
  liespline_add_test(test_vision_aprilgrid liespline::vision LABEL vision)
  liespline_short_fits_in_slow_builds(test_vision_aprilgrid)  # one rendered view per camera model
  liespline_add_test(test_vision_image_noise liespline::vision LABEL vision)
  # Image files and ASL camera folders; the tests write their PNGs with OpenCV's imgcodecs.
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
  liespline_add_test(test_vision_images liespline::vision opencv_core opencv_imgcodecs LABEL vision)
  if(TARGET test_vision_images)
    target_include_directories(test_vision_images SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  endif()
  # `liespline detect` on an ASL folder of rendered images, written as PNG.
  if(TARGET liespline)
    liespline_add_cli_test(test_cli_detect liespline::vision opencv_core opencv_imgcodecs)
    target_include_directories(test_cli_detect SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    liespline_short_fits_in_slow_builds(test_cli_detect)  # fewer rendered views
  endif()
endif()
