// fit_trajectory on simulated data: noisy pose and IMU measurements sampled from a known spline
// of the fitted model, order and knots (so the model is exact), fitted from the fitter's own
// start (interpolated noisy poses, zero biases, tilted gravity); the control points, biases and
// gravity must come back within a few standard deviations.
//
// The bounds. For the position spline, p(t) = Σ_m B_m(t)·p_m is linear in the control points, so
// the least-squares estimate from the poses alone has covariance σ_p²(BᵀB)⁻¹ (B the basis
// matrix at the pose times); adding the IMU only adds information, so 5·σ_p·√[(BᵀB)⁻¹]_mm is a
// conservative per-axis bound. The cumulative rotation spline is, to first order in the
// increments, the same linear combination in the tangent space, so the same bound with σ_r
// applies (the 0.25 rad increments here change the Jacobians by O(25 %), inside the factor 5).
// Biases: the gyroscope bias is the mean of ω_meas − ω(t); its error combines the gyroscope noise
// averaged over N_imu samples, σ_gd/√N_imu, and the error of the mean rotation rate that the
// poses fix, ≈ σ_r·√(12/N_p)/T (slope of a line through N_p poses over T seconds): 1.2e-4 rad/s
// here, which a Monte Carlo over 30 seeds of this generator reproduces (1.1–1.4e-4 per axis for
// both models, K = 4…6). The accelerometer bias is separable from the gravity direction only
// through the rotations the trajectory goes through (R·b_a with R constant is a tilt of g), so its
// spread depends on the geometry rather than on the noise alone: the noise terms give
// |g|·σ_r/√N_p + σ_ad/√N_imu ≈ 1.4e-3 m/s², the same Monte Carlo gives per-axis standard
// deviations up to 3.5e-3 m/s² and a gravity tilt of 4.8e-4 rad RMS (all models and orders). The
// bounds are 5σ: 5·σ_bg, 5 × 3.6e-3 m/s² and 5 × 5e-4 rad.
//
// Every fit here uses the σ it gives (estimate_noise = false, not the default), since the bounds
// derive from them; FitOptions::estimate_noise has its own test below.

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "liespline/basis/basis_coefficients.hpp"
#include "liespline/optimisation/fit_orders.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "liespline/spline/split_spline.hpp"
#include "liespline/spline/uniform_spline.hpp"

