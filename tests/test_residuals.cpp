// Residual cost functions: analytic vs numeric on the manifold for the pose, orientation,
// position (lever arm, time offset) and single-spline residuals (paper §5.1, ours and the
// baseline), both pose models, K = 4, 5, 6; vs the autodiff twins at one order per model and
// group (test::autodiff_twin_for). IMU residuals: test_imu_residuals.cpp.

#include <ceres/manifold.h>
#include <ceres/sphere_manifold.h>
#include <gtest/gtest.h>

#include <random>

#include "baseline/product_rule_derivatives.hpp"
#include "liespline/optimisation/residuals/pose_residuals.hpp"
#include "liespline/optimisation/residuals/random_walk_residual.hpp"
#include "liespline/optimisation/residuals/spline_residuals.hpp"
#include "test_support/residual_test_helpers.hpp"

namespace liespline {
namespace {

using test::Blocks;
using test::expect_consistent;
using test::location;
using test::random_blocks;
using test::random_weight;
using test::set_time_offset;

template <class Models>
class PoseModelResiduals : public ::testing::Test {};
TYPED_TEST_SUITE(PoseModelResiduals, test::PoseModels);
using test::kTimeOffset;

TYPED_TEST(PoseModelResiduals, Pose) {
  using Model = TypeParam;
  constexpr test::Autodiff kTwin = test::autodiff_twin_for<Model>;
  std::mt19937 rng(10);
  for (int trial = 0; trial < 3; ++trial) {
    const PoseResidual<Model> plain(location(rng), test::random_se3(rng, 1.0, 1.0), random_weight<6>(rng));
    expect_consistent<kTwin>(plain, random_blocks<typename decltype(plain)::Layout>(rng));
    using Timed = PoseResidual<Model, kTimeOffset>;
    const Timed timed(location(rng), test::random_se3(rng, 1.0, 1.0), random_weight<6>(rng));
    Blocks blocks = random_blocks<typename Timed::Layout>(rng);
    set_time_offset<Timed>(blocks, 0.013);
    expect_consistent<kTwin>(timed, blocks);
  }
}

TYPED_TEST(PoseModelResiduals, Orientation) {
  using Model = TypeParam;
  constexpr test::Autodiff kTwin = test::autodiff_twin_for<Model>;
  std::mt19937 rng(11);
  using Timed = OrientationResidual<Model, kTimeOffset>;
  // The split model's orientation reads only the rotation blocks.
  static_assert(Timed::kTrajectoryBlocks == Model::order);
  for (int trial = 0; trial < 3; ++trial) {
    const Timed timed(location(rng), test::random_rotation(rng, 1.0), random_weight<3>(rng));
    Blocks blocks = random_blocks<typename Timed::Layout>(rng);
    set_time_offset<Timed>(blocks, -0.021);
    expect_consistent<kTwin>(timed, blocks);
  }
}

TYPED_TEST(PoseModelResiduals, PositionWithAndWithoutLeverArm) {
  using Model = TypeParam;
  constexpr test::Autodiff kTwin = test::autodiff_twin_for<Model>;
  std::mt19937 rng(12);
  for (int trial = 0; trial < 3; ++trial) {
    using Plain = PositionResidual<Model>;
    const Plain plain(location(rng), test::random_vector<Eigen::Vector3d>(rng), random_weight<3>(rng));
    expect_consistent<kTwin>(plain, random_blocks<typename Plain::Layout>(rng));
    using Lever = PositionResidual<Model, ResidualOptions{.lever_arm = true, .estimate_time_offset = true}>;
    const Lever lever(location(rng), test::random_vector<Eigen::Vector3d>(rng), random_weight<3>(rng),
                      test::random_vector<Eigen::Vector3d>(rng, 0.3));
    Blocks blocks = random_blocks<typename Lever::Layout>(rng);
    set_time_offset<Lever>(blocks, 0.017);
    expect_consistent<kTwin>(lever, blocks);
  }
}

#ifndef LIESPLINE_TEST_FEWER_ORDERS  // the twins are left out there (residual_test_helpers.hpp)
// The fixed-size autodiff twin (make_autodiff_cost_function), once per model; the other checks
// use the dynamic twin (see cost_function_checks.hpp).
TEST(PoseResiduals, FixedSizeAutodiffTwin) {
  std::mt19937 rng(16);
  const auto check = [&]<class Model>() {
    using Lever = PositionResidual<Model, ResidualOptions{.lever_arm = true, .estimate_time_offset = true}>;
    Blocks blocks = random_blocks<typename Lever::Layout>(rng);
    set_time_offset<Lever>(blocks, -0.013);
    expect_consistent<test::Autodiff::kFixedSize>(
        Lever(location(rng), test::random_vector<Eigen::Vector3d>(rng), random_weight<3>(rng),
              test::random_vector<Eigen::Vector3d>(rng, 0.3)),
        blocks);
  };
  check.template operator()<SplitPoseModel<5>>();
  check.template operator()<SE3PoseModel<5>>();
}
#endif

// ----- single-spline residuals (docs/mathematics.md §5.1) -----

template <class GK>
class SplineResiduals : public ::testing::Test {};
template <class G_, int K_>
struct GroupOrder {
  using G = G_;
  static constexpr int K = K_;
};
#ifdef LIESPLINE_TEST_FEWER_ORDERS  // see PoseModels: the orders with the autodiff twin
using GroupOrders = ::testing::Types<GroupOrder<SO3d, 5>, GroupOrder<SE3d, 5>, GroupOrder<R3d, 4>>;
#else
using GroupOrders = ::testing::Types<GroupOrder<SO3d, 4>, GroupOrder<SO3d, 5>, GroupOrder<SO3d, 6>, GroupOrder<SE3d, 4>,
                                     GroupOrder<SE3d, 5>, GroupOrder<SE3d, 6>, GroupOrder<R3d, 4>, GroupOrder<R3d, 6>>;
#endif
TYPED_TEST_SUITE(SplineResiduals, GroupOrders);

// Every group and order against central differences; the dynamic autodiff twin at one order per
// group (see autodiff_twin_for in residual_test_helpers.hpp).
TYPED_TEST(SplineResiduals, ValueAndDerivatives) {
  using G = typename TypeParam::G;
  constexpr int K = TypeParam::K;
  constexpr test::Autodiff kTwin = test::kAutodiffTwins && K == (VectorSpaceGroup<G> ? 4 : 5) ? test::Autodiff::kDynamic
                                                                                              : test::Autodiff::kNone;
  std::mt19937 rng(20);
  for (int trial = 0; trial < 3; ++trial) {
    using Value = SplineValueResidual<G, K>;
    expect_consistent<kTwin>(Value(location(rng), test::random_element<G>(rng), random_weight<G::DoF>(rng)),
                      random_blocks<typename Value::Layout>(rng));
    const auto measured = test::random_tangent<G>(rng);
    using Velocity = SplineDerivativeResidual<G, K, kVelocity>;
    expect_consistent<kTwin>(Velocity(location(rng), measured, random_weight<G::DoF>(rng)),
                      random_blocks<typename Velocity::Layout>(rng));
    using Acceleration = SplineDerivativeResidual<G, K, kAcceleration>;
    expect_consistent<kTwin>(Acceleration(location(rng), measured, random_weight<G::DoF>(rng)),
                      random_blocks<typename Acceleration::Layout>(rng));
    using Jerk = SplineDerivativeResidual<G, K, kJerk>;
    expect_consistent<kTwin>(Jerk::prior(location(rng), 0.3), random_blocks<typename Jerk::Layout>(rng));
  }
}

#ifndef LIESPLINE_TEST_FEWER_ORDERS  // the twins are left out there (residual_test_helpers.hpp)
// The baseline product rule through ceres::Jet (column a of the trajectory-estimation benchmark)
// against our analytic Jacobians, at the largest order of each Lie group (test_spline checks the
// product rule against the recurrences in double for every order).
TEST(SplineResiduals, BaselineAutodiffTwinMatchesAnalytic) {
  std::mt19937 rng(21);
  const auto check = [&]<class G, int K>() {
    using Value = SplineValueResidual<G, K, ProductRuleDerivatives>;
    expect_consistent(Value(location(rng), test::random_element<G>(rng), random_weight<G::DoF>(rng)),
                      random_blocks<typename Value::Layout>(rng));
    using Velocity = SplineDerivativeResidual<G, K, kVelocity, ProductRuleDerivatives>;
    expect_consistent(Velocity(location(rng), test::random_tangent<G>(rng), random_weight<G::DoF>(rng)),
                      random_blocks<typename Velocity::Layout>(rng));
    using Acceleration = SplineDerivativeResidual<G, K, kAcceleration, ProductRuleDerivatives>;
    expect_consistent(Acceleration(location(rng), test::random_tangent<G>(rng), random_weight<G::DoF>(rng)),
                      random_blocks<typename Acceleration::Layout>(rng));
  };
  check.template operator()<SO3d, 6>();
  check.template operator()<SE3d, 6>();
}
#endif

TEST(RandomWalkResidual, ConsistentAndZeroForEqualBlocks) {
  std::mt19937 rng(30);
  const RandomWalkResidual<3> residual(sqrt_information_from_sigma<3>(random_walk_sigma(2e-4, 0.5)));
  expect_consistent(residual, random_blocks<RandomWalkResidual<3>::Layout>(rng));
  const double b[3] = {0.1, -0.2, 0.3};
  const double* p[2] = {b, b};
  double r[3];
  ASSERT_TRUE(residual(p, r));
  EXPECT_EQ(Eigen::Map<Eigen::Vector3d>(r).norm(), 0.0);
}

}  // namespace
}  // namespace liespline
