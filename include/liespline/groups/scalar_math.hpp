#pragma once
// Scalar helpers shared by the groups. Everything here is generic in the scalar type so that
// double, float and ceres::Jet (found by argument-dependent lookup) all go through one code path.

#include <cmath>
#include <type_traits>

namespace liespline::detail {

/// The squared angle below which closed forms such as sin(θ)/θ switch to their Taylor series.
/// The series used are accurate to O(θ^6) or better, i.e. far below machine precision here, and
/// the switch also keeps sqrt(0) (infinite derivative for Jets) out of automatic differentiation.
template <class Scalar>
constexpr double small_angle_squared() {
  if constexpr (std::is_same_v<Scalar, float>) return 1e-6;
  return 1e-10;
}

/// The angle below which the Jacobian coefficients (which cancel catastrophically, e.g.
/// (θ − sin θ)/θ³) switch to their Taylor series, truncated after the θ^4 term (error < θ^6/1e5).
template <class Scalar>
constexpr double jacobian_series_angle() {
  if constexpr (std::is_same_v<Scalar, float>) return 0.05;
  return 1e-2;
}

/// True for plain floating-point scalars, where we check inputs; a Jet is never checked.
template <class Scalar>
inline constexpr bool is_floating_point_v = std::is_floating_point_v<Scalar>;

}  // namespace liespline::detail