namespace liespline {
namespace {

constexpr TimeNs kDt = 100'000'000;          // knots every 0.1 s
constexpr TimeNs kPosePeriod = 10'000'000;   // poses at 100 Hz
constexpr TimeNs kImuPeriod = 5'000'000;     // IMU at 200 Hz
constexpr double kPoseSigmaP = 0.002;        // [m]
constexpr double kPoseSigmaR = 0.002;        // [rad]
const io::ImuNoise kNoise{1.6968e-4, 1.9393e-5, 2.0e-3, 3.0e-3, 200.0, std::nullopt};  // EuRoC sensor.yaml
const Eigen::Vector3d kGyroBias(0.01, -0.02, 0.015);
const Eigen::Vector3d kAccelBias(0.1, -0.05, 0.08);
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

/// Ground truth: control points as a random walk (0.25 rad and 0.2 m per knot).
struct Truth {
  std::vector<SO3d> rotations;
  std::vector<Eigen::Vector3d> positions;
};

Truth random_truth(std::size_t n, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  const auto gaussian = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  Truth truth;
  SO3d R;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t m = 0; m < n; ++m) {
    truth.rotations.push_back(R);
    truth.positions.push_back(p);
    R = R * SO3d::exp(0.25 / std::sqrt(3.0) * gaussian());
    p += 0.2 / std::sqrt(3.0) * gaussian();
  }
  return truth;
}

/// Pose kinematics of the ground truth in the model's own representation.
template <int K>
struct TruthSpline {
  TruthSpline(const Truth& truth, bool joint) : joint(joint) {
    if (joint) {
      std::vector<SE3d> X;
      for (std::size_t m = 0; m < truth.rotations.size(); ++m) X.emplace_back(truth.rotations[m], truth.positions[m]);
      se3.emplace(0, kDt, X);
    } else {
      split.emplace(0, kDt, truth.rotations, truth.positions);
    }
  }
  PoseKinematics<double> at(TimeNs t) const {
    return joint ? pose_kinematics<kAcceleration>(*se3, t) : pose_kinematics<kAcceleration>(*split, t);
  }
  TimeNs t_max() const { return joint ? se3->t_max_ns() : split->t_max_ns(); }
  bool joint;
  std::optional<UniformSpline<SE3d, K>> se3;
  std::optional<SplitSpline<K>> split;
};

template <int K>
FitInput simulate(const Truth& truth, bool joint, bool with_imu, std::mt19937& rng) {
  const TruthSpline<K> spline(truth, joint);
  std::normal_distribution<double> normal;
  const auto gaussian = [&](double sigma) -> Eigen::Vector3d {
    return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * sigma;
  };
  FitInput input;
  for (TimeNs t = 0; t <= spline.t_max(); t += kPosePeriod) {
    const auto k = spline.at(t);
    input.poses.push_back({t, k.rotation * SO3d::exp(gaussian(kPoseSigmaR)), k.position + gaussian(kPoseSigmaP)});
  }
  if (with_imu) {
    const double sigma_g = kNoise.gyroscope_noise_density * std::sqrt(kNoise.rate_hz);
    const double sigma_a = kNoise.accelerometer_noise_density * std::sqrt(kNoise.rate_hz);
    for (TimeNs t = 0; t <= spline.t_max(); t += kImuPeriod) {
      const auto k = spline.at(t);
      input.imu.push_back({t, k.body_angular_velocity + kGyroBias + gaussian(sigma_g),
                           k.specific_force(kGravity) + kAccelBias + gaussian(sigma_a)});
    }
  }
  return input;
}

/// √[(BᵀB)⁻¹]_mm: the standard deviation, per unit measurement σ, of control point m estimated by
/// least squares from values at `times` (see the comment at the top).
template <int K>
Eigen::VectorXd control_point_sigma_factors(const std::vector<PoseSample>& poses, std::size_t n) {
  Eigen::MatrixXd BtB = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  const UniformSpline<R3d, K> knots(0, kDt, std::vector<R3d>(n));
  for (const PoseSample& p : poses) {
    const auto s = knots.segment(p.t_ns);
    const auto c = uniform_coefficients<0, K>(s.u, 1.0);
    for (int i = 0; i < K; ++i)
      for (int j = 0; j < K; ++j) BtB(static_cast<Eigen::Index>(s.index) + i, static_cast<Eigen::Index>(s.index) + j) += c(i, 0) * c(j, 0);
  }
  return BtB.inverse().diagonal().cwiseSqrt();
}

struct Case {
  TrajectoryModel model;
  int order;
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return std::string(info.param.model == TrajectoryModel::kSE3 ? "SE3" : "Split") + "K" +
         std::to_string(info.param.order);
}

class SimulatedFit : public ::testing::TestWithParam<Case> {};

template <int K>
void recovers_truth(TrajectoryModel model) {
  std::mt19937 rng(2024 + K + (model == TrajectoryModel::kSE3 ? 100 : 0));
  const std::size_t n = 40 + K - 1;  // 40 segments, 4 s
  const Truth truth = random_truth(n, rng);
  const bool joint = model == TrajectoryModel::kSE3;
  const FitInput input = simulate<K>(truth, joint, true, rng);

  FitOptions options;
  options.estimate_noise = false;  // the given σ are the noise model here
  options.model = model;
  options.order = K;
  options.knot_spacing_ns = kDt;
  options.pose_noise = {kPoseSigmaP, kPoseSigmaR};
  ImuFitOptions imu;
  imu.noise = kNoise;
  imu.initial_gyroscope_bias = Eigen::Vector3d::Zero();
  imu.initial_accelerometer_bias = Eigen::Vector3d::Zero();
  imu.gravity = SO3d::exp(Eigen::Vector3d(0.05, -0.04, 0.0)).act(kGravity);  // tilted start
  options.imu = imu;
  options.max_iterations = 100;
  const FitResult fit = fit_trajectory(input, options);
  const FitReport& r = fit.report;
  ASSERT_TRUE(r.converged) << format_report(r);
  std::cout << format_report(r);
  ASSERT_EQ(fit.spline.control_points.size(), n);
  EXPECT_EQ(fit.spline.t0_ns, 0);
  EXPECT_EQ(fit.spline.dt_ns, kDt);

  const Eigen::VectorXd factor = control_point_sigma_factors<K>(input.poses, n);
  for (std::size_t m = 0; m < n; ++m) {
    const Eigen::VectorXd& c = fit.spline.control_points[m];
    const SO3d R = SO3d::from_parameters_projected(c.head<4>());
    const Eigen::Vector3d p = c.tail<3>();
    const Eigen::Vector3d dr = (truth.rotations[m].inverse() * R).log();
    const Eigen::Vector3d dp = p - truth.positions[m];
    const double bound_r = 5.0 * kPoseSigmaR * factor[static_cast<Eigen::Index>(m)];
    const double bound_p = 5.0 * kPoseSigmaP * factor[static_cast<Eigen::Index>(m)];
    EXPECT_LT(dr.cwiseAbs().maxCoeff(), bound_r) << "rotation of control point " << m << ": " << dr.transpose();
    EXPECT_LT(dp.cwiseAbs().maxCoeff(), bound_p) << "position of control point " << m << ": " << dp.transpose();
  }

  const double T = ns_to_seconds(input.poses.back().t_ns - input.poses.front().t_ns);
  const auto Np = static_cast<double>(input.poses.size()), Ni = static_cast<double>(input.imu.size());  // N_p, N_imu
  const double sigma_bg = std::hypot(kNoise.gyroscope_noise_density * std::sqrt(kNoise.rate_hz) / std::sqrt(Ni),
                                     kPoseSigmaR * std::sqrt(12.0 / Np) / T);
  constexpr double sigma_ba = 3.6e-3;       // [m/s²], Monte Carlo (see the top)
  constexpr double sigma_tilt = 5e-4;       // [rad]
  ASSERT_TRUE(r.gyroscope_bias && r.accelerometer_bias && r.gravity);
  EXPECT_LT((*r.gyroscope_bias - kGyroBias).cwiseAbs().maxCoeff(), 5.0 * sigma_bg)
      << r.gyroscope_bias->transpose() << " (5σ = " << 5.0 * sigma_bg << ")";
  EXPECT_LT((*r.accelerometer_bias - kAccelBias).cwiseAbs().maxCoeff(), 5.0 * sigma_ba)
      << r.accelerometer_bias->transpose() << " (5σ = " << 5.0 * sigma_ba << ")";
  EXPECT_NEAR(r.gravity->norm(), kGravity.norm(), 1e-9);  // magnitude fixed on the sphere
  EXPECT_LT(std::acos(std::min(1.0, r.gravity->normalized().dot(kGravity.normalized()))), 5.0 * sigma_tilt);

  // The unweighted residual RMS is the measurement noise (the fit absorbs a little of it).
  for (const SensorResidualRms& s : r.residual_rms) {
    const double sigma = s.sensor == "position"   ? kPoseSigmaP
                         : s.sensor == "rotation" ? kPoseSigmaR
                         : s.sensor == "gyroscope"
                             ? kNoise.gyroscope_noise_density * std::sqrt(kNoise.rate_hz)
                             : kNoise.accelerometer_noise_density * std::sqrt(kNoise.rate_hz);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(s.rms[a], 0.8 * sigma) << s.sensor << " axis " << a;
      EXPECT_LT(s.rms[a], 1.2 * sigma) << s.sensor << " axis " << a;
      EXPECT_DOUBLE_EQ(s.sigma[a], sigma) << s.sensor;
      EXPECT_NEAR(s.normalised_rms[a], s.rms[a] / sigma, 1e-12) << s.sensor;
      // White noise: the estimate is 0 ± 1/√count, and the fit, which takes about (knots per
      // second)/(rate) of each residual's variance (≤ 0.1 here), correlates neighbours about as much.
      EXPECT_LT(std::abs(s.lag1_correlation[a]), 0.1 + 4.0 / std::sqrt(static_cast<double>(s.count)))
          << s.sensor << " axis " << a;
    }
    EXPECT_LT(s.outlier_fraction, 0.01) << s.sensor;  // Gaussian: 6e-7 per component beyond 5σ
    // The median-based scale of Gaussian residuals is their RMS, to its own spread (~1.7/√count).
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(s.normalised_robust_scale[a], s.normalised_rms[a], 5.0 / std::sqrt(static_cast<double>(s.count)))
          << s.sensor << " axis " << a;
    }
  }
  EXPECT_TRUE(r.warnings.empty()) << format_report(r);
}

