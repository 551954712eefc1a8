cmake_minimum_required(VERSION 3.25)
project(liespline VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LIESPLINE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIESPLINE_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)
option(LIESPLINE_BUILD_TOOLS "Build the liespline command-line tool" ON)
option(LIESPLINE_NATIVE "Compile with -march=native (benchmarks)" OFF)
# [[gnu::flatten]] on the hot segment entry points (core/inline.hpp): on for users and benchmarks;
# the test suite's Release build turns it off (it only changes inlining, and costs the
# template-heavy test files two to three times their compile time).
option(LIESPLINE_FLATTEN "Flatten the hot segment evaluations in optimised builds" ON)
set(LIESPLINE_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/NativeCeres.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(LIESPLINE_SANITIZE)
  add_compile_options(-fsanitize=${LIESPLINE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${LIESPLINE_SANITIZE})
  # Executables without PIE: an instrumented -O0 binary carries 35-160 MB of data with pointers
  # (sanitizer metadata), and as a PIE each start relocates all of it: 0.9 s of CPU for
  # test_fitter and the CLI, 0.3 s without, for each of the ~500 test processes and every CLI
  # run of the end-to-end tests.
  add_link_options($<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
endif()
if(NOT LIESPLINE_FLATTEN)
  add_compile_definitions(LIESPLINE_NO_FLATTEN)
endif()
if(LIESPLINE_NATIVE)
  add_compile_options(-march=native)  # and links the shared Ceres (cmake/NativeCeres.cmake says why)
endif()

# ---- core: header-only, Eigen alone ----
add_library(liespline_core INTERFACE)
add_library(liespline::core ALIAS liespline_core)
set_target_properties(liespline_core PROPERTIES EXPORT_NAME core)
target_include_directories(liespline_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(liespline_core INTERFACE Eigen3::Eigen)
target_compile_features(liespline_core INTERFACE cxx_std_20)

# ---- layers on top of the core ----
add_subdirectory(src)
if(LIESPLINE_BUILD_TOOLS)
  add_subdirectory(tools)
  add_subdirectory(examples)
endif()
if(LIESPLINE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIESPLINE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---- Python package (python/): pybind11 for Debian's /usr/bin/python3, never a pyenv or venv
# python3 that may come first on PATH ----
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the liespline package is built for")
set(PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE FILEPATH "The same, for pybind11's legacy FindPythonLibsNew")
find_package(Python 3.11 QUIET COMPONENTS Interpreter Development.Module)
set(liespline_python_default OFF)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    set(liespline_python_default ON)
  endif()
endif()
option(LIESPLINE_BUILD_PYTHON "Build the Python package liespline (default: ON when pybind11 is found)"
       ${liespline_python_default})
if(LIESPLINE_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "LIESPLINE_BUILD_PYTHON needs pybind11-dev and python3-dev for ${Python_EXECUTABLE}")
  endif()
  add_subdirectory(python)
endif()

# ---- install and package config: find_package(liespline) ----
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS liespline_core EXPORT liesplineTargets)
install(EXPORT liesplineTargets NAMESPACE liespline:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/liespline)
configure_package_config_file(cmake/liesplineConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/liesplineConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/liespline)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/liesplineConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/liesplineConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/liesplineConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/liespline)
