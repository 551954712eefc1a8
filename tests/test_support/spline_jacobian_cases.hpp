#pragma once
// The cases of the spline Jacobian tests (test_jacobians*.cpp, test_time_jacobians.cpp,
// test_left_perturbation_jacobians.cpp): SO(3), SE(3) and R^n splines of several orders, random
// control points at three spacings, the evaluation times, and the finite-difference tolerances.

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/groups/rn.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"
#include "liespline/jacobians/spline_jacobians.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline::test {

inline constexpr JacobianRequest kAllJacobians =
    kValueJacobian | kVelocityJacobian | kAccelerationJacobian | kJerkJacobian;
inline constexpr TimeNs kDt = 500'000'000;  // 0.5 s: derivatives carry factors 2^n
inline constexpr TimeNs kT0 = 1'000'000'000;

/// How far apart consecutive control points are: near-identity (series branches of the
/// Jacobians), moderate, and large relative rotations (up to 2.8 rad, below the Log cut at π).
enum class Spacing { kNearIdentity, kModerate, kLarge };

template <LieGroup G>
typename G::Tangent random_step(std::mt19937& rng, Spacing spacing) {
  using Tangent = typename G::Tangent;
  if constexpr (G::DoF == 3 && !G::is_vector_space) {  // SO(3): exact angle
    const double angle = spacing == Spacing::kNearIdentity ? 1e-5
                         : spacing == Spacing::kModerate   ? 0.6
                                                           : 2.8;
    return test::random_rotation_vector(rng, angle);
  } else if constexpr (G::DoF == 6) {  // SE(3): (translation, rotation)
    const double angle = spacing == Spacing::kNearIdentity ? 1e-5
                         : spacing == Spacing::kModerate   ? 0.6
                                                           : 2.8;
    Tangent xi;
    xi.template head<3>() = test::random_vector<Eigen::Vector3d>(rng, spacing == Spacing::kNearIdentity ? 1e-5 : 1.5);
    xi.template tail<3>() = test::random_rotation_vector(rng, angle);
    return xi;
  } else {
    return test::random_tangent<G>(rng, spacing == Spacing::kNearIdentity ? 1e-5 : 2.0);
  }
}

/// A random walk X_m = X_{m−1}·Exp(step) from a random start.
template <LieGroup G>
std::vector<G> random_control_points(std::mt19937& rng, std::size_t n, Spacing spacing) {
  std::vector<G> X{test::random_element<G>(rng, 1.0)};
  while (X.size() < n) X.push_back(X.back() * G::exp(random_step<G>(rng, spacing)));
  return X;
}

/// A spline of K + extra random-walk control points with fixed seed.
template <LieGroup G, int K>
UniformSpline<G, K> random_spline(unsigned seed, int extra, Spacing spacing = Spacing::kModerate) {
  std::mt19937 rng(seed);
  return UniformSpline<G, K>(kT0, kDt, random_control_points<G>(rng, K + extra, spacing));
}

/// The quantity of derivative order N of a sample: X, ω, ω̇ or ω̈.
template <int N, class Sample>
auto quantity(const Sample& s) {
  if constexpr (N == 0) return s.value;
  else if constexpr (N == 1) return s.body_velocity;
  else if constexpr (N == 2) return s.body_acceleration;
  else return s.body_jerk;
}

/// Evaluation times that exercise a spline: u = 0 at an inner knot, u just below 1, a random
/// inner time, and both ends of the valid interval.
template <class Spline>
std::vector<TimeNs> test_times(const Spline& spline, std::mt19937& rng) {
  std::uniform_int_distribution<TimeNs> inside(spline.t_min_ns(), spline.t_max_ns());
  return {spline.knot_ns(1), spline.knot_ns(2) - 1, inside(rng), spline.t_min_ns(), spline.t_max_ns()};
}

// FD noise: central differences with h = 1e-6 have rounding error ~ ε·|f|/h ≈ 1e-10·|f| and
// truncation error ~ h²·|f'''| ≈ 1e-12·|f'''|; both scale with the size of the quantity, which
// grows like 2^n (Δt = 0.5 s) and with the relative rotations.
inline constexpr double kFdRelTol = 1e-6;
inline constexpr double kFdAbsTol = 1e-6;

template <class Case>
class SplineJacobianTest : public ::testing::Test {};

template <LieGroup G_, int K_>
struct Case {
  using G = G_;
  static constexpr int K = K_;
};

#ifdef LIESPLINE_TEST_FEWER_ORDERS  // the lowest and highest order per group (tests/CMakeLists.txt)
using Cases = ::testing::Types<Case<SO3d, 2>, Case<SO3d, 8>, Case<SE3d, 3>, Case<SE3d, 6>, Case<Rnd<3>, 3>,
                               Case<Rnd<2>, 5>>;
#else
using Cases = ::testing::Types<Case<SO3d, 2>, Case<SO3d, 3>, Case<SO3d, 4>, Case<SO3d, 5>, Case<SO3d, 6>,
                               Case<SO3d, 7>, Case<SO3d, 8>, Case<SE3d, 3>, Case<SE3d, 4>, Case<SE3d, 5>,
                               Case<SE3d, 6>, Case<Rnd<3>, 3>, Case<Rnd<3>, 4>, Case<Rnd<2>, 5>,
                               Case<Rnd<3>, 6>>;
#endif

}  // namespace liespline::test