TEST_P(SimulatedFit, RecoversControlPointsBiasesAndGravityWithinFiveSigma) {
  if (!is_fit_order(GetParam().order)) {
    GTEST_SKIP() << "order " << GetParam().order << " is not compiled in this build (LIESPLINE_FIT_ORDERS)";
  }
  switch (GetParam().order) {
    case 4: return recovers_truth<4>(GetParam().model);
    case 5: return recovers_truth<5>(GetParam().model);
    case 6: return recovers_truth<6>(GetParam().model);
  }
  FAIL() << "order not simulated";
}

INSTANTIATE_TEST_SUITE_P(Models, SimulatedFit,
                         ::testing::Values(Case{TrajectoryModel::kSplit, 4}, Case{TrajectoryModel::kSplit, 5},
                                           Case{TrajectoryModel::kSplit, 6}, Case{TrajectoryModel::kSE3, 4},
                                           Case{TrajectoryModel::kSE3, 5}, Case{TrajectoryModel::kSE3, 6}),
                         case_name);

// Poses alone: the position control points are the linear least-squares solution.
TEST(SimulatedFit, PosesOnlySplitFitMatchesTheTruthWithinFiveSigma) {
  constexpr int K = 4;
  std::mt19937 rng(7);
  const std::size_t n = 30 + K - 1;
  const Truth truth = random_truth(n, rng);
  const FitInput input = simulate<K>(truth, false, false, rng);
  FitOptions options;
  options.estimate_noise = false;  // the given σ are the noise model here
  options.order = K;
  options.knot_spacing_ns = kDt;
  options.pose_noise = {kPoseSigmaP, kPoseSigmaR};
  const FitResult fit = fit_trajectory(input, options);
  ASSERT_TRUE(fit.report.converged) << format_report(fit.report);
  EXPECT_EQ(fit.spline.group, io::GroupKind::kR3xSO3);
  const Eigen::VectorXd factor = control_point_sigma_factors<K>(input.poses, n);
  for (std::size_t m = 0; m < n; ++m) {
    const Eigen::VectorXd& c = fit.spline.control_points[m];
    const double f = factor[static_cast<Eigen::Index>(m)];
    EXPECT_LT((c.tail<3>() - truth.positions[m]).cwiseAbs().maxCoeff(), 5.0 * kPoseSigmaP * f) << m;
    EXPECT_LT((truth.rotations[m].inverse() * SO3d::from_parameters_projected(c.head<4>())).log().cwiseAbs().maxCoeff(),
              5.0 * kPoseSigmaR * f)
        << m;
  }
  EXPECT_FALSE(fit.report.gyroscope_bias.has_value());
  EXPECT_EQ(fit.report.residual_rms.size(), 2u);
}

