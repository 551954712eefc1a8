# A project that uses an installed liespline through find_package, as a user's would:
#   cmake --install BUILD --prefix PREFIX
#   cmake -S examples/cmake_consumer -B consumer-build -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build consumer-build && ./consumer-build/liespline_consumer rotation.json
# The test suite does exactly this (tests/CMakeLists.txt, test `cmake_consumer`).
cmake_minimum_required(VERSION 3.25)
project(liespline_consumer LANGUAGES CXX)

find_package(liespline 0.1 REQUIRED)  # also finds Eigen3, nlohmann_json (and Ceres for liespline::ceres)
message(STATUS "liespline_DIR: ${liespline_DIR}")

add_executable(liespline_consumer main.cpp)
target_compile_features(liespline_consumer PRIVATE cxx_std_20)
target_link_libraries(liespline_consumer PRIVATE liespline::core liespline::io)

# The vision layer, when the package has it (built with LIESPLINE_BUILD_VISION): render an
# AprilGrid and detect it.
if(TARGET liespline::vision)
  add_executable(liespline_vision_consumer vision_main.cpp)
  target_compile_features(liespline_vision_consumer PRIVATE cxx_std_20)
  target_link_libraries(liespline_vision_consumer PRIVATE liespline::vision)
endif()
