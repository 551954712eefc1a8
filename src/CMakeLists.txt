# Compiled layers on top of the header-only core (I/O, Ceres) are added here.

# ---- io: spline files (JSON), TUM/EuRoC/named-column CSV and sensor.yaml; nlohmann_json stays private ----
find_package(nlohmann_json 3.10 REQUIRED)
add_library(liespline_io STATIC io/spline_description.cpp
  io/text_parsing.cpp io/timed_rows.cpp io/tum.cpp io/euroc.cpp io/csv_columns.cpp io/imu_noise.cpp)
add_library(liespline::io ALIAS liespline_io)
set_target_properties(liespline_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(liespline_io PUBLIC liespline::core PRIVATE nlohmann_json::nlohmann_json)
install(TARGETS liespline_io EXPORT liesplineTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# ---- ceres: manifolds, cost functions and trajectory estimation on Ceres 2.1 (header-only) ----
option(LIESPLINE_BUILD_CERES "Build the Ceres layer (liespline::ceres)" ON)
if(LIESPLINE_BUILD_CERES)
  find_package(Ceres 2.1 REQUIRED)
  add_library(liespline_ceres INTERFACE)
  add_library(liespline::ceres ALIAS liespline_ceres)
  set_target_properties(liespline_ceres PROPERTIES EXPORT_NAME ceres)
  target_link_libraries(liespline_ceres INTERFACE liespline::core Ceres::ceres)
  install(TARGETS liespline_ceres EXPORT liesplineTargets)
endif()
