// Pose splines: the kinematics of SE(3) and split splines against finite differences of the
// position and rotation over time, and the split spline equal to its SO(3) and R^3 parts.

#include <cstdint>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/liespline.hpp"
#include "test_support/manifold_fd.hpp"
#include "test_support/spline_error_model.hpp"
#include "test_support/spline_test_configs.hpp"

namespace liespline {
namespace {

using namespace test;  // the shared helpers of test_support/
using test::term_magnitudes_at;  // overloaded below for split splines

// ---------------------------------------------------------------------------------------------
// Pose kinematics of SE(3) and split splines against finite differences of the position
// and rotation over time (same step and error model as above).

template <class C>
class PoseSplineKinematics : public ::testing::Test {};
template <int K>
struct SplitConfig {
  static constexpr int order = K;
};
using PoseConfigs = TestTypesOf<OrderRange<SE3d, 3, 6>,
                                std::tuple<SplitConfig<3>, SplitConfig<4>, SplitConfig<5>, SplitConfig<6>>>;
TYPED_TEST_SUITE(PoseSplineKinematics, PoseConfigs);

template <class C>
auto random_pose_spline(std::uint32_t seed, Motion motion) {
  if constexpr (requires { typename C::Group; }) {
    return random_spline<typename C::Group, C::order>(seed, motion);
  } else {
    return random_split_spline<C::order>(seed, motion);
  }
}

/// Term magnitudes bounding both the rotation's and the position's derivatives.
template <int K>
Magnitudes term_magnitudes_at(const SplitSpline<K>& spline, TimeNs t) {
  return Magnitudes::max(term_magnitudes_at(spline.rotation_spline(), t),
                         term_magnitudes_at(spline.position_spline(), t));
}

TYPED_TEST(PoseSplineKinematics, MatchFiniteDifferencesOfPositionAndRotation) {
  constexpr double two_h = 2.0 * kFdStepSeconds;
  const Eigen::Vector3d gravity(0.0, 0.0, -9.81);
  for (Motion motion : kMotions) {
    const auto spline = random_pose_spline<TypeParam>(600 + TypeParam::order, motion);
    for (TimeNs t : interior_times(spline.num_segments(), 13)) {
      const auto k = pose_kinematics<kJerk>(spline, t);
      const auto minus = pose_kinematics<kJerk>(spline, t - kFdStepNs);
      const auto plus = pose_kinematics<kJerk>(spline, t + kFdStepNs);
      const Magnitudes M = term_magnitudes_at(spline, t);
      const Eigen::Vector3d velocity_fd = (plus.position - minus.position) / two_h;
      const Eigen::Vector3d acceleration_fd = (plus.world_linear_velocity - minus.world_linear_velocity) / two_h;
      EXPECT_TRUE(matrices_near(k.world_linear_velocity, velocity_fd, 0.0, fd_tolerance(1, M)));
      EXPECT_TRUE(matrices_near(k.world_linear_acceleration, acceleration_fd, 0.0, fd_tolerance(2, M)));
      EXPECT_TRUE(matrices_near(k.world_linear_jerk,
                                (plus.world_linear_acceleration - minus.world_linear_acceleration) / two_h,
                                0.0, fd_tolerance(3, M)));
      // World angular velocity from the left difference Log(R(t+h) R(t−h)ᵀ)/(2h).
      EXPECT_TRUE(matrices_near(k.world_angular_velocity(),
                                ((plus.rotation * minus.rotation.inverse()).log() / two_h).eval(), 0.0,
                                fd_tolerance(1, M)));
      EXPECT_TRUE(matrices_near(k.body_angular_velocity,
                                ((minus.rotation.inverse() * plus.rotation).log() / two_h).eval(), 0.0,
                                fd_tolerance(1, M)));
      const Eigen::Matrix3d Rt = k.rotation.matrix().transpose();
      EXPECT_TRUE(matrices_near(k.body_linear_velocity(), (Rt * velocity_fd).eval(), 0.0,
                                fd_tolerance(1, M)));
      EXPECT_TRUE(matrices_near(k.specific_force(gravity), (Rt * (acceleration_fd - gravity)).eval(), 0.0,
                                fd_tolerance(2, M) + kRoundingOps * kEps * gravity.norm()));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The split spline is exactly an SO(3) spline and an R^3 spline on shared knots.

template <class C>
class SplitSplineParts : public ::testing::Test {};
#ifdef LIESPLINE_TEST_FEWER_ORDERS  // the lowest and highest (tests/CMakeLists.txt)
using SplitConfigs = ::testing::Types<SplitConfig<3>, SplitConfig<6>>;
#else
using SplitConfigs = ::testing::Types<SplitConfig<3>, SplitConfig<4>, SplitConfig<5>, SplitConfig<6>>;
#endif
TYPED_TEST_SUITE(SplitSplineParts, SplitConfigs);

TYPED_TEST(SplitSplineParts, EqualUniformSplinesOfEachPart) {
  constexpr int K = TypeParam::order;
  const std::vector<SO3d> rotations = random_control_points<SO3d>(700, Motion::kLarge, K + 3);
  const std::vector<R3d> points = random_control_points<R3d>(701, Motion::kLarge, K + 3);
  std::vector<Eigen::Vector3d> positions;
  for (const R3d& p : points) positions.push_back(p.vector());
  const SplitSpline<K> split(kT0, kDt, rotations, positions);
  const UniformSpline<SO3d, K> rotation(kT0, kDt, rotations);
  const UniformSpline<R3d, K> position(kT0, kDt, points);
  std::vector<TimeNs> times = interior_times(split.num_segments(), 17);
  times.push_back(split.t_min_ns());
  times.push_back(split.t_max_ns());
  for (TimeNs t : times) {
    const auto s = split.template evaluate<kJerk>(t);
    const auto r = rotation.template evaluate<kJerk>(t);
    const auto p = position.template evaluate<kJerk>(t);
    // The same code on the same inputs: equal to the last bit.
    EXPECT_EQ(s.rotation.value.parameters(), r.value.parameters());
    EXPECT_EQ(s.position.value.vector(), p.value.vector());
    for (int order = 1; order <= 3; ++order) {
      EXPECT_EQ(derivative(s.rotation, order), derivative(r, order));
      EXPECT_EQ(derivative(s.position, order), derivative(p, order));
    }
  }
}

}  // namespace
}  // namespace liespline