FitOptions small_problem_options(TrajectoryModel model, JacobianMode mode) {
  FitOptions options;
  options.estimate_noise = false;  // the given σ are the noise model here
  options.model = model;
  options.order = 4;
  options.knot_spacing_ns = kDt;
  options.pose_noise = {kPoseSigmaP, kPoseSigmaR};
  options.imu = ImuFitOptions{.noise = kNoise};
  options.smoothness = SmoothnessPrior{.derivative = 3, .rotation_density = 10.0, .position_density = 10.0};
  options.jacobians = mode;
  options.max_iterations = 200;
  options.function_tolerance = options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  return options;
}

// Analytic Jacobians and autodiff through our recurrences minimise the same cost: the same final
// cost to 1e-6 relative (poses, IMU and the jerk prior, both models). The prior work's product
// rule is compared residual by residual in test_residuals and in bench/.
TEST(SimulatedFit, AnalyticAndAutodiffReachTheSameFinalCost) {
  for (TrajectoryModel model : {TrajectoryModel::kSplit, TrajectoryModel::kSE3}) {
    std::mt19937 rng(99);
    const Truth truth = random_truth(9, rng);  // 6 segments, 0.6 s: the comparison needs no more
    FitInput input = simulate<4>(truth, model == TrajectoryModel::kSE3, true, rng);
#ifdef LIESPLINE_SHORT_FITS
    // Sanitizer and unoptimised builds (tests/CMakeLists.txt): every fourth IMU sample (50 Hz).
    std::vector<ImuSample> thinned;
    for (std::size_t i = 0; i < input.imu.size(); i += 4) thinned.push_back(input.imu[i]);
    input.imu = thinned;
#endif
    const FitReport analytic = fit_trajectory(input, small_problem_options(model, JacobianMode::kAnalytic)).report;
    const FitReport autodiff = fit_trajectory(input, small_problem_options(model, JacobianMode::kAutodiff)).report;
    ASSERT_TRUE(analytic.converged && autodiff.converged) << analytic.termination;
    EXPECT_GT(analytic.initial_cost, 10.0 * analytic.final_cost);  // the solve did something
    EXPECT_NEAR(autodiff.final_cost, analytic.final_cost, 1e-6 * analytic.final_cost);
    EXPECT_DOUBLE_EQ(autodiff.initial_cost, analytic.initial_cost);  // same start, same residuals
  }
}

