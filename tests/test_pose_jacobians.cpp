// Jacobians of the split R^3 × SO(3) spline and of the pose quantities (world linear velocity,
// world linear acceleration, specific force) for both pose models, against central finite
// differences with the documented 6-DoF tangent (translation, rotation) per control point.

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/jacobians/pose_jacobians.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline {
namespace {

using test::matrices_near;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Mat36 = Eigen::Matrix<double, 3, 6>;

constexpr TimeNs kDt = 400'000'000;  // 0.4 s
constexpr TimeNs kT0 = -2'000'000'000;
constexpr double kH = 1e-6;
constexpr double kFdRelTol = 1e-6;
constexpr double kFdAbsTol = 1e-6;
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
constexpr PoseJacobianRequest kAllPose = kLinearVelocityJacobian | kLinearAccelerationJacobian |
                                         kSpecificForceJacobian;

/// Inner knot (u = 0), just below the next knot, an inner time, and the interval's ends.
template <class Spline>
std::vector<TimeNs> test_times(const Spline& spline, std::mt19937& rng) {
  std::uniform_int_distribution<TimeNs> inside(spline.t_min_ns(), spline.t_max_ns());
  const TimeNs dt = spline.dt_ns(), t0 = spline.t_min_ns();
  return {t0 + dt, t0 + 2 * dt - 1, inside(rng), spline.t_min_ns(), spline.t_max_ns()};
}

/// Rotations as a random walk with steps of `angle` rad, positions with steps in [−1.5, 1.5]³.
template <int K>
SplitSpline<K> random_split_spline(std::mt19937& rng, double angle) {
  std::vector<SO3d> R{test::random_rotation(rng, 1.0)};
  std::vector<Eigen::Vector3d> p{test::random_vector<Eigen::Vector3d>(rng, 2.0)};
  while (R.size() < K + 3) {
    R.push_back(R.back() * test::random_rotation(rng, angle));
    p.push_back(p.back() + test::random_vector<Eigen::Vector3d>(rng, 1.5));
  }
  return SplitSpline<K>(kT0, kDt, R, p);
}

template <int K>
UniformSpline<SE3d, K> random_se3_spline(std::mt19937& rng, double angle) {
  std::vector<SE3d> X{test::random_se3(rng)};
  while (X.size() < K + 3) {
    X.push_back(X.back() * SE3d(test::random_rotation(rng, angle), test::random_vector<Eigen::Vector3d>(rng, 1.5)));
  }
  return UniformSpline<SE3d, K>(kT0, kDt, X);
}

/// Central difference of f over the 6-DoF split tangent (δp, δφ) of control point c.
template <int K, class F>
Eigen::Matrix<double, 3, 6> split_fd(const SplitSpline<K>& spline, std::size_t c, const F& f) {
  Eigen::Matrix<double, 3, 6> J;
  const SO3d R = spline.rotation_spline().control_point(c);
  const Eigen::Vector3d p = spline.position_spline().control_point(c).vector();
  for (int i = 0; i < 6; ++i) {
    const auto at = [&](double step) {
      const Vector6 delta = Vector6::Unit(i) * step;
      SplitSpline<K> perturbed = spline;
      perturbed.set_control_point(c, R * SO3d::exp(delta.tail<3>()), p + delta.head<3>());
      return f(perturbed);
    };
    J.col(i) = (at(kH) - at(-kH)) / (2 * kH);
  }
  return J;
}

/// The three pose blocks of control point m against their finite differences v, a, f.
template <class PoseJac>
void expect_pose_blocks_near(const PoseJac& jac, int m, const Mat36& v, const Mat36& a, const Mat36& f,
                             double abs_tol, TimeNs t) {
  EXPECT_TRUE(matrices_near(jac.linear_velocity[m], v, kFdRelTol, abs_tol)) << "block " << m << " t " << t;
  EXPECT_TRUE(matrices_near(jac.linear_acceleration[m], a, kFdRelTol, abs_tol)) << "block " << m << " t " << t;
  EXPECT_TRUE(matrices_near(jac.specific_force[m], f, kFdRelTol, abs_tol)) << "block " << m << " t " << t;
}

template <class Int>
class PoseJacobianTest : public ::testing::Test {};
#ifdef LIESPLINE_TEST_FEWER_ORDERS  // the lowest and highest (tests/CMakeLists.txt)
using Orders = ::testing::Types<std::integral_constant<int, 3>, std::integral_constant<int, 6>>;
#else
using Orders = ::testing::Types<std::integral_constant<int, 3>, std::integral_constant<int, 4>,
                                std::integral_constant<int, 5>, std::integral_constant<int, 6>>;
#endif
TYPED_TEST_SUITE(PoseJacobianTest, Orders);

// The split model's own blocks: rotation blocks against FD of the rotation control points
// (right error for the value), position blocks against FD of the positions.
TYPED_TEST(PoseJacobianTest, SplitBlocksMatchFiniteDifferences) {
  constexpr int K = TypeParam::value;
  constexpr JacobianRequest kAll = kValueJacobian | kVelocityJacobian | kAccelerationJacobian | kJerkJacobian;
  std::mt19937 rng(40 + K);
  for (double angle : {1e-5, 0.7, 2.8}) {
    const SplitSpline<K> spline = random_split_spline<K>(rng, angle);
    for (TimeNs t : test_times(spline, rng)) {
      const auto jac = evaluate_with_jacobians<kAll>(spline, t);
      ASSERT_EQ(jac.first_index, spline.segment(t).index);
      for (int m = 0; m < K; ++m) {
        const Mat36 numeric_value = split_fd(spline, jac.first_index + m, [&](const auto& s) {
          return (spline.evaluate(t).rotation.value.inverse() * s.evaluate(t).rotation.value).log().eval();
        });
        const Mat36 numeric_velocity = split_fd(spline, jac.first_index + m, [&](const auto& s) {
          return s.template evaluate<kJerk>(t).rotation.body_velocity;
        });
        const Mat36 numeric_jerk = split_fd(spline, jac.first_index + m, [&](const auto& s) {
          return s.template evaluate<kJerk>(t).rotation.body_jerk;
        });
        const Mat36 numeric_position_acceleration = split_fd(spline, jac.first_index + m, [&](const auto& s) {
          return s.template evaluate<kJerk>(t).position.body_acceleration;
        });
        const Mat36 numeric_position = split_fd(spline, jac.first_index + m, [&](const auto& s) {
          return s.evaluate(t).position.value.vector();
        });
        const double tol = kFdAbsTol * (1.0 + numeric_jerk.cwiseAbs().maxCoeff());
        // Rotation quantities do not depend on positions and vice versa.
        EXPECT_TRUE(matrices_near(numeric_value.leftCols<3>(), Eigen::Matrix3d::Zero(), 0, 1e-12));
        EXPECT_TRUE(matrices_near(numeric_position.rightCols<3>(), Eigen::Matrix3d::Zero(), 0, 1e-12));
        EXPECT_TRUE(matrices_near(jac.rotation.value[m], numeric_value.rightCols<3>(), kFdRelTol, kFdAbsTol));
        EXPECT_TRUE(matrices_near(jac.rotation.velocity[m], numeric_velocity.rightCols<3>(), kFdRelTol, tol));
        EXPECT_TRUE(matrices_near(jac.rotation.jerk[m], numeric_jerk.rightCols<3>(), kFdRelTol, tol));
        EXPECT_TRUE(matrices_near(jac.position.value[m], numeric_position.leftCols<3>(), kFdRelTol, kFdAbsTol));
        EXPECT_TRUE(matrices_near(jac.position.acceleration[m], numeric_position_acceleration.leftCols<3>(),
                                  kFdRelTol, tol));
      }
    }
  }
}

TYPED_TEST(PoseJacobianTest, SplitPoseQuantitiesMatchFiniteDifferences) {
  constexpr int K = TypeParam::value;
  std::mt19937 rng(60 + K);
  for (double angle : {1e-5, 0.7, 2.8}) {
    const SplitSpline<K> spline = random_split_spline<K>(rng, angle);
    for (TimeNs t : test_times(spline, rng)) {
      const auto jac = evaluate_pose_jacobians<kAllPose>(spline, t, kGravity);
      const auto kin = pose_kinematics<kAcceleration>(spline, t);
      ASSERT_EQ(jac.first_index, spline.segment(t).index);
      EXPECT_TRUE(matrices_near(jac.kinematics.specific_force(kGravity), kin.specific_force(kGravity), 1e-12, 1e-12));
      for (int m = 0; m < K; ++m) {
        const std::size_t c = jac.first_index + m;
        const auto kinematics = [&](const SplitSpline<K>& s) { return pose_kinematics<kAcceleration>(s, t); };
        const Mat36 v = split_fd(spline, c, [&](const auto& s) { return kinematics(s).world_linear_velocity; });
        const Mat36 a = split_fd(spline, c, [&](const auto& s) { return kinematics(s).world_linear_acceleration; });
        const Mat36 f = split_fd(spline, c, [&](const auto& s) { return kinematics(s).specific_force(kGravity); });
        const double tol = kFdAbsTol * (1.0 + f.cwiseAbs().maxCoeff());
        expect_pose_blocks_near(jac, m, v, a, f, tol, t);
      }
    }
  }
}

TYPED_TEST(PoseJacobianTest, Se3PoseQuantitiesMatchFiniteDifferences) {
  constexpr int K = TypeParam::value;
  std::mt19937 rng(80 + K);
  for (double angle : {1e-5, 0.7, 2.8}) {
    const UniformSpline<SE3d, K> spline = random_se3_spline<K>(rng, angle);
    for (TimeNs t : test_times(spline, rng)) {
      const auto jac = evaluate_pose_jacobians<kAllPose>(spline, t, kGravity);
      ASSERT_EQ(jac.first_index, spline.segment(t).index);
      for (int m = 0; m < K; ++m) {
        const std::size_t c = jac.first_index + m;
        const auto kinematics_with = [&](const SE3d& Xc) {
          UniformSpline<SE3d, K> perturbed = spline;
          perturbed.set_control_point(c, Xc);
          return pose_kinematics<kAcceleration>(perturbed, t);
        };
        const SE3d& X = spline.control_point(c);
        const Mat36 v = test::manifold_fd([&](const SE3d& Y) { return kinematics_with(Y).world_linear_velocity; }, X);
        const Mat36 a = test::manifold_fd([&](const SE3d& Y) { return kinematics_with(Y).world_linear_acceleration; }, X);
        const Mat36 f = test::manifold_fd([&](const SE3d& Y) { return kinematics_with(Y).specific_force(kGravity); }, X);
        const double tol = kFdAbsTol * (1.0 + a.cwiseAbs().maxCoeff());
        expect_pose_blocks_near(jac, m, v, a, f, tol, t);
      }
    }
  }
}

// A single-quantity request gives the same blocks as the full one.
TYPED_TEST(PoseJacobianTest, PartialPoseRequestsAgree) {
  constexpr int K = TypeParam::value;
  std::mt19937 rng(90 + K);
  const SplitSpline<K> split = random_split_spline<K>(rng, 0.5);
  const UniformSpline<SE3d, K> se3 = random_se3_spline<K>(rng, 0.5);
  const TimeNs t = kT0 + kDt + kDt / 3;
  const auto split_full = evaluate_pose_jacobians<kAllPose>(split, t, kGravity);
  const auto split_velocity = evaluate_pose_jacobians<kLinearVelocityJacobian>(split, t, kGravity);
  const auto split_force = evaluate_pose_jacobians<kSpecificForceJacobian>(split, t, kGravity);
  const auto se3_full = evaluate_pose_jacobians<kAllPose>(se3, t, kGravity);
  const auto se3_velocity = evaluate_pose_jacobians<kLinearVelocityJacobian>(se3, t, kGravity);
  for (int m = 0; m < K; ++m) {
    EXPECT_TRUE(matrices_near(split_velocity.linear_velocity[m], split_full.linear_velocity[m], 1e-14, 1e-14));
    EXPECT_TRUE(matrices_near(split_force.specific_force[m], split_full.specific_force[m], 1e-14, 1e-14));
    EXPECT_TRUE(matrices_near(se3_velocity.linear_velocity[m], se3_full.linear_velocity[m], 1e-14, 1e-14));
  }
}

}  // namespace
}  // namespace liespline
