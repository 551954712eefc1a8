// Control-point and time Jacobians of SO(3), SE(3) and R^n splines (jacobians/), checked against
// central finite differences on the manifold and against ceres::Jet automatic differentiation
// through the same templated evaluate_segment.

#include <array>
#include <random>
#include <vector>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "liespline/groups/rn.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"
#include "liespline/jacobians/left_perturbation.hpp"
#include "liespline/jacobians/spline_jacobians.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline {
namespace {

using test::manifold_fd;
using test::matrices_near;

constexpr JacobianRequest kAllJacobians =
    kValueJacobian | kVelocityJacobian | kAccelerationJacobian | kJerkJacobian;
constexpr TimeNs kDt = 500'000'000;  // 0.5 s: derivatives carry factors 2^n
constexpr TimeNs kT0 = 1'000'000'000;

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
constexpr double kFdRelTol = 1e-6;
constexpr double kFdAbsTol = 1e-6;

template <class Case>
class SplineJacobianTest : public ::testing::Test {};

template <LieGroup G_, int K_>
struct Case {
  using G = G_;
  static constexpr int K = K_;
};

using Cases = ::testing::Types<Case<SO3d, 2>, Case<SO3d, 3>, Case<SO3d, 4>, Case<SO3d, 5>, Case<SO3d, 6>,
                               Case<SO3d, 7>, Case<SO3d, 8>, Case<SE3d, 3>, Case<SE3d, 4>, Case<SE3d, 5>,
                               Case<SE3d, 6>, Case<Rnd<3>, 3>, Case<Rnd<3>, 4>, Case<Rnd<2>, 5>,
                               Case<Rnd<3>, 6>>;
TYPED_TEST_SUITE(SplineJacobianTest, Cases);

// Every block of every quantity against manifold finite differences, at every test time and
// for every control-point spacing; blocks are those of control points first_index + m.
TYPED_TEST(SplineJacobianTest, ControlPointJacobiansMatchFiniteDifferences) {
  using G = typename TypeParam::G;
  constexpr int K = TypeParam::K;
  std::mt19937 rng(1000 + K * 10 + G::DoF);
  for (Spacing spacing : {Spacing::kNearIdentity, Spacing::kModerate, Spacing::kLarge}) {
    const UniformSpline<G, K> spline(kT0, kDt, random_control_points<G>(rng, K + 3, spacing));
    for (TimeNs t : test_times(spline, rng)) {
      const auto jac = evaluate_with_jacobians<kAllJacobians>(spline, t);
      ASSERT_EQ(jac.first_index, spline.segment(t).index);
      for (int m = 0; m < K; ++m) {
        const std::size_t c = jac.first_index + m;
        detail::for_each_order<4>([&]<int N>() {
          const auto numeric = manifold_fd(
              [&](const G& Xc) {
                UniformSpline<G, K> perturbed = spline;
                perturbed.set_control_point(c, Xc);
                return quantity<N>(perturbed.template evaluate<kJerk>(t));
              },
              spline.control_point(c));
          const double scale = 1.0 + numeric.cwiseAbs().maxCoeff();
          EXPECT_TRUE(matrices_near(jac.template blocks_of_order<N>()[m], numeric, kFdRelTol,
                                    kFdAbsTol * scale))
              << "order " << N << ", block " << m << ", t = " << t << ", spacing "
              << static_cast<int>(spacing);
        });
      }
      // The value and derivatives returned with the Jacobians are the spline's own.
      const auto sample = spline.template evaluate<kJerk>(t);
      EXPECT_TRUE(matrices_near((sample.value.inverse() * jac.sample.value).log(),
                                G::Tangent::Zero().eval(), 0, 1e-12));
      EXPECT_TRUE(matrices_near(jac.sample.body_jerk, sample.body_jerk, 1e-12, 1e-12));
    }
  }
}

// Control points outside [first_index, first_index + K) do not move the output.
TYPED_TEST(SplineJacobianTest, OutsideSupportHasNoInfluence) {
  using G = typename TypeParam::G;
  constexpr int K = TypeParam::K;
  const auto spline = random_spline<G, K>(77 + K, 3);
  const TimeNs t = spline.knot_ns(1) + kDt / 3;
  const auto jac = evaluate_with_jacobians<kValueJacobian>(spline, t);
  ASSERT_EQ(jac.first_index, 1u);
  for (std::size_t c : {std::size_t{0}, std::size_t{K + 1}}) {
    const auto numeric = manifold_fd(
        [&](const G& Xc) {
          UniformSpline<G, K> perturbed = spline;
          perturbed.set_control_point(c, Xc);
          return perturbed.template evaluate<kJerk>(t).body_jerk;
        },
        spline.control_point(c));
    EXPECT_TRUE(matrices_near(numeric, G::Jacobian::Zero().eval(), 0, 1e-12)) << "control point " << c;
  }
}

// Automatic differentiation: ceres::Jet through the same templated evaluate_segment, with
// control point m perturbed as X_m·Exp(δ_m) and the value through its right error. One control
// point per pass: the Jet then has DoF parts instead of K·DoF, which keeps this file's compile
// time and memory small (each Jet operation is unrolled over its parts).
TYPED_TEST(SplineJacobianTest, ControlPointJacobiansMatchJetAutodiff) {
  using G = typename TypeParam::G;
  constexpr int K = TypeParam::K;
  constexpr int kDoF = G::DoF;
  using Jet = ceres::Jet<double, kDoF>;
  using GJ = decltype(G::identity().template cast<Jet>());
  std::mt19937 rng(500 + K);
  for (Spacing spacing : {Spacing::kNearIdentity, Spacing::kModerate, Spacing::kLarge}) {
    const std::vector<G> X = random_control_points<G>(rng, K, spacing);
    for (double u : {0.0, 0.37, 1.0 - 1e-9}) {
      const double inv_dt = 1.7;
      const auto jac = segment_jacobians<kAllJacobians, K>(X.data(), u, inv_dt);
      for (int m = 0; m < K; ++m) {
        std::array<GJ, K> XJ;
        for (int c = 0; c < K; ++c) XJ[c] = X[c].template cast<Jet>();
        typename GJ::Tangent delta;
        for (int i = 0; i < kDoF; ++i) delta[i] = Jet(0.0, i);
        XJ[m] = XJ[m] * GJ::exp(delta);
        const auto s = evaluate_segment<kJerk, K>(XJ.data(), Jet(u), Jet(inv_dt));
        const auto value_error = (jac.sample.value.template cast<Jet>().inverse() * s.value).log();
        const auto derivative = [&](const auto& v) {
          Eigen::Matrix<double, kDoF, kDoF> D;
          for (int r = 0; r < kDoF; ++r) D.row(r) = v[r].v.transpose();
          return D;
        };
        EXPECT_TRUE(matrices_near(jac.value[m], derivative(value_error), 1e-9, 1e-9)) << "value " << m;
        EXPECT_TRUE(matrices_near(jac.velocity[m], derivative(s.body_velocity), 1e-9, 1e-9)) << "velocity " << m;
        EXPECT_TRUE(matrices_near(jac.acceleration[m], derivative(s.body_acceleration), 1e-9, 1e-9))
            << "acceleration " << m;
        EXPECT_TRUE(matrices_near(jac.jerk[m], derivative(s.body_jerk), 1e-9, 1e-9)) << "jerk " << m;
      }
    }
  }
}

TYPED_TEST(SplineJacobianTest, PartialRequestsAgreeWithFullRequest) {
  using G = typename TypeParam::G;
  constexpr int K = TypeParam::K;
  const auto spline = random_spline<G, K>(900 + K, 2);
  const TimeNs t = spline.knot_ns(1) + kDt / 5;
  const auto full = evaluate_with_jacobians<kAllJacobians>(spline, t);
  const auto velocity = evaluate_with_jacobians<kVelocityJacobian>(spline, t);
  const auto acceleration = evaluate_with_jacobians<kAccelerationJacobian>(spline, t);
  const auto jerk = evaluate_with_jacobians<kJerkJacobian>(spline, t);
  for (int m = 0; m < K; ++m) {
    EXPECT_TRUE(matrices_near(velocity.velocity[m], full.velocity[m], 1e-14, 1e-14));
    EXPECT_TRUE(matrices_near(acceleration.acceleration[m], full.acceleration[m], 1e-14, 1e-14));
    EXPECT_TRUE(matrices_near(jerk.jerk[m], full.jerk[m], 1e-14, 1e-14));
  }
}

// Time Jacobians against central differences in time (h = 1 µs, inside one segment).
TYPED_TEST(SplineJacobianTest, TimeJacobiansMatchFiniteDifferences) {
  using G = typename TypeParam::G;
  constexpr int K = TypeParam::K;
  constexpr TimeNs kH = 1000;
  const double h_s = 2.0 * ns_to_seconds(kH);
  std::mt19937 rng(300 + K);
  for (Spacing spacing : {Spacing::kModerate, Spacing::kLarge}) {
    const UniformSpline<G, K> spline(kT0, kDt, random_control_points<G>(rng, K + 2, spacing));
    for (TimeNs t : {spline.knot_ns(1) + kH, spline.knot_ns(2) - kH - 1, spline.knot_ns(1) + kDt / 3}) {
      const auto jac = evaluate_with_jacobians<kValueJacobian | kVelocityJacobian | kAccelerationJacobian |
                                               kTimeJacobian>(spline, t);
      const auto minus = spline.template evaluate<kJerk>(t - kH);
      const auto plus = spline.template evaluate<kJerk>(t + kH);
      const typename G::Tangent value_rate = (minus.value.inverse() * plus.value).log() / h_s;
      const typename G::Tangent velocity_rate = (plus.body_velocity - minus.body_velocity) / h_s;
      const typename G::Tangent acceleration_rate = (plus.body_acceleration - minus.body_acceleration) / h_s;
      EXPECT_TRUE(matrices_near(jac.value_time_jacobian(), value_rate, 1e-6, 1e-7));
      EXPECT_TRUE(matrices_near(jac.velocity_time_jacobian(), velocity_rate, 1e-6, 1e-6));
      EXPECT_TRUE(matrices_near(jac.acceleration_time_jacobian(), acceleration_rate, 1e-6, 1e-5));
    }
  }
}

// Left perturbations Exp(δ)·X_m, the convention of basalt: J_left = J_right·Adj_{X_m⁻¹}, and for
// the value also the left output error Log(X'·X⁻¹) = Adj_X·(right error).
TYPED_TEST(SplineJacobianTest, LeftPerturbationConversionMatchesFiniteDifferences) {
  using G = typename TypeParam::G;
  constexpr int K = TypeParam::K;
  const auto spline = random_spline<G, K>(700 + K, 2);
  const TimeNs t = spline.knot_ns(1) + kDt / 4;
  auto jac = evaluate_with_jacobians<kValueJacobian | kVelocityJacobian>(spline, t);
  const G* support = spline.control_points().data() + jac.first_index;
  const auto left_velocity = to_left_perturbation(jac.velocity, support);
  const auto left_value = to_left_output_error(jac.sample.value, to_left_perturbation(jac.value, support));
  for (int m = 0; m < K; ++m) {
    const std::size_t c = jac.first_index + m;
    const auto evaluate_left = [&](int i, double step) {
      UniformSpline<G, K> perturbed = spline;
      perturbed.set_control_point(c, G::exp(G::Tangent::Unit(i) * step) * spline.control_point(c));
      return perturbed.template evaluate<kVelocity>(t);
    };
    typename G::Jacobian numeric_velocity, numeric_value;
    for (int i = 0; i < G::DoF; ++i) {
      const auto minus = evaluate_left(i, -1e-6), plus = evaluate_left(i, 1e-6);
      numeric_velocity.col(i) = (plus.body_velocity - minus.body_velocity) / 2e-6;
      numeric_value.col(i) = (plus.value * minus.value.inverse()).log() / 2e-6;  // left error
    }
    EXPECT_TRUE(matrices_near(left_velocity[m], numeric_velocity, kFdRelTol, kFdAbsTol)) << "block " << m;
    EXPECT_TRUE(matrices_near(left_value[m], numeric_value, kFdRelTol, kFdAbsTol)) << "block " << m;
  }
}

}  // namespace
}  // namespace liespline