// One residual block per sensor and knot interval (the default) and one per measurement are the
// same problem: the same final cost (to 1e-6 relative, the solver's tolerance is 1e-16) and the
// same estimates (control points to 1e-6 of the pose noise, biases to 1e-3 of their spread), for
// both pose models, with random-walk bias splines
// (bias runs split the IMU blocks inside a knot interval) and with a Huber loss, which the segment
// blocks apply per sample. One test per model and loss, so that they run in parallel (under the
// sanitizers each takes ~20 s).
class BlockGrouping : public ::testing::TestWithParam<std::tuple<TrajectoryModel, RobustLoss>> {};

TEST_P(BlockGrouping, PerSegmentBlocksSolveThePerMeasurementProblem) {
  const auto [model, loss] = GetParam();
  std::mt19937 rng(17);
  const Truth truth = random_truth(9, rng);
  const FitInput input = simulate<4>(truth, model == TrajectoryModel::kSE3, true, rng);
  FitOptions options = small_problem_options(model, JacobianMode::kAnalytic);
  options.imu->bias_model = BiasModel::kRandomWalkSpline;
  options.imu->bias_knot_spacing_ns = 150'000'000;  // not a multiple of the 0.1 s knots
  options.loss = loss;
  options.loss_scale = 1.0;  // in σ: the noise puts ~16 % of the samples past it
  options.residual_blocks = ResidualBlocks::kPerMeasurement;
  const FitResult per_measurement = fit_trajectory(input, options);
  options.residual_blocks = ResidualBlocks::kPerSegment;
  const FitResult per_segment = fit_trajectory(input, options);
  ASSERT_TRUE(per_measurement.report.converged && per_segment.report.converged);
  EXPECT_DOUBLE_EQ(per_segment.report.initial_cost, per_measurement.report.initial_cost);
  EXPECT_NEAR(per_segment.report.final_cost, per_measurement.report.final_cost,
              1e-6 * per_measurement.report.final_cost);
  // Fewer Ceres blocks: ~10 IMU samples and 10 poses per 0.1 s knot interval.
  EXPECT_LT(3 * per_segment.report.num_residual_blocks, per_measurement.report.num_residual_blocks);
  const auto& a = per_segment.spline.control_points;
  const auto& b = per_measurement.spline.control_points;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t m = 0; m < a.size(); ++m)
    EXPECT_LT((a[m] - b[m]).cwiseAbs().maxCoeff(), 1e-6 * kPoseSigmaP) << "control point " << m;
  // The biases to 1e-3 of their statistical spread (σ_bg ≈ 1.2e-4 rad/s, σ_ba ≈ 3.6e-3 m/s², see
  // the top): the accelerometer bias and the gravity tilt share a flat valley of the cost, where
  // both solves stop at the function tolerance a few 1e-7 m/s² apart.
  EXPECT_LT((*per_segment.report.gyroscope_bias - *per_measurement.report.gyroscope_bias).norm(), 1e-3 * 1.2e-4);
  EXPECT_LT((*per_segment.report.accelerometer_bias - *per_measurement.report.accelerometer_bias).norm(),
            1e-3 * 3.6e-3);
  // The report's residual RMS comes from the same errors.
  ASSERT_EQ(per_segment.report.residual_rms.size(), per_measurement.report.residual_rms.size());
  for (std::size_t i = 0; i < per_segment.report.residual_rms.size(); ++i) {
    const auto& x = per_segment.report.residual_rms[i];
    const auto& y = per_measurement.report.residual_rms[i];
    EXPECT_EQ(x.sensor, y.sensor);
    EXPECT_EQ(x.count, y.count);
    EXPECT_LT((x.rms - y.rms).cwiseAbs().maxCoeff(), 1e-6 * y.rms.maxCoeff()) << x.sensor;
  }
}

