// SegmentBatchCostFunction: one Ceres block for many samples of one segment is the same problem
// as one block per sample. For every batchable residual kind (gyroscope, accelerometer, pose,
// orientation, position, a derivative prior, a value residual), on random parameter blocks:
//  * without a loss, the batch's residual rows and Jacobian blocks are the per-sample ones (1e-12);
//  * with a Huber or Cauchy loss inside the batch against the same loss on every per-sample block,
//    the cost and the gradient of the Ceres problem agree to 1e-9 relative, with samples on both
//    sides of the loss scale (the loss must act per sample, not per block).

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "liespline/optimisation/residuals/imu_residuals.hpp"
#include "liespline/optimisation/residuals/pose_residuals.hpp"
#include "liespline/optimisation/residuals/segment_batch.hpp"
#include "liespline/optimisation/residuals/spline_residuals.hpp"
#include "test_support/residual_test_helpers.hpp"

namespace liespline {
namespace {

using test::Blocks;

constexpr int kSamples = 9;

// Residuals of one segment at random u; measurements are random, so that the whitened residuals
// spread over both sides of a loss scale of 1 (checked).
SegmentLocation sample_location(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {3, u(rng), 2.0};
}

constexpr ResidualOptions kImuOptions{.bias_order = 2, .estimate_imu_rotation = true, .estimate_time_offset = true};
constexpr ResidualOptions kAccelerometerOptions{
    .bias_order = 2, .estimate_gravity = true, .estimate_imu_rotation = true, .estimate_time_offset = true};

ImuCalibration bias_on_spline(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ImuCalibration c;
  c.bias_location = {0, u(rng), 0.5};
  return c;
}

struct GyroscopeCase {
  static constexpr bool kTimeOffset = true;
  using Residual = GyroscopeResidual<SplitPoseModel<4>, kImuOptions>;
  static Residual make(std::mt19937& rng) {
    return {sample_location(rng), test::random_vector<Eigen::Vector3d>(rng, 3.0),
            sqrt_information_from_sigma<3>(2.0), bias_on_spline(rng)};
  }
};
struct AccelerometerCase {
  static constexpr bool kTimeOffset = true;
  using Residual = AccelerometerResidual<SE3PoseModel<5>, kAccelerometerOptions>;
  static Residual make(std::mt19937& rng) {
    return {sample_location(rng), Eigen::Vector3d(0, 0, 9.81) + test::random_vector<Eigen::Vector3d>(rng, 3.0),
            test::random_weight<3>(rng) / std::sqrt(40.0), bias_on_spline(rng)};
  }
};
struct PoseCase {
  static constexpr bool kTimeOffset = false;
  using Residual = PoseResidual<SE3PoseModel<4>>;
  static Residual make(std::mt19937& rng) {
    return {sample_location(rng), test::random_element<SE3d>(rng, 0.6), sqrt_information_from_sigma<6>(0.9)};
  }
};
struct OrientationCase {
  static constexpr bool kTimeOffset = true;
  using Residual = OrientationResidual<SplitPoseModel<5>, test::kTimeOffset>;
  static Residual make(std::mt19937& rng) {
    return {sample_location(rng), test::random_element<SO3d>(rng, 0.6), sqrt_information_from_sigma<3>(0.5)};
  }
};
struct PositionCase {
  static constexpr bool kTimeOffset = false;
  using Residual = PositionResidual<SplitPoseModel<4>>;
  static Residual make(std::mt19937& rng) {
    return {sample_location(rng), test::random_vector<Eigen::Vector3d>(rng, 0.5), sqrt_information_from_sigma<3>(0.4)};
  }
};
struct JerkPriorCase {
  static constexpr bool kTimeOffset = false;
  using Residual = SplineDerivativeResidual<SO3d, 4, kJerk>;
  static Residual make(std::mt19937& rng) {
    return {sample_location(rng), test::random_vector<Eigen::Vector3d>(rng, 40.0), sqrt_information_from_sigma<3>(20.0)};
  }
};
struct ValueCase {
  static constexpr bool kTimeOffset = false;
  using Residual = SplineValueResidual<SE3d, 4>;
  static Residual make(std::mt19937& rng) {
    return {sample_location(rng), test::random_element<SE3d>(rng, 0.6), sqrt_information_from_sigma<6>(0.9)};
  }
};

template <class Case>
class SegmentBatch : public ::testing::Test {
 protected:
  using Residual = typename Case::Residual;

