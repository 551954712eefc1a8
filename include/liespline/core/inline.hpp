#pragma once
// LIESPLINE_FLATTEN marks the few hot entry points (one segment evaluation, one segment's
// Jacobians): everything they call is inlined into them. At -O2 GCC otherwise keeps Eigen's
// fixed-size assignment loops as separate calls (about 20% more instructions for a Jacobian
// evaluation, measured with callgrind). It changes no result, only code layout, so it is left
// out where speed is not the point and compile time is: unoptimised and sanitizer builds, and
// (through inline_for_floating_point) automatic differentiation, where inlining whole ceres::Jet
// call trees costs minutes of compile time and gigabytes of compiler memory per test file.

#include <type_traits>

// LIESPLINE_NO_FLATTEN turns it off in optimised builds too (the test suite's Release build:
// flattening every instantiation of a test file costs more compile time than the tests take).
#if (defined(__GNUC__) || defined(__clang__)) && defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(LIESPLINE_NO_FLATTEN)
#define LIESPLINE_FLATTEN [[gnu::flatten]]
#else
#define LIESPLINE_FLATTEN
#endif

namespace liespline::detail {

template <class F>
LIESPLINE_FLATTEN auto call_flattened(const F& f) {
  return f();
}

/// f(), flattened when Scalar is a floating-point type, a plain call otherwise (Jets).
template <class Scalar, class F>
auto inline_for_floating_point(const F& f) {
  if constexpr (std::is_floating_point_v<Scalar>) {
    return call_flattened(f);
  } else {
    return f();
  }
}

}  // namespace liespline::detail