INSTANTIATE_TEST_SUITE_P(SimulatedFit, BlockGrouping,
                         ::testing::Combine(::testing::Values(TrajectoryModel::kSplit, TrajectoryModel::kSE3),
                                            ::testing::Values(RobustLoss::kNone, RobustLoss::kHuber)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) == TrajectoryModel::kSE3 ? "SE3" : "Split") +
                                  (std::get<1>(info.param) == RobustLoss::kHuber ? "Huber" : "NoLoss");
                         });

// The IMU clock runs τ behind the trajectory's (a sample stamped t was taken at t + τ) and the IMU
// is rotated against the body: both are recovered. τ = 7 ms moves ~7 % of the samples across a
// knot, so the fitter re-solves with the shifted locations. Bounds: τ within 0.2 ms — the
// gyroscope alone pins τ to σ_gd/(√N·rms ω̇) ≈ 2.4e-3/(28·~4 rad/s²) ≈ 2e-5 s, ×10 for the
// coupling with the trajectory; R_BI within 2 mrad (its error is a constant rotation between the
// gyroscope and the pose-derived rates, σ ≈ σ_gd/(√N·rms ω) plus the pose term of the gyroscope
// bias, < 1e-4 rad, ×20 for the gravity–bias coupling of the accelerometer).
TEST(SimulatedFit, RecoversImuTimeOffsetAndImuRotation) {
  constexpr int K = 4;
  std::mt19937 rng(5);
  const Truth truth = random_truth(40 + K - 1, rng);
  FitInput input = simulate<K>(truth, false, true, rng);
  const double tau = 0.007;
  const SO3d R_BI = SO3d::exp(Eigen::Vector3d(0.02, -0.03, 0.05));
  for (ImuSample& s : input.imu) {
    s.t_ns -= seconds_to_ns(tau);
    s.gyro = R_BI.inverse().act(s.gyro - kGyroBias) + kGyroBias;  // the IMU reads R_BIᵀ·(body quantity)
    s.accel = R_BI.inverse().act(s.accel - kAccelBias) + kAccelBias;
  }
  FitOptions options;
  options.estimate_noise = false;  // the given σ are the noise model here
  options.order = K;
  options.knot_spacing_ns = kDt;
  options.pose_noise = {kPoseSigmaP, kPoseSigmaR};
  options.imu = ImuFitOptions{.noise = kNoise, .estimate_imu_rotation = true, .estimate_time_offset = true,
                              .max_time_offset_s = 0.02};
  options.max_iterations = 100;
  // The knots of the truth: the IMU stamps start 7 ms before the poses.
  options.interval_begin_ns = 0;
  options.out_of_range = OutOfRangePolicy::kDrop;
  const FitResult fit = fit_trajectory(input, options);
  const FitReport& r = fit.report;
  std::cout << format_report(r);
  ASSERT_TRUE(r.converged && r.imu_time_offset_s && r.imu_to_body);
  EXPECT_GT(r.solves, 1);  // held, then free
  // Started from the fit without the offset, on the same residuals: its cost can only go down.
  ASSERT_TRUE(r.final_cost_without_time_offset);
  EXPECT_LT(r.final_cost, *r.final_cost_without_time_offset);
  EXPECT_NEAR(*r.imu_time_offset_s, tau, 2e-4);
  ASSERT_TRUE(r.imu_time_offset_sigma_s);
  EXPECT_GT(*r.imu_time_offset_sigma_s, 0.0);
  EXPECT_LT(std::abs(*r.imu_time_offset_s - tau), 3.0 * *r.imu_time_offset_sigma_s);
  EXPECT_LT((R_BI.inverse() * *r.imu_to_body).log().norm(), 2e-3);
}

