# After find_package(Ceres): liespline_native_ceres() makes the Ceres::ceres target of the
# calling directory link the shared library in native builds (LIESPLINE_NATIVE).
#
# Debian's Ceres target is the static libceres.a, built for generic x86-64 and holding its own
# copies of Eigen's templates as weak symbols. With -march=native the linker may keep Ceres'
# copy of one function and ours of another, which disagree on Eigen's alignment (64 bytes with
# AVX-512): seen as crashes in JacobiSVD's QR in the calibration benchmark on an AVX-512
# machine. The shared libceres.so keeps its copies to itself, so native builds link it.
function(liespline_native_ceres)
  if(NOT LIESPLINE_NATIVE OR NOT TARGET Ceres::ceres)
    return()
  endif()
  get_target_property(ceres_location Ceres::ceres IMPORTED_LOCATION_RELEASE)
  if(ceres_location MATCHES "\\.a$")
    string(REGEX REPLACE "\\.a$" ".so" ceres_shared "${ceres_location}")
    if(EXISTS "${ceres_shared}")
      set_target_properties(Ceres::ceres PROPERTIES IMPORTED_LOCATION_RELEASE "${ceres_shared}")
    else()
      message(WARNING "LIESPLINE_NATIVE with the static ${ceres_location} and no ${ceres_shared}: "
                      "Eigen code compiled for two instruction sets is linked together and may crash")
    endif()
  endif()
endfunction()
