# The Python package `liespline` (pybind11) for Debian's /usr/bin/python3: the extension module
# liespline._core and the pure-Python files, laid out in ${LIESPLINE_PYTHON_PACKAGE_DIR} so that
# PYTHONPATH=<build>/python imports the build tree's package (the tests do).
find_package(Threads REQUIRED)

set(LIESPLINE_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/liespline)

# The value loops of each group and its Jacobian loops in translation units of their own (Rn values in two),
# so that the template-heavy parts build in parallel.
pybind11_add_module(liespline_python MODULE NO_EXTRAS
  src/module.cpp
  src/errors.cpp
  src/arrays.cpp
  src/quantities.cpp
  src/any_spline.cpp
  src/spline_classes.cpp
  src/readers.cpp
  src/so3_spline.cpp
  src/se3_spline.cpp
  src/split_spline.cpp
  src/rn_spline_low.cpp
  src/rn_spline_high.cpp
  src/so3_jacobians.cpp
  src/se3_jacobians.cpp
  src/split_jacobians.cpp
  src/rn_jacobians.cpp)
set_target_properties(liespline_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${LIESPLINE_PYTHON_PACKAGE_DIR})
target_link_libraries(liespline_python PRIVATE liespline::io Threads::Threads)
target_compile_definitions(liespline_python PRIVATE LIESPLINE_VERSION="${PROJECT_VERSION}")
# fit_trajectory and its FitReport need the Ceres layer's compiled fitter.
if(TARGET liespline::fit)
  target_sources(liespline_python PRIVATE src/fit.cpp src/fit_report.cpp)
  target_link_libraries(liespline_python PRIVATE liespline::fit)
  target_compile_definitions(liespline_python PRIVATE LIESPLINE_PYTHON_FIT)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  pybind11_strip(liespline_python)
endif()

# Pure-Python files, copied next to the extension (re-copied whenever they change).
set(LIESPLINE_PYTHON_FILES __init__.py _core.pyi py.typed)
foreach(file IN LISTS LIESPLINE_PYTHON_FILES)
  configure_file(liespline/${file} ${LIESPLINE_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

# ---- install: cmake --install BUILD [--component python] ----
# Default: the interpreter's platlib (sysconfig), relative to CMAKE_INSTALL_PREFIX when it lies
# below it, so that the default prefix /usr/local gives /usr/local/lib/python3.11/dist-packages
# (on /usr/bin/python3's sys.path) and `--prefix P` gives P/lib/python3.11/dist-packages.
if(NOT DEFINED LIESPLINE_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
    OUTPUT_VARIABLE platlib OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${platlib}" NORMALIZE platlib_below_prefix)
  if(platlib_below_prefix)
    cmake_path(RELATIVE_PATH platlib BASE_DIRECTORY ${CMAKE_INSTALL_PREFIX})
  endif()
  set(LIESPLINE_PYTHON_INSTALL_DIR ${platlib} CACHE PATH
      "Where cmake --install puts the liespline package (relative paths are below the install prefix)")
endif()
install(TARGETS liespline_python LIBRARY DESTINATION ${LIESPLINE_PYTHON_INSTALL_DIR}/liespline COMPONENT python)
list(TRANSFORM LIESPLINE_PYTHON_FILES PREPEND liespline/ OUTPUT_VARIABLE installed_files)
install(FILES ${installed_files} DESTINATION ${LIESPLINE_PYTHON_INSTALL_DIR}/liespline COMPONENT python)

# ---- tests: pytest under CTest, one CTest test per file (ctest -j runs them in parallel) ----
if(LIESPLINE_BUILD_TESTS)
  set(python_tests test_spline_values test_jacobians test_errors test_io test_fit test_install test_readme)
  set(python_test_env
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
    "LIESPLINE_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared"
    "LIESPLINE_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples/data"
    "LIESPLINE_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "PYTHONDONTWRITEBYTECODE=1"
    "MPLBACKEND=Agg")
  if(TARGET liespline)
    list(APPEND python_test_env "LIESPLINE_CLI=$<TARGET_FILE:liespline>")
  endif()
  # Sanitizer builds: the module is instrumented but /usr/bin/python3 is not, so the ASan runtime
  # must be loaded first (LD_PRELOAD). The tests are worth running there: ASan then checks every
  # write of the kernels into numpy's buffers. Leak detection is off for them, since CPython
  # deliberately keeps its interned objects until exit.
  if(LIESPLINE_SANITIZE MATCHES "address")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT EXISTS "${asan_runtime}")
      message(FATAL_ERROR "LIESPLINE_SANITIZE=address: cannot find the ASan runtime to preload for the Python tests")
    endif()
    list(APPEND python_test_env "LD_PRELOAD=${asan_runtime}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0")
  endif()
  foreach(test IN LISTS python_tests)
    add_test(NAME python_${test}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/${test}.py)
    set_tests_properties(python_${test} PROPERTIES ENVIRONMENT "${python_test_env}" LABELS python)
  endforeach()
endif()