// A random-walk bias spline on data with a constant bias: its mean is the constant and every
// control point stays within the random walk's reach of it.
TEST(SimulatedFit, RandomWalkBiasSplineFollowsAConstantBias) {
  constexpr int K = 4;
  std::mt19937 rng(17);
  const Truth truth = random_truth(40 + K - 1, rng);
  const FitInput input = simulate<K>(truth, false, true, rng);
  FitOptions options;
  options.estimate_noise = false;  // the given σ are the noise model here
  options.order = K;
  options.knot_spacing_ns = kDt;
  options.pose_noise = {kPoseSigmaP, kPoseSigmaR};
  options.imu = ImuFitOptions{.noise = kNoise, .bias_model = BiasModel::kRandomWalkSpline,
                              .bias_knot_spacing_ns = 1'000'000'000};
  const FitResult fit = fit_trajectory(input, options);
  const FitReport& r = fit.report;
  ASSERT_TRUE(r.converged) << r.termination;
  ASSERT_TRUE(fit.gyroscope_bias_spline && fit.accelerometer_bias_spline);
  EXPECT_EQ(fit.gyroscope_bias_spline->order, kBiasSplineOrder);
  EXPECT_EQ(fit.gyroscope_bias_spline->control_points.size(), 5u);  // 4 s at 1 s, order 2
  // Bounds as in RecoversControlPointsBiasesAndGravityWithinFiveSigma, doubled: each of the 5
  // control points sees about half the data of a constant bias.
  for (const auto& b : fit.gyroscope_bias_spline->control_points) {
    EXPECT_LT((b - kGyroBias).cwiseAbs().maxCoeff(), 2.0 * 5.0 * 1.2e-4) << b.transpose();
  }
  for (const auto& b : fit.accelerometer_bias_spline->control_points) {
    EXPECT_LT((b - kAccelBias).cwiseAbs().maxCoeff(), 2.0 * 5.0 * 3.6e-3) << b.transpose();
  }
  EXPECT_LT((*r.gyroscope_bias - kGyroBias).cwiseAbs().maxCoeff(), 5.0 * 1.2e-4);
}

// A fit far from its noise model says so, with the likely cause: the rules of
// noise_model_warnings on constructed statistics, then a real case (knots too coarse).
SensorResidualRms statistics(double normalised, double lag1, double outliers, double robust_scale = 1.0) {
  SensorResidualRms s{"position", "m", 1000};
  s.sigma = Eigen::Vector3d::Constant(0.001);
  s.normalised_rms = Eigen::Vector3d(1.0, normalised, 1.0);
  s.rms = 0.001 * s.normalised_rms;
  s.lag1_correlation = Eigen::Vector3d(0.0, lag1, 0.0);
  s.normalised_robust_scale = Eigen::Vector3d(1.0, robust_scale, 1.0);
  s.outlier_fraction = outliers;
  return s;
}

TEST(NoiseModelWarnings, NameTheLikelyCause) {
  EXPECT_TRUE(noise_model_warnings({statistics(1.0, 0.0, 0.0), statistics(2.9, 0.9, 0.005)}).empty());
  const auto only = [](const SensorResidualRms& s) {
    const auto w = noise_model_warnings({s});
    return w.size() == 1 ? w.front().message : "(" + std::to_string(w.size()) + " warnings)";
  };
  const std::string coarse = only(statistics(12.0, 0.95, 0.2));
  EXPECT_NE(coarse.find("position: residual RMS 12.00σ on y"), std::string::npos) << coarse;
  EXPECT_NE(coarse.find("correlated in time (lag-1 correlation 0.95)"), std::string::npos) << coarse;
  EXPECT_NE(coarse.find("smaller knot spacing"), std::string::npos) << coarse;
  EXPECT_NE(coarse.find("time offset"), std::string::npos) << coarse;
  const std::string outliers = only(statistics(4.0, 0.1, 0.02, 1.1));
  EXPECT_NE(outliers.find("bulk of the residuals is at 1.10σ"), std::string::npos) << outliers;
  EXPECT_NE(outliers.find("2.0% of the measurements lie beyond 5σ: outliers"), std::string::npos) << outliers;
  const std::string understated = only(statistics(3.5, 0.1, 0.0, 3.4));
  EXPECT_NE(understated.find("larger than the stated noise throughout"), std::string::npos) << understated;
  // Most samples beyond 5σ is a noise level, not outliers (EuRoC's IMU in flight, with static σ).
  const std::string vibration = only(statistics(20.0, -0.2, 0.95, 18.0));
  EXPECT_NE(vibration.find("larger than the stated noise throughout"), std::string::npos) << vibration;
  const std::string overstated = only(statistics(0.2, 0.0, 0.0));
  EXPECT_NE(overstated.find("residual RMS 0.20σ on y"), std::string::npos) << overstated;
  EXPECT_NE(overstated.find("σ is too large"), std::string::npos) << overstated;
}

// Knots four times coarser than the simulated motion's: the position residual is the motion the
// spline cannot follow, far above the 2 mm noise and correlated from one pose to the next.
TEST(NoiseModelWarnings, CoarseKnotsAreNamed) {
  std::mt19937 rng(77);
  const Truth truth = random_truth(24, rng);  // 2 s of motion on 0.1 s knots
  const FitInput input = simulate<4>(truth, false, false, rng);
  FitOptions options;
  options.estimate_noise = false;  // the given σ are the noise model here
  options.order = 4;
  options.knot_spacing_ns = 4 * kDt;
  options.pose_noise = {kPoseSigmaP, kPoseSigmaR};
  const FitReport r = fit_trajectory(input, options).report;  // (the coarse fit need not converge in 50 iterations)
  ASSERT_EQ(r.warnings.size(), 2u) << format_report(r);
  for (const FitWarning& w : r.warnings) {
    EXPECT_TRUE(w.sensor == "position" || w.sensor == "rotation") << w.sensor;
    EXPECT_NE(w.message.find("correlated in time"), std::string::npos) << w.message;
  }
  EXPECT_NE(format_report(r).find("warning: position: residual RMS"), std::string::npos) << format_report(r);
  // With the simulated knots the same data fit their noise.
  options.knot_spacing_ns = kDt;
  EXPECT_TRUE(fit_trajectory(input, options).report.warnings.empty());
}

// estimate_noise: σ given 10× too large for the poses' position and 5× too small for the
// gyroscope; the fit finds each sensor's level (the spline absorbs a little of the noise, so the
// estimate may be a few percent low: the bounds are 0.8..1.15 of the simulated σ) and warns about
// the two given values that were far off, not about the two that were right.
TEST(NoiseModelWarnings, EstimatedNoiseMatchesTheSimulatedOne) {
  std::mt19937 rng(31);
  const Truth truth = random_truth(20 + 3, rng);
  const FitInput input = simulate<4>(truth, false, true, rng);
  FitOptions options;
  options.estimate_noise = false;  // the given σ are the noise model here
  options.order = 4;
  options.knot_spacing_ns = kDt;
  options.pose_noise = {10.0 * kPoseSigmaP, kPoseSigmaR};
  ImuFitOptions imu;
  imu.noise = kNoise;
  imu.noise.gyroscope_noise_density /= 5.0;
  options.imu = imu;
  options.estimate_noise = true;
  const FitReport r = fit_trajectory(input, options).report;
  ASSERT_TRUE(r.converged) << format_report(r);
  EXPECT_GE(r.noise_rounds, 2);
  EXPECT_LE(r.noise_rounds, kMaxNoiseRounds);
  ASSERT_EQ(r.residual_rms.size(), 4u);
  const std::map<std::string, double> simulated{
      {"position", kPoseSigmaP}, {"rotation", kPoseSigmaR},
      {"gyroscope", kNoise.gyroscope_noise_density * std::sqrt(kNoise.rate_hz)},
      {"accelerometer", kNoise.accelerometer_noise_density * std::sqrt(kNoise.rate_hz)}};
  const std::map<std::string, double> given_scale{
      {"position", 10.0}, {"rotation", 1.0}, {"gyroscope", 0.2}, {"accelerometer", 1.0}};
  for (const SensorResidualRms& s : r.residual_rms) {
    const double truth_sigma = simulated.at(s.sensor);
    EXPECT_GT(s.sigma[0], 0.8 * truth_sigma) << s.sensor;
    EXPECT_LT(s.sigma[0], 1.15 * truth_sigma) << s.sensor;
    EXPECT_NEAR(s.sigma_scale * given_scale.at(s.sensor), s.sigma[0] / truth_sigma, 1e-9) << s.sensor;
    EXPECT_LT((s.normalised_rms.array() - 1.0).abs().maxCoeff(), 0.25) << s.sensor;
  }
  ASSERT_EQ(r.warnings.size(), 2u) << format_report(r);
  EXPECT_EQ(r.warnings[0].sensor, "position");
  EXPECT_NE(r.warnings[0].message.find("noise estimated at 0."), std::string::npos) << r.warnings[0].message;
  EXPECT_EQ(r.warnings[1].sensor, "gyroscope");
  EXPECT_NE(r.warnings[1].message.find("far from the given noise model"), std::string::npos) << r.warnings[1].message;
  EXPECT_NE(format_report(r).find("noise: estimated from the residuals in "), std::string::npos);
}

}  // namespace
}  // namespace liespline