  void SetUp() override {
    std::mt19937 rng(1234);
    blocks_ = test::random_blocks<typename Residual::Layout>(rng);
    if constexpr (Case::kTimeOffset) test::set_time_offset<Residual>(blocks_, 0.01);
    for (int n = 0; n < kSamples; ++n) samples_.push_back(Case::make(rng));
  }

  /// Cost and gradient (tangent space) of the problem: per sample with the loss on each block, or
  /// one batch with the loss inside.
  std::pair<double, std::vector<double>> cost_and_gradient(bool batched, ceres::LossFunction* loss) {
    return test::problem_cost_and_gradient(blocks_, [&](ceres::Problem& problem, const std::vector<double*>& pointers) {
      if (batched) {
        problem.AddResidualBlock(new SegmentBatchCostFunction<Residual>(samples_, loss), nullptr, pointers);
      } else {
        for (const Residual& r : samples_) problem.AddResidualBlock(make_analytic_cost_function(r).release(), loss, pointers);
      }
    });
  }

  void expect_same_cost_and_gradient(ceres::LossFunction* loss) {
    const auto [cost_a, gradient_a] = cost_and_gradient(false, loss);
    const auto [cost_b, gradient_b] = cost_and_gradient(true, loss);
    EXPECT_NEAR(cost_b, cost_a, 1e-9 * cost_a);
    ASSERT_EQ(gradient_a.size(), gradient_b.size());
    double scale = 0.0;
    for (double g : gradient_a) scale = std::max(scale, std::abs(g));
    ASSERT_GT(scale, 0.0);
    for (std::size_t i = 0; i < gradient_a.size(); ++i) EXPECT_NEAR(gradient_b[i], gradient_a[i], 1e-9 * scale) << i;
  }

  /// Whitened squared norms s of the samples, to show that a loss of scale 1 is active on some.
  std::vector<double> squared_norms() const {
    std::vector<double> s;
    const auto p = blocks_.pointers();
    for (const Residual& r : samples_) {
      Eigen::Matrix<double, Residual::kResiduals, 1> e;
      r(p.data(), e.data());
      s.push_back(e.squaredNorm());
    }
    return s;
  }

