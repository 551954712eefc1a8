# Benchmarks (Google Benchmark). Configure a separate Release build:
#   cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DLIESPLINE_BUILD_BENCHMARKS=ON [-DLIESPLINE_NATIVE=ON]
find_package(benchmark REQUIRED)
find_package(Ceres REQUIRED)  # ceres::Jet for the autodiff comparisons; benchmarks only
liespline_native_ceres()

function(liespline_add_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE liespline::core benchmark::benchmark Ceres::ceres ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()
liespline_add_benchmark(bench_evaluation)
liespline_add_benchmark(bench_jacobians)
# The paper's simulated trajectory-estimation experiment (docs/mathematics.md §5.1) on the Ceres
# layer.
if(TARGET liespline::ceres)
  liespline_add_benchmark(bench_trajectory_estimation liespline::ceres)
  # One camera frame's reprojection residuals: analytic (one block per frame, per corner) vs autodiff.
  liespline_add_benchmark(bench_corner_residual liespline::ceres)
endif()
# The C++ side of the Python binding benchmark (bench/run_python_benchmark.sh).
liespline_add_benchmark(bench_python_loop)
# The EuRoC V1_01 full fit through liespline::fit (analytic vs autodiff); skips without the data.
if(TARGET liespline::fit)
  liespline_add_benchmark(bench_euroc_fit liespline::fit)
  target_compile_definitions(bench_euroc_fit PRIVATE LIESPLINE_DEFAULT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endif()
# The paper's camera–IMU calibration experiment (Table 3): the library's own calibration problem
# (an internal header of the fit library, src/optimisation) solved with each differentiation.
if(TARGET liespline::fit)
  liespline_add_benchmark(bench_camera_imu_calibration liespline::fit)
  target_include_directories(bench_camera_imu_calibration PRIVATE ${PROJECT_SOURCE_DIR}/src/optimisation)
endif()
# AprilGrid detection per rendered 512 × 512 frame (liespline::vision), with aruco for comparison.
if(TARGET liespline::vision)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc aruco)
  liespline_add_benchmark(bench_aprilgrid_detection liespline::vision opencv_core opencv_imgproc opencv_aruco)
  target_include_directories(bench_aprilgrid_detection PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_include_directories(bench_aprilgrid_detection SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
