// Residual cost functions in use: an end-to-end Ceres solve, bad input, time-offset limits and
// the noise conversions.

#include <ceres/ceres.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "liespline/optimisation/lie_group_manifold.hpp"
#include "liespline/optimisation/residuals/imu_residuals.hpp"
#include "liespline/optimisation/residuals/pose_residuals.hpp"
#include "liespline/optimisation/residuals/spline_residuals.hpp"
#include "liespline/optimisation/sqrt_information.hpp"
#include "liespline/spline/uniform_spline.hpp"
#include "test_support/exception_message.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline {
namespace {

using ::testing::HasSubstr;

using test::message_of;

// Recovers a perturbed SO(3) spline from noise-free value and velocity residuals
// (docs/mathematics.md §5.1 at small scale), once with the analytic cost functions and once with
// their autodiff twins.
TEST(ResidualSolve, RecoversPerturbedSo3SplineFromValuesAndVelocities) {
  constexpr int K = 4;
  std::mt19937 rng(40);
  std::vector<SO3d> truth;
  for (int m = 0; m < 12; ++m) truth.push_back(test::random_element<SO3d>(rng, 0.6));
  const TimeNs dt = 500'000'000;
  const UniformSpline<SO3d, K> gt(0, dt, truth);

  for (bool analytic : {true, false}) {
    std::vector<Eigen::Vector4d> params;
    for (const SO3d& R : truth) params.push_back((R * SO3d::exp(test::random_tangent<SO3d>(rng, 0.3))).parameters());
    ceres::Problem problem;
    auto add = [&](auto residual) {
      auto cost = analytic ? make_analytic_cost_function(residual) : make_autodiff_cost_function(residual);
      std::vector<double*> blocks;
      for (int m = 0; m < K; ++m) blocks.push_back(params[residual.location().index + m].data());
      problem.AddResidualBlock(cost.release(), nullptr, blocks);
    };
    const auto W = sqrt_information_from_sigma<3>(0.1);
    for (TimeNs t = 0; t <= gt.t_max_ns(); t += 700'000'000)
      add(SplineValueResidual<SO3d, K>(locate(gt, t), gt.value(t), W));
    for (TimeNs t = 25'000'000; t < gt.t_max_ns(); t += 50'000'000)
      add(SplineDerivativeResidual<SO3d, K, kVelocity>(locate(gt, t), gt.body_velocity(t), W));
    for (auto& p : params) problem.SetManifold(p.data(), new LieGroupManifold<SO3d>);

    ceres::Solver::Options options;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.function_tolerance = options.gradient_tolerance = 1e-16;
    options.parameter_tolerance = 1e-14;
    options.max_num_iterations = 100;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
    for (std::size_t m = 0; m < truth.size(); ++m) {
      const double error = (truth[m].inverse() * SO3d::from_parameters(params[m])).log().norm();
      EXPECT_LT(error, 1e-8) << "control point " << m << (analytic ? " (analytic)" : " (autodiff)");
    }
  }
}

TEST(ResidualInput, NonFiniteMeasurementIsRejectedWithItsValue) {
  const SegmentLocation at{0, 0.5, 2.0};
  const Eigen::Vector3d nan_vector(0.0, std::nan(""), 1.0);
  const auto W = sqrt_information_from_sigma<3>(1.0);
  EXPECT_THAT(message_of<InvalidArgument>([&] { GyroscopeResidual<SplitPoseModel<4>>(at, nan_vector, W); }),
              HasSubstr("nan"));
  EXPECT_THAT(message_of<InvalidArgument>([&] { PositionResidual<SE3PoseModel<4>>(at, nan_vector, W); }),
              HasSubstr("must be finite"));
  EXPECT_THAT(message_of<InvalidArgument>(
                  [&] { SplineDerivativeResidual<SO3d, 4, kVelocity>(at, nan_vector, W); }),
              HasSubstr("must be finite"));
  Eigen::Matrix3d bad_weight = Eigen::Matrix3d::Identity();
  bad_weight(1, 2) = INFINITY;
  EXPECT_THAT(message_of<InvalidArgument>([&] { OrientationResidual<SplitPoseModel<5>>(at, SO3d(), bad_weight); }),
              HasSubstr("every entry must be finite"));
}

TEST(ResidualInput, NonPositiveSigmaIsRejectedWithItsValueAndRange) {
  EXPECT_THAT(message_of<InvalidArgument>([] { sqrt_information_from_sigma<3>(0.0); }), HasSubstr("sigma = 0"));
  EXPECT_THAT(message_of<InvalidArgument>([] { sqrt_information_from_sigma<3>(-2.0); }), HasSubstr("must be finite and > 0"));
  EXPECT_THAT(message_of<InvalidArgument>([] { sqrt_information_from_sigmas<3>(Eigen::Vector3d(1.0, -1.0, 1.0)); }),
              HasSubstr("sigma[1] = -1"));
  EXPECT_THAT(message_of<InvalidArgument>([] { discrete_sigma(1e-3, 0.0); }), HasSubstr("> 0"));
  EXPECT_THAT(message_of<InvalidArgument>(
                  [] { sqrt_information_from_covariance<2>(Eigen::Matrix2d{{1.0, 2.0}, {2.0, 1.0}}); }),
              HasSubstr("positive definite"));
}

TEST(ResidualInput, TimeOutsideTheSplineIsOutOfRange) {
  const UniformSpline<SO3d, 4> spline(0, 1'000'000'000, std::vector<SO3d>(6));
  const std::string message = message_of<OutOfRange>([&] { locate(spline, 3'000'000'001); });
  EXPECT_THAT(message, HasSubstr("3000000001"));
  EXPECT_THAT(message, HasSubstr("[0, 3000000000]"));
  // Up to one knot interval past its ends a segment continues (locate_continued); beyond, no.
  EXPECT_NO_THROW((SplineValueResidual<SO3d, 4>(SegmentLocation{0, 1.5, 1.0}, SO3d(), Eigen::Matrix3d::Identity())));
  EXPECT_THAT(message_of<InvalidArgument>([] {
                SplineValueResidual<SO3d, 4>(SegmentLocation{0, 2.5, 1.0}, SO3d(), Eigen::Matrix3d::Identity());
              }),
              HasSubstr("u = 2.5"));
}

TEST(ResidualInput, InvalidParameterBlockMakesEvaluateFailInsteadOfThrowing) {
  const auto cost = make_analytic_cost_function(
      OrientationResidual<SplitPoseModel<4>>({0, 0.5, 1.0}, SO3d(), Eigen::Matrix3d::Identity()));
  double good[4][4] = {{0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 0}};  // last: zero quaternion
  const double* blocks[4] = {good[0], good[1], good[2], good[3]};
  double r[3], J[4][12];
  double* jacobians[4] = {J[0], J[1], J[2], J[3]};
  EXPECT_FALSE(cost->Evaluate(blocks, r, jacobians));
  EXPECT_FALSE(cost->Evaluate(blocks, r, nullptr));
}

// The fitter's re-assignment check: a measurement leaves its segment once u + τ/Δt ∉ [0, 1];
// inside, the residual equals that of the same measurement located at t + τ.
TEST(ResidualTimeOffset, ContainsAndShiftedEvaluationAgree) {
  constexpr int K = 4;
  std::mt19937 rng(41);
  std::vector<SO3d> R;
  for (int m = 0; m < 8; ++m) R.push_back(test::random_element<SO3d>(rng, 0.6));
  const UniformSpline<SO3d, K> spline(0, 1'000'000'000, R);
  const TimeNs t = 2'300'000'000;
  const SegmentLocation at = locate(spline, t);
  EXPECT_TRUE(at.contains(0.6));
  EXPECT_FALSE(at.contains(0.71));
  EXPECT_FALSE(at.contains(-0.31));

  const Eigen::Vector3d measured(0.1, 0.2, 0.3);
  const auto W = sqrt_information_from_sigma<3>(1.0);
  using Timed = GyroscopeResidual<SplitPoseModel<K>, ResidualOptions{.bias_order = 0, .estimate_time_offset = true}>;
  using Plain = GyroscopeResidual<SplitPoseModel<K>, ResidualOptions{.bias_order = 0}>;
  const double tau = 0.25;
  std::vector<Eigen::Vector4d> q;
  for (const SO3d& X : R) q.push_back(X.parameters());
  const double* timed_blocks[K + 1] = {q[at.index].data(), q[at.index + 1].data(), q[at.index + 2].data(),
                                       q[at.index + 3].data(), &tau};
  const double* plain_blocks[K] = {q[at.index].data(), q[at.index + 1].data(), q[at.index + 2].data(),
                                   q[at.index + 3].data()};
  Eigen::Vector3d shifted, reference;
  ASSERT_TRUE(Timed(at, measured, W)(timed_blocks, shifted.data()));
  ASSERT_TRUE(Plain(locate(spline, t + seconds_to_ns(tau)), measured, W)(plain_blocks, reference.data()));
  EXPECT_TRUE(test::matrices_near(shifted, reference, 0.0, 1e-12));
}

TEST(NoiseConversion, WeightsReproduceTheCovariance) {
  const Eigen::Matrix3d covariance{{2.0, 0.3, 0.1}, {0.3, 1.0, -0.2}, {0.1, -0.2, 0.5}};
  const auto W = sqrt_information_from_covariance<3>(covariance);
  EXPECT_TRUE(test::matrices_near((W.transpose() * W).eval(), covariance.inverse().eval(), 1e-12, 1e-12));
  const auto D = sqrt_information_from_sigmas<3>(Eigen::Vector3d(0.5, 2.0, 4.0));
  EXPECT_TRUE(test::matrices_near((D.transpose() * D).diagonal().eval(), Eigen::Vector3d(4.0, 0.25, 0.0625), 1e-15, 0.0));
  // σ_d = σ_c·√f: four times the rate doubles the discrete σ; a random walk over 4Δt doubles too.
  EXPECT_DOUBLE_EQ(discrete_sigma(1.7e-4, 800.0), 2.0 * discrete_sigma(1.7e-4, 200.0));
  EXPECT_DOUBLE_EQ(random_walk_sigma(3e-3, 2.0), 2.0 * random_walk_sigma(3e-3, 0.5));
  EXPECT_DOUBLE_EQ(random_walk_derivative_sigma(3e-3, 0.5), 2.0 * random_walk_derivative_sigma(3e-3, 2.0));
  // EuRoC's sensor.yaml at 200 Hz: the per-sample weight is 1/(density·√200).
  const ImuWeights w = imu_weights({1.6968e-4, 1.9393e-5, 2.0e-3, 3.0e-3, 200.0});
  EXPECT_NEAR(1.0 / w.gyroscope(0, 0), 1.6968e-4 * std::sqrt(200.0), 1e-15);
  EXPECT_NEAR(1.0 / w.accelerometer(2, 2), 2.0e-3 * std::sqrt(200.0), 1e-15);
  EXPECT_EQ(w.gyroscope(0, 1), 0.0);
}

}  // namespace
}  // namespace liespline