  Blocks blocks_;
  std::vector<Residual> samples_;
};

using Cases = ::testing::Types<GyroscopeCase, AccelerometerCase, PoseCase, OrientationCase, PositionCase,
                               JerkPriorCase, ValueCase>;
TYPED_TEST_SUITE(SegmentBatch, Cases);

TYPED_TEST(SegmentBatch, RowsAreThePerSampleResidualsAndJacobians) {
  using Residual = typename TestFixture::Residual;
  constexpr int R = Residual::kResiduals;
  const SegmentBatchCostFunction<Residual> batch(this->samples_);
  ASSERT_EQ(batch.num_residuals(), R * kSamples);
  const test::Evaluation b = test::evaluate(batch, this->blocks_);
  Eigen::VectorXd plain(R * kSamples);
  const auto p = this->blocks_.pointers();
  ASSERT_TRUE(batch.Evaluate(p.data(), plain.data(), nullptr));
  for (int n = 0; n < kSamples; ++n) {
    const auto single = make_analytic_cost_function(this->samples_[n]);
    const test::Evaluation a = test::evaluate(*single, this->blocks_);
    const double scale = std::max(1.0, a.residual.cwiseAbs().maxCoeff());
    EXPECT_TRUE(test::matrices_near(b.residual.segment(R * n, R), a.residual, 0.0, 1e-12 * scale)) << "sample " << n;
    EXPECT_TRUE(test::matrices_near(plain.segment(R * n, R), a.residual, 0.0, 1e-12 * scale)) << "sample " << n;
    for (std::size_t k = 0; k < a.tangent_jacobians.size(); ++k) {
      const double js = std::max(1.0, a.tangent_jacobians[k].cwiseAbs().maxCoeff());
      EXPECT_TRUE(test::matrices_near(b.tangent_jacobians[k].middleRows(R * n, R), a.tangent_jacobians[k], 0.0,
                                      1e-12 * js))
          << "sample " << n << ", block " << k;
    }
  }
}

TYPED_TEST(SegmentBatch, RobustLossActsPerSample) {
  const std::vector<double> s = this->squared_norms();
  // Not vacuous: a loss of scale 1 is quadratic on some samples and robust on others.
  EXPECT_TRUE(std::any_of(s.begin(), s.end(), [](double v) { return v < 1.0; }));
  EXPECT_TRUE(std::any_of(s.begin(), s.end(), [](double v) { return v > 2.0; }));
  this->expect_same_cost_and_gradient(nullptr);
  ceres::HuberLoss huber(1.0);
  this->expect_same_cost_and_gradient(&huber);
  ceres::CauchyLoss cauchy(1.0);
  this->expect_same_cost_and_gradient(&cauchy);
}

// A per-block loss would differ: the test above can fail.
TEST(SegmentBatchLoss, DiffersFromALossOnTheWholeBlock) {
  std::mt19937 rng(7);
  std::vector<GyroscopeCase::Residual> samples;
  for (int n = 0; n < kSamples; ++n) samples.push_back(GyroscopeCase::make(rng));
  Blocks blocks = test::random_blocks<GyroscopeCase::Residual::Layout>(rng);
  const auto p = blocks.pointers();
  ceres::HuberLoss huber(1.0);
  const SegmentBatchCostFunction<GyroscopeCase::Residual> inside(samples, &huber), plain(samples);
  Eigen::VectorXd r_inside(inside.num_residuals()), r_plain(plain.num_residuals());
  ASSERT_TRUE(inside.Evaluate(p.data(), r_inside.data(), nullptr));
  ASSERT_TRUE(plain.Evaluate(p.data(), r_plain.data(), nullptr));
  double rho[3], per_sample = 0.0;
  huber.Evaluate(r_plain.squaredNorm(), rho);
  for (int n = 0; n < kSamples; ++n) {
    double rho_n[3];
    huber.Evaluate(r_plain.segment<3>(3 * n).squaredNorm(), rho_n);
    per_sample += rho_n[0];
  }
  EXPECT_NEAR(r_inside.squaredNorm(), per_sample, 1e-12 * per_sample);
  EXPECT_GT(std::abs(rho[0] - per_sample), 0.1 * per_sample);
}

TEST(SegmentBatchLoss, RobustScaleIsExactNearZeroAndFarOut) {
  ceres::CauchyLoss cauchy(1.0);
  for (double s : {0.0, 1e-40, 1e-20, 1e-8, 0.99e-5, 1.01e-5, 0.5, 3.0, 1e6}) {
    const RobustScale scale = robust_scale(cauchy, s);
    double rho[3];
    cauchy.Evaluate(s, rho);
    EXPECT_NEAR(scale.g * scale.g * s, rho[0], 1e-14 * std::max(1.0, rho[0])) << s;
    // d/ds (g²s) = ρ′: the gradient identity behind the batch's Jacobian correction.
    EXPECT_NEAR(scale.g * scale.g + 2.0 * scale.g * scale.dg_ds * s, rho[1], 1e-9) << s;
  }
}

TEST(SegmentBatchLoss, NoSamplesIsRefused) {
  EXPECT_THROW(SegmentBatchCostFunction<GyroscopeCase::Residual>({}), InvalidArgument);
}

}  // namespace
}  // namespace liespline
