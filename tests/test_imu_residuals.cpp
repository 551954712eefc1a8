// Gyroscope and accelerometer cost functions: analytic vs numeric on the manifold, both pose
// models, K = 4, 5, 6, with constant bias, no bias and bias spline, fixed and estimated gravity
// (on the 2-sphere), IMU-to-body rotation and time offset; vs the autodiff twin at one order per
// model (test::autodiff_twin_for).

#include <ceres/manifold.h>
#include <ceres/sphere_manifold.h>
#include <gtest/gtest.h>

#include <random>

#include "liespline/optimisation/residuals/imu_residuals.hpp"
#include "test_support/residual_test_helpers.hpp"

namespace liespline {
namespace {

using test::Blocks;
using test::expect_consistent;
using test::location;
using test::random_blocks;
using test::random_weight;
using test::set_time_offset;

template <class Model>
class ImuResiduals : public ::testing::Test {};
TYPED_TEST_SUITE(ImuResiduals, test::PoseModels);

/// A calibration with a non-trivial R_BI and gravity, and the bias spline at u = 0.42, Δt = 2 s.
ImuCalibration calibration(std::mt19937& rng) {
  ImuCalibration c;
  c.imu_to_body = test::random_rotation(rng, 0.4);
  c.gravity = 9.81 * test::random_unit_vector(rng);
  c.bias_location = {0, 0.42, 0.5};
  return c;
}

TYPED_TEST(ImuResiduals, Gyroscope) {
  using Model = TypeParam;
  constexpr test::Autodiff kTwin = test::autodiff_twin_for<Model>;
  std::mt19937 rng(13);
  using Constant = GyroscopeResidual<Model>;
  static_assert(Constant::kTrajectoryBlocks == Model::order, "the split gyroscope reads rotations only");
  using Full = GyroscopeResidual<Model, ResidualOptions{.bias_order = 4, .estimate_imu_rotation = true,
                                                        .estimate_time_offset = true}>;
  using NoBias = GyroscopeResidual<Model, ResidualOptions{.bias_order = 0}>;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Vector3d measured = test::random_vector<Eigen::Vector3d>(rng);
    expect_consistent<kTwin>(Constant(location(rng), measured, random_weight<3>(rng), calibration(rng)),
                      random_blocks<typename Constant::Layout>(rng));
    expect_consistent<kTwin>(NoBias(location(rng), measured, random_weight<3>(rng), calibration(rng)),
                      random_blocks<typename NoBias::Layout>(rng));
    Blocks blocks = random_blocks<typename Full::Layout>(rng);
    set_time_offset<Full>(blocks, 0.011);
    expect_consistent<kTwin>(Full(location(rng), measured, random_weight<3>(rng), calibration(rng)), blocks);
  }
}

TYPED_TEST(ImuResiduals, Accelerometer) {
  using Model = TypeParam;
  constexpr test::Autodiff kTwin = test::autodiff_twin_for<Model>;
  std::mt19937 rng(14);
  using Fixed = AccelerometerResidual<Model>;
  using Full = AccelerometerResidual<Model, ResidualOptions{.bias_order = 3, .estimate_gravity = true,
                                                            .estimate_imu_rotation = true,
                                                            .estimate_time_offset = true}>;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Vector3d measured = 9.81 * test::random_unit_vector(rng);
    expect_consistent<kTwin>(Fixed(location(rng), measured, random_weight<3>(rng), calibration(rng)),
                      random_blocks<typename Fixed::Layout>(rng));
    Blocks blocks = random_blocks<typename Full::Layout>(rng);
    set_time_offset<Full>(blocks, -0.009);
    // Gravity on the 2-sphere of radius |g|: Ceres' SphereManifold keeps the norm.
    const Eigen::Vector3d g = 9.81 * test::random_unit_vector(rng);
    blocks.values[Full::kGravityBlock] = {g.x(), g.y(), g.z()};
    blocks.manifolds[Full::kGravityBlock] = std::make_shared<ceres::SphereManifold<3>>();
    expect_consistent<kTwin>(Full(location(rng), measured, random_weight<3>(rng), calibration(rng)), blocks);
  }
}

#ifndef LIESPLINE_TEST_FEWER_ORDERS  // the twins are left out there (residual_test_helpers.hpp)
// The fixed-size autodiff twin (make_autodiff_cost_function) on the widest residual of each model:
// the adapter is generic, one residual per model checks it.
TEST(ImuResiduals, FixedSizeAutodiffTwin) {
  using test::Autodiff;
  std::mt19937 rng(15);
  constexpr ResidualOptions kFull{.bias_order = 3, .estimate_gravity = true, .estimate_imu_rotation = true,
                                  .estimate_time_offset = true};
  const auto check = [&]<class Model>() {
    using Full = AccelerometerResidual<Model, kFull>;
    Blocks blocks = random_blocks<typename Full::Layout>(rng);
    set_time_offset<Full>(blocks, 0.007);
    expect_consistent<Autodiff::kFixedSize>(
        Full(location(rng), 9.81 * test::random_unit_vector(rng), random_weight<3>(rng), calibration(rng)), blocks);
  };
  check.template operator()<SplitPoseModel<4>>();
  check.template operator()<SE3PoseModel<4>>();
}
#endif

// An IMU at rest, level, with identity R_BI reads +|g| up and zero rate: the sign convention of g.
TEST(ImuConvention, AtRestTheAccelerometerReadsMinusGravity) {
  constexpr int K = 4;
  const double q[4] = {0, 0, 0, 1}, p[3] = {1.0, 2.0, 3.0}, bias[3] = {0, 0, 0};
  const double* blocks[2 * K + 1] = {q, q, q, q, p, p, p, p, bias};
  const AccelerometerResidual<SplitPoseModel<K>> accel({0, 0.3, 1.0}, Eigen::Vector3d(0, 0, 9.81),
                                                       Eigen::Matrix3d::Identity());
  Eigen::Vector3d r;
  ASSERT_TRUE(accel(blocks, r.data()));
  EXPECT_LT(r.norm(), 1e-12);
}

}  // namespace
}  // namespace liespline
