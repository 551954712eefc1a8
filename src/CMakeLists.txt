# Compiled layers on top of the header-only core (I/O, Ceres) are added here.

# ---- io: spline files (JSON), TUM/EuRoC/named-column CSV, sensor.yaml and Kalibr camchain.yaml; nlohmann_json and yaml-cpp stay private ----
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
# yaml-cpp 0.8 exports yaml-cpp::yaml-cpp, 0.7 (Debian 12) the plain yaml-cpp target.
if(TARGET yaml-cpp::yaml-cpp)
  set(liespline_yaml_cpp yaml-cpp::yaml-cpp)
else()
  set(liespline_yaml_cpp yaml-cpp)
endif()
add_library(liespline_io STATIC io/spline_description.cpp
  io/text_parsing.cpp io/timed_rows.cpp io/tum.cpp io/euroc.cpp io/csv_columns.cpp io/csv_poses.cpp io/csv_imu.cpp
  io/imu_noise.cpp io/yaml_document.cpp io/kalibr_camchain.cpp io/kalibr_target.cpp
  io/corner_observations.cpp)
add_library(liespline::io ALIAS liespline_io)
set_target_properties(liespline_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(liespline_io PUBLIC liespline::core PRIVATE nlohmann_json::nlohmann_json ${liespline_yaml_cpp})
install(TARGETS liespline_io EXPORT liesplineTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# ---- ceres: manifolds, cost functions and trajectory estimation on Ceres 2.1 (header-only) ----
option(LIESPLINE_BUILD_CERES "Build the Ceres layer (liespline::ceres)" ON)
if(LIESPLINE_BUILD_CERES)
  find_package(Ceres 2.1 REQUIRED)
  liespline_native_ceres()
  add_library(liespline_ceres INTERFACE)
  add_library(liespline::ceres ALIAS liespline_ceres)
  set_target_properties(liespline_ceres PROPERTIES EXPORT_NAME ceres)
  target_link_libraries(liespline_ceres INTERFACE liespline::core Ceres::ceres)
  install(TARGETS liespline_ceres EXPORT liesplineTargets)
endif()

# ---- fit: trajectory fitting on the Ceres layer (compiled) ----
# The spline orders the fitter is compiled for, the one list of them: it generates one translation
# unit per trajectory model and order (so that the heavy instantiations build in parallel) and
# liespline/optimisation/fit_orders.hpp, whose constants the range checks, `liespline fit --help`
# and the Python docstring use. Both lists ascending and contiguous; autodiff ⊆ analytic.
set(LIESPLINE_FIT_ORDERS 3 4 5 6 7 CACHE STRING "Spline orders liespline::fit is compiled for")
set(LIESPLINE_AUTODIFF_FIT_ORDERS 4 5 6 CACHE STRING "Orders with the autodiff check compiled too")
function(liespline_check_orders name)
  list(GET ${name} 0 expected)
  foreach(order IN LISTS ${name})
    if(NOT order MATCHES "^[2-9]$" OR NOT order EQUAL expected)
      message(FATAL_ERROR "${name} = '${${name}}': orders 2..9, ascending, without gaps")
    endif()
    math(EXPR expected "${order} + 1")
  endforeach()
endfunction()
if(LIESPLINE_BUILD_CERES)
  liespline_check_orders(LIESPLINE_FIT_ORDERS)
  liespline_check_orders(LIESPLINE_AUTODIFF_FIT_ORDERS)
  foreach(order IN LISTS LIESPLINE_AUTODIFF_FIT_ORDERS)
    if(NOT order IN_LIST LIESPLINE_FIT_ORDERS)
      message(FATAL_ERROR "LIESPLINE_AUTODIFF_FIT_ORDERS: order ${order} is not in LIESPLINE_FIT_ORDERS")
    endif()
  endforeach()
  set(generated_include ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
  list(JOIN LIESPLINE_FIT_ORDERS ", " LIESPLINE_FIT_ORDERS_CSV)
  list(JOIN LIESPLINE_AUTODIFF_FIT_ORDERS ", " LIESPLINE_AUTODIFF_FIT_ORDERS_CSV)
  configure_file(optimisation/fit_orders.hpp.in ${generated_include}/liespline/optimisation/fit_orders.hpp @ONLY)

  set(liespline_fit_sources optimisation/trajectory_fitter.cpp optimisation/fit_report.cpp optimisation/fit_solver.cpp
    optimisation/imu_blocks.cpp optimisation/bias_blocks.cpp optimisation/camera_imu_calibration.cpp
    optimisation/camera_imu_calibration_autodiff.cpp)
  foreach(FIT_MODEL IN ITEMS Split SE3 SO3)
    foreach(FIT_ORDER IN LISTS LIESPLINE_FIT_ORDERS)
      set(instance ${CMAKE_CURRENT_BINARY_DIR}/optimisation/fit_${FIT_MODEL}_order_${FIT_ORDER}.cpp)
      configure_file(optimisation/fit_instance.cpp.in ${instance} @ONLY)
      list(APPEND liespline_fit_sources ${instance})
    endforeach()
  endforeach()
  add_library(liespline_fit STATIC ${liespline_fit_sources})
  add_library(liespline::fit ALIAS liespline_fit)
  set_target_properties(liespline_fit PROPERTIES EXPORT_NAME fit POSITION_INDEPENDENT_CODE ON)
  target_include_directories(liespline_fit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/optimisation
                             PUBLIC $<BUILD_INTERFACE:${generated_include}>)
  target_link_libraries(liespline_fit PUBLIC liespline::ceres liespline::io PRIVATE nlohmann_json::nlohmann_json)
  # Precompiled headers (here and for the tests): Ceres and Eigen, which every translation unit
  # of the fitter parses, are parsed once (measured: 3-13 s less per unit; for the tool and the
  # Python module, whose units each need a different part of CLI11, JSON and pybind11, they cost
  # more than they saved). -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON turns them off (for ccache).
  target_precompile_headers(liespline_fit PRIVATE <ceres/ceres.h> <Eigen/Core> <Eigen/Geometry> <string> <vector>)
  install(TARGETS liespline_fit EXPORT liesplineTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${generated_include}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()

# ---- vision: AprilGrid rendering and detection, ASL image folders (compiled); OpenCV (core,
# imgproc, aruco: the tag36h11 codes the renderer draws; imgcodecs: PNG decoding and encoding,
# vision/image_file.hpp says why) and libapriltag (the detector) stay private, out of the public
# headers (vision/gray_image.hpp says why). Installed as liespline::vision; being static, its
# private OpenCV and libapriltag are in its link interface, so liesplineConfig.cmake finds them
# (only when the package was built with the vision layer). ----
option(LIESPLINE_BUILD_VISION "Build the vision layer (liespline::vision, needs OpenCV with aruco and libapriltag)" ON)
if(LIESPLINE_BUILD_VISION)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs aruco)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag>=3.1)
  add_library(liespline_vision STATIC vision/aprilgrid_pattern.cpp vision/aprilgrid_renderer.cpp
    vision/aprilgrid_detector.cpp vision/image_noise.cpp vision/image_file.cpp vision/asl_images.cpp vision/png_codec.cpp)
  add_library(liespline::vision ALIAS liespline_vision)
  set_target_properties(liespline_vision PROPERTIES EXPORT_NAME vision POSITION_INDEPENDENT_CODE ON)
  # liespline::io: the io types of the detections (CornerFrame) and data.csv's line reader and errors.
  target_link_libraries(liespline_vision PUBLIC liespline::core liespline::io
    PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_aruco PkgConfig::APRILTAG)
  target_include_directories(liespline_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  # The renderer's loop is fixed-size Eigen arithmetic per sample, about 20 times slower at -O0:
  # the sanitizer suite's -O0 would take minutes to draw the tests' 512 × 512 frames. -O1 keeps
  # every check of the sanitizers (ASan's recommended level) at a fraction of the time.
  if(LIESPLINE_SANITIZE)
    target_compile_options(liespline_vision PRIVATE -O1)
  endif()
  install(TARGETS liespline_vision EXPORT liesplineTargets)
endif()
