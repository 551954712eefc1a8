// calibrate_camera_imu on a simulated stereo recording (tum_vi_like_rig, 0.5 px corners, the
// ADIS16448's noise): T_c_i and τ_c per camera within 3σ of the posterior σ from the default
// initialisation and from perturbed start values, the final cost against a solve started at the
// truth, and the refusals (too few frames, a rotation about one axis, an IMU that ends early).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "liespline/optimisation/camera_imu_calibration.hpp"
#include "liespline/simulation/calibration_simulator.hpp"
#include "liespline/spline/uniform_spline.hpp"

namespace liespline {
namespace {

// Sanitizer and Debug builds (LIESPLINE_SHORT_FITS): a 3.5 s recording with every fourth corner
// of each frame (36 of the 144, three columns of every row), and only the first solve's checks and
// the refusals. Each ctest case runs in its own process, so every case that solves pays the
// default solve again: 5 s with all corners took 1231 s for one case under AddressSanitizer
// (5.4 s in Release), near ctest's 1500 s per-test limit, and the cases that solve twice exceeded
// it. The Release suite runs everything on the 10 s recording.
#ifdef LIESPLINE_SHORT_FITS
constexpr bool kShort = true;
constexpr double kDurationS = 3.5;
constexpr int kCornerStride = 4;
#else
constexpr bool kShort = false;
constexpr double kDurationS = 10.0;
constexpr int kCornerStride = 1;
#endif
constexpr const char* kReleaseOnly = "a second full solve: in the Release suite only (LIESPLINE_SHORT_FITS)";

simulation::CalibrationSimulationOptions simulation_options() {
  simulation::CalibrationSimulationOptions options;
  options.motion.duration_s = kDurationS;
  options.pixel_sigma_px = 0.5;
  return options;
}

ImuNoise simulated_imu_noise(const simulation::CalibrationSimulationOptions& options) {
  const auto& n = options.imu.noise;
  return ImuNoise{n.gyroscope_noise_density, n.gyroscope_random_walk, n.accelerometer_noise_density,
                  n.accelerometer_random_walk, options.imu.rate_hz, std::nullopt};
}

template <class Simulated>
CameraImuCalibrationInput calibration_input(const Simulated& sim, const simulation::CalibrationSimulationOptions& o,
                                            int corner_stride = kCornerStride) {
  CameraImuCalibrationInput input{sim.frames, o.target, {}, sim.imu.measurements, simulated_imu_noise(o)};
  for (io::CornerFrame& frame : input.frames) {
    std::erase_if(frame.corners, [&](const io::CornerPixel& c) { return c.corner_id % corner_stride != 0; });
  }
  for (const auto& camera : sim.cameras) input.cameras.push_back({camera.intrinsics, std::nullopt, std::nullopt});
  return input;
}

/// The simulated recording, made once for all tests.
const auto& recording() {
  static const auto options = simulation_options();
  static const auto sim = simulation::simulate_calibration(options);
  return sim;
}
const CameraImuCalibrationInput& default_input() {
  static const CameraImuCalibrationInput input = calibration_input(recording(), simulation_options());
  return input;
}
const CameraImuCalibrationResult& default_result() {
  static const CameraImuCalibrationResult result = calibrate_camera_imu(default_input());
  return result;
}

/// The error δ with T_est·Exp(δ) = T_true, in the tangent the posterior σ is given in.
Eigen::Matrix<double, 6, 1> extrinsics_error(const CalibratedCamera& estimate, const SE3d& truth) {
  return (estimate.camera_from_imu.inverse() * truth).log();
}

/// Every T_c_i component and τ_c within 3σ of the truth (the default recording's unless given);
/// prints the errors.
void expect_within_three_sigma(const CameraImuCalibrationResult& result, const std::string& what,
                               const std::vector<simulation::SimulatedCamera>& truth = recording().cameras) {
  ASSERT_EQ(result.cameras.size(), truth.size());
  for (std::size_t c = 0; c < truth.size(); ++c) {
    const CalibratedCamera& camera = result.cameras[c];
    ASSERT_TRUE(camera.camera_from_imu_sigma.has_value()) << what << " camera " << c;
    ASSERT_TRUE(camera.time_offset_sigma_s.has_value()) << what << " camera " << c;
    const Eigen::Matrix<double, 6, 1> e = extrinsics_error(camera, truth[c].T_c_i);
    const Eigen::Matrix<double, 6, 1>& sigma = *camera.camera_from_imu_sigma;
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(std::abs(e[i]), 3.0 * sigma[i]) << what << " camera " << c << " T_c_i tangent component " << i;
    }
    const double tau_error = camera.time_offset_s - ns_to_seconds(truth[c].time_offset_ns);
    EXPECT_LE(std::abs(tau_error), 3.0 * *camera.time_offset_sigma_s) << what << " camera " << c << " tau";
    const double position_mm = 1e3 * (camera.camera_from_imu.translation() - truth[c].T_c_i.translation()).norm();
    const double rotation_deg =
        (camera.camera_from_imu.rotation().inverse() * truth[c].T_c_i.rotation()).log().norm() * 180.0 / std::numbers::pi;
    std::cout << what << " camera " << c << ": |dp| = " << position_mm << " mm (sigma "
              << 1e3 * sigma.head<3>().transpose() << " mm), |dR| = " << rotation_deg << " deg (sigma "
              << sigma.tail<3>().transpose() * 180.0 / std::numbers::pi << " deg), dtau = " << 1e3 * tau_error
              << " ms (sigma " << 1e3 * *camera.time_offset_sigma_s << " ms); reprojection RMS "
              << camera.reprojection_rms_px << " px over " << camera.corners << " corners, " << camera.outliers
              << " outliers; start: dtau " << 1e3 * (camera.initial_time_offset_s - ns_to_seconds(truth[c].time_offset_ns))
              << " ms, dR "
              << (camera.initial_camera_from_imu.rotation().inverse() * truth[c].T_c_i.rotation()).log().norm() * 180.0 /
                     std::numbers::pi
              << " deg\n";
  }
  std::cout << what << ": " << result.iterations << " iterations, " << result.solves << " solves, cost "
            << result.initial_cost << " -> " << result.final_cost << ", gyro/accel normalised RMS "
            << result.gyroscope_normalised_rms << " / " << result.accelerometer_normalised_rms << ", times init "
            << result.initialisation_time_s << " s, solve " << result.solve_time_s << " s (Jacobians "
            << result.jacobian_evaluation_time_s << " s, residuals " << result.residual_evaluation_time_s
            << " s, linear solver " << result.linear_solver_time_s << " s), covariance " << result.covariance_time_s
            << " s (" << result.termination << ")\n";
}

TEST(CameraImuCalibration, RecoversTheStereoRigFromTheDefaultInitialisation) {
  const CameraImuCalibrationResult& result = default_result();
  EXPECT_TRUE(result.converged) << result.termination;
  expect_within_three_sigma(result, "default start");
  for (const CalibratedCamera& camera : result.cameras) {
    EXPECT_EQ(camera.frames_rejected, 0u);
    EXPECT_GT(camera.frames_used, 50u);
    // 0.5 px noise per axis: the RMS of the error components is about 0.5 px.
    EXPECT_NEAR(camera.reprojection_rms_px, 0.5, 0.05);
  }
  EXPECT_NEAR(result.gravity.norm(), 9.81, 1e-9);
  EXPECT_LT((result.gravity - recording().gravity).norm(), 0.05);
  EXPECT_LT((result.gyroscope_bias - recording().imu.biases.front().gyroscope).norm(), 5e-3);
  // The IMU residuals against their noise model. With 10 ms knots the spline follows frequencies
  // up to about half its knot rate, 50 Hz, and there it absorbs the IMU noise: the corners pin
  // the pose only at 20 Hz, and noise of a few tens of Hz integrates to pose wiggles far below
  // what they see. The residual keeps the noise above 50 Hz, the upper half of the 200 Hz
  // samples' spectrum: normalised RMS near √½ ≈ 0.71 and the lag-1 correlation of white noise
  // band-limited to [f_s/4, f_s/2], the mean of cos θ over θ ∈ [π/2, π], −2/π ≈ −0.64 (measured
  // 0.71, 0.72 and −0.54…−0.63). A wrong σ moves the first, residuals out of time order the second.
  ASSERT_EQ(result.imu_residual_rms.size(), 2u);
  for (const SensorResidualRms& imu : result.imu_residual_rms) {
    EXPECT_EQ(imu.count, result.imu_samples) << imu.sensor;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(imu.normalised_rms[a], 0.6) << imu.sensor << " axis " << a;
      EXPECT_LT(imu.normalised_rms[a], 0.8) << imu.sensor << " axis " << a;
      EXPECT_LT(imu.lag1_correlation[a], -0.4) << imu.sensor << " axis " << a;
      EXPECT_GT(imu.lag1_correlation[a], -0.75) << imu.sensor << " axis " << a;
    }
  }
  EXPECT_NEAR(result.gyroscope_normalised_rms, result.imu_residual_rms[0].normalised_rms.norm() / std::sqrt(3.0), 1e-12);
  for (const FitWarning& w : result.warnings) ADD_FAILURE() << "unexpected warning: " << w.message;
}

TEST(CameraImuCalibration, PerturbedStartValuesGiveTheSameResult) {
  if (kShort) GTEST_SKIP() << kReleaseOnly;
  CameraImuCalibrationInput input = default_input();
  const auto& truth = recording().cameras;
  Eigen::Matrix<double, 6, 1> delta;
  delta << Eigen::Vector3d(0.01, 0.0, 0.0), Eigen::Vector3d(0.0, 1.0, 0.0) * std::numbers::pi / 180.0;
  for (std::size_t c = 0; c < truth.size(); ++c) {
    input.cameras[c].initial_camera_from_imu = truth[c].T_c_i * SE3d::exp(delta);
    input.cameras[c].initial_time_offset_s = ns_to_seconds(truth[c].time_offset_ns) + 0.002;
  }
  const CameraImuCalibrationResult result = calibrate_camera_imu(input);
  expect_within_three_sigma(result, "perturbed start");
  for (std::size_t c = 0; c < truth.size(); ++c) {
    const auto& a = result.cameras[c];
    const auto& b = default_result().cameras[c];
    EXPECT_LT((a.camera_from_imu.inverse() * b.camera_from_imu).log().norm(), 1e-4) << "camera " << c;
    EXPECT_NEAR(a.time_offset_s, b.time_offset_s, 1e-5) << "camera " << c;
  }
  EXPECT_NEAR(result.final_cost, default_result().final_cost, 1e-6 * default_result().final_cost);
}

// The truth is only approximately a point of the model (the spline cannot follow the simulated
// motion exactly), so the reference is a solve started at the true T_c_i and τ_c.
// The intrinsics estimated with the rest, from start values off by what a datasheet or a
// nominal lens might leave (focal lengths ±8 %, principal point 2 px, ξ and α by a few
// hundredths), each more than 3σ off: every intrinsic, T_c_i and τ_c within 3σ of the truth, and
// the reprojection RMS back at the corner noise. (The σ of the focal lengths, ~3 px of 190 on the
// 10 s recording, is large because ξ and the focal length trade off where the target is seen.)
TEST(CameraImuCalibration, EstimatedIntrinsicsRecoverTheTruthFromPerturbedValues) {
  CameraImuCalibrationInput input = default_input();
  const auto& truth = recording().cameras;
  ASSERT_EQ(truth.front().intrinsics.kind, CameraModelKind::kDoubleSphere);  // xi, alpha, fu, fv, pu, pv
  // On the short recording the planar poses through focal lengths 8 % off are too distorted for
  // the angular speeds to determine τ_c (correlation peak 0.36 < 0.5: refused); 2 % is fine there.
  const double f = kShort ? 0.02 : 0.08, k = kShort ? 1.0 / 3.0 : 1.0;
  const std::vector<double> offset = {0.06 * k, -0.03 * k, 0.0, 0.0, 2.0, -1.5};
  const std::vector<double> scale = {1.0, 1.0, 1.0 + f, 1.0 - f, 1.0, 1.0};
  for (auto& camera : input.cameras) {
    for (std::size_t i = 0; i < offset.size(); ++i) {
      camera.intrinsics.parameters[i] = camera.intrinsics.parameters[i] * scale[i] + offset[i];
    }
  }
  CameraImuCalibrationOptions options;
  options.estimate_intrinsics = true;
  const CameraImuCalibrationResult result = calibrate_camera_imu(input, options);
  EXPECT_TRUE(result.converged) << result.termination;
  expect_within_three_sigma(result, "estimated intrinsics");
  for (std::size_t c = 0; c < truth.size(); ++c) {
    const CalibratedCamera& camera = result.cameras[c];
    ASSERT_TRUE(camera.intrinsics_sigma.has_value()) << "camera " << c;
    ASSERT_EQ(camera.intrinsics.parameters.size(), truth[c].intrinsics.parameters.size());
    std::cout << "camera " << c << " intrinsics error / sigma:";
    for (std::size_t i = 0; i < truth[c].intrinsics.parameters.size(); ++i) {
      const double error = camera.intrinsics.parameters[i] - truth[c].intrinsics.parameters[i];
      const double sigma = (*camera.intrinsics_sigma)[i];
      std::cout << " " << error << " / " << sigma;
      EXPECT_LE(std::abs(error), 3.0 * sigma) << "camera " << c << " parameter " << i;
      // Perturbed by more than 3σ, so the estimate moved (not just the start within its σ); the
      // short recording's σ are ~3× larger.
      if (!kShort) EXPECT_GT(std::abs(input.cameras[c].intrinsics.parameters[i] - truth[c].intrinsics.parameters[i]), 3.0 * sigma)
          << "camera " << c << " parameter " << i;
    }
    ASSERT_TRUE(camera.intrinsics_pixel_uncertainty.has_value()) << "camera " << c;
    std::cout << "\n  largest pixel sigma of the intrinsics " << camera.intrinsics_pixel_uncertainty->max_sigma_px
              << " px at (" << camera.intrinsics_pixel_uncertainty->at_pixel.transpose() << ")\n";
    EXPECT_NEAR(camera.reprojection_rms_px, 0.5, 0.05) << "camera " << c;
  }
  // The 10 s recording determines the intrinsics (0.52-0.55 px at worst over the image); the
  // short one does not (2.9-3.8 px), which each camera's warning must say.
  std::size_t undetermined = 0;
  for (const FitWarning& w : result.warnings) {
    if (kShort && w.message.find("the recording does not determine the intrinsics") != std::string::npos) {
      ++undetermined;
      continue;
    }
    ADD_FAILURE() << "unexpected warning: " << w.message;
  }
  EXPECT_EQ(undetermined, kShort ? truth.size() : 0u);
  for (const CalibratedCamera& camera : result.cameras) {
    EXPECT_EQ(camera.intrinsics_pixel_uncertainty->max_sigma_px > kIntrinsicsPixelSigmaLimitPx, kShort);
  }
}

TEST(CameraImuCalibration, FinalCostIsAtMostThatOfASolveStartedAtTheTruth) {
  if (kShort) GTEST_SKIP() << kReleaseOnly;
  CameraImuCalibrationInput input = default_input();
  const auto& truth = recording().cameras;
  for (std::size_t c = 0; c < truth.size(); ++c) {
    input.cameras[c].initial_camera_from_imu = truth[c].T_c_i;
    input.cameras[c].initial_time_offset_s = ns_to_seconds(truth[c].time_offset_ns);
  }
  CameraImuCalibrationOptions options;
  options.compute_covariance = false;
  const CameraImuCalibrationResult at_truth = calibrate_camera_imu(input, options);
  std::cout << "final cost " << default_result().final_cost << ", from the truth " << at_truth.final_cost << "\n";
  EXPECT_LE(default_result().final_cost, at_truth.final_cost * (1.0 + 1e-6));
}

// ---------------------------------------------------------------- random-walk biases

/// A recording whose biases drift: the random walks 20× the ADIS16448's (gyroscope 3.9e-4
/// rad/s²/√Hz, accelerometer 0.06 m/s³/√Hz). With bias knots every Δt_b = 0.5 s a drift is
/// resolvable where the walk over one knot interval, σ_b·√Δt_b, exceeds the noise averaged over
/// it, σ/√Δt_b, i.e. σ_b > σ/Δt_b: for the accelerometer 0.06 against 2e-3/0.5 = 4e-3, clearly;
/// for the gyroscope 3.9e-4 against 1.7e-4/0.5 = 3.4e-4, barely. What a linear spline cannot
/// follow, the random walk between knots, is σ_b·√(Δt_b/6) per axis: 0.017 m/s² and 1.1e-4 rad/s.
constexpr double kDriftFactor = 20.0;
simulation::CalibrationSimulationOptions drifting_options() {
  simulation::CalibrationSimulationOptions options = simulation_options();
  options.imu.noise.gyroscope_random_walk *= kDriftFactor;
  options.imu.noise.accelerometer_random_walk *= kDriftFactor;
  options.imu.initial_gyroscope_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  options.imu.initial_accelerometer_bias = Eigen::Vector3d(0.1, 0.05, -0.1);
  return options;
}
const auto& drifting_recording() {
  static const auto sim = simulation::simulate_calibration(drifting_options());
  return sim;
}

/// RMS over the IMU samples of the estimated bias spline minus the true bias, and of the true
/// bias minus its mean (the drift), for one sensor.
struct BiasTracking {
  double error = 0.0, drift = 0.0;
  Eigen::Vector3d mean_error = Eigen::Vector3d::Zero();
};
BiasTracking bias_tracking(const io::SplineDescription& spline, const CameraImuCalibrationResult& result, bool gyroscope) {
  std::vector<R3d> points;
  for (const auto& p : spline.control_points) points.emplace_back(Eigen::Vector3d(p));
  const UniformSpline<R3d, kBiasSplineOrder> estimate(spline.t0_ns, spline.dt_ns, points);
  const auto& imu = drifting_recording().imu;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t k = 0; k < imu.measurements.size(); ++k) {
    if (imu.measurements[k].t_ns < result.t_min_ns || imu.measurements[k].t_ns > result.t_max_ns) continue;
    mean += gyroscope ? imu.biases[k].gyroscope : imu.biases[k].accelerometer;
    ++n;
  }
  mean /= double(n);
  BiasTracking t;
  for (std::size_t k = 0; k < imu.measurements.size(); ++k) {
    const TimeNs time = imu.measurements[k].t_ns;
    if (time < result.t_min_ns || time > result.t_max_ns) continue;
    const Eigen::Vector3d truth = gyroscope ? imu.biases[k].gyroscope : imu.biases[k].accelerometer;
    t.error += (estimate.value(time).vector() - truth).squaredNorm();
    t.mean_error += (estimate.value(time).vector() - truth) / double(n);
    t.drift += (truth - mean).squaredNorm();
  }
  t.error = std::sqrt(t.error / double(n));
  t.drift = std::sqrt(t.drift / double(n));
  return t;
}

TEST(CameraImuCalibration, RandomWalkBiasSplinesFollowDriftingBiases) {
  CameraImuCalibrationInput input = calibration_input(drifting_recording(), drifting_options());
  CameraImuCalibrationOptions options;
  options.bias_model = BiasModel::kRandomWalkSpline;
  options.bias_knot_spacing_ns = 500'000'000;
  const CameraImuCalibrationResult result = calibrate_camera_imu(input, options);
  EXPECT_TRUE(result.converged) << result.termination;
  expect_within_three_sigma(result, "random-walk biases", drifting_recording().cameras);
  ASSERT_TRUE(result.gyroscope_bias_spline.has_value());
  ASSERT_TRUE(result.accelerometer_bias_spline.has_value());
  EXPECT_EQ(result.gyroscope_bias_spline->dt_ns, options.bias_knot_spacing_ns);
  // A linear spline covering the trajectory's interval: one control point per knot, plus one.
  const auto covered = result.t_max_ns - result.t_min_ns;
  EXPECT_GE(result.gyroscope_bias_spline->control_points.size(), std::size_t(covered / options.bias_knot_spacing_ns) + 2);
  const BiasTracking gyroscope = bias_tracking(*result.gyroscope_bias_spline, result, true);
  const BiasTracking accelerometer = bias_tracking(*result.accelerometer_bias_spline, result, false);
  std::cout << "bias error / drift RMS: gyroscope " << gyroscope.error << " / " << gyroscope.drift
            << " rad/s, accelerometer " << accelerometer.error << " / " << accelerometer.drift << " m/s^2; mean error "
            << gyroscope.mean_error.transpose() << " / " << accelerometer.mean_error.transpose() << "\n";
  for (const FitWarning& w : result.warnings) ADD_FAILURE() << "unexpected warning: " << w.message;
  if (kShort) return;  // the short recording's drift is too small to measure the tracking; one solve
  // Measured on the 10 s recording: accelerometer error 0.041 m/s² against a drift of 0.139 (the
  // floor above, √3·0.017 = 0.03, plus the noise); gyroscope 5.0e-4 rad/s against 8.0e-4, where
  // the noise over a knot interval alone is √3·1.7e-4/√0.5 = 4.2e-4.
  EXPECT_LT(accelerometer.error, 0.4 * accelerometer.drift);
  EXPECT_LT(gyroscope.error, gyroscope.drift);  // better than the best constant
  EXPECT_LT(gyroscope.mean_error.norm(), 0.3 * gyroscope.drift);

  // The same recording with constant biases: T_c_i is 9σ off (4.5 mm, 0.18°) and τ_c 5.6σ, while
  // the IMU's normalised RMS (1.06, 1.80) stays below the noise-model warnings' factor 3. The
  // residuals' lag-1 correlation (up to 0.87, against −0.6 for the random-walk solve) names it.
  options.bias_model = BiasModel::kConstant;
  const CameraImuCalibrationResult constant = calibrate_camera_imu(input, options);
  EXPECT_FALSE(constant.gyroscope_bias_spline.has_value());
  bool accelerometer_warning = false;
  for (const FitWarning& w : constant.warnings) {
    accelerometer_warning = accelerometer_warning || (w.sensor == "accelerometer" &&
                                                      w.message.find("use random-walk biases") != std::string::npos);
  }
  EXPECT_TRUE(accelerometer_warning) << "accelerometer lag-1 correlation "
                                     << constant.imu_residual_rms.at(1).lag1_correlation.transpose();
}

// The joint SE(3) spline: the same rig within 3σ (the split model's posterior σ; the two models
// differ only in how the spline interpolates between knots).
TEST(CameraImuCalibration, TheSE3ModelRecoversTheRigToo) {
  if (kShort) GTEST_SKIP() << kReleaseOnly;
  CameraImuCalibrationOptions options;
  options.model = TrajectoryModel::kSE3;
  options.compute_covariance = false;
  const CameraImuCalibrationResult result = calibrate_camera_imu(default_input(), options);
  EXPECT_TRUE(result.converged) << result.termination;
  const auto& truth = recording().cameras;
  for (std::size_t c = 0; c < truth.size(); ++c) {
    const Eigen::Matrix<double, 6, 1> e = extrinsics_error(result.cameras[c], truth[c].T_c_i);
    const Eigen::Matrix<double, 6, 1>& sigma = *default_result().cameras[c].camera_from_imu_sigma;
    for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(e[i]), 3.0 * sigma[i]) << "camera " << c << " component " << i;
    const double tau_error = result.cameras[c].time_offset_s - ns_to_seconds(truth[c].time_offset_ns);
    EXPECT_LE(std::abs(tau_error), 3.0 * *default_result().cameras[c].time_offset_sigma_s) << "camera " << c;
    std::cout << "SE(3) model camera " << c << ": |dp| = "
              << 1e3 * (result.cameras[c].camera_from_imu.translation() - truth[c].T_c_i.translation()).norm()
              << " mm, dtau = " << 1e3 * tau_error << " ms, reprojection RMS " << result.cameras[c].reprojection_rms_px
              << " px; " << result.iterations << " iterations, solve " << result.solve_time_s << " s\n";
  }
}

// ---------------------------------------------------------------- autodiff

// JacobianMode::kAutodiff (ceres::Jet through the same residuals, one block per frame with the
// Huber loss inside) solves the same problem as the analytic Jacobians: from the same start the
// same Levenberg–Marquardt steps up to round-off (the cost after every iteration), so the same
// T_c_i, τ_c and cost in the same iterations. A 3.5 s recording with every second corner
// (autodiff is the slow one: measured 3.7 s against 0.15 s); the sanitizer build compares the
// first three iterations only (the steps are the same ones, converged or not) on its default
// recording.
TEST(CameraImuCalibration, AutodiffConvergesToTheAnalyticCalibration) {
  const CameraImuCalibrationInput input = kShort ? default_input() : [] {
    simulation::CalibrationSimulationOptions simulation = simulation_options();
    simulation.motion.duration_s = 3.5;
    return calibration_input(simulation::simulate_calibration(simulation), simulation, 2);
  }();
  CameraImuCalibrationOptions options;
  if (kShort) {
    options.max_iterations = 3;
    options.compute_covariance = false;
  }
  std::vector<FitProgress> steps[2];  // every iteration of each solve
  options.progress = [&](const FitProgress& p) { steps[0].push_back(p); };
  const CameraImuCalibrationResult analytic = calibrate_camera_imu(input, options);
  options.jacobians = JacobianMode::kAutodiff;
  options.compute_covariance = false;
  options.progress = [&](const FitProgress& p) { steps[1].push_back(p); };
  const CameraImuCalibrationResult autodiff = calibrate_camera_imu(input, options);
  // The same steps: iteration by iteration the same cost, to round-off (measured: 1e-11 relative;
  // with the Huber loss differentiated through instead of applied as Ceres does, the costs differed
  // from the first step on and autodiff took 23 iterations to analytic's 14).
  for (std::size_t i = 0; i < std::min(steps[0].size(), steps[1].size()); ++i) {
    EXPECT_NEAR(steps[1][i].cost, steps[0][i].cost, 1e-8 * steps[0][i].cost) << "iteration " << i;
    EXPECT_EQ(steps[1][i].step_accepted, steps[0][i].step_accepted) << "iteration " << i;
  }
  std::cout << "analytic: " << analytic.iterations << " iterations, solve " << analytic.solve_time_s
            << " s (Jacobians " << analytic.jacobian_evaluation_time_s << " s); autodiff: " << autodiff.iterations
            << " iterations, solve " << autodiff.solve_time_s << " s (Jacobians " << autodiff.jacobian_evaluation_time_s
            << " s)\n";
  if (!kShort) {
    EXPECT_TRUE(analytic.converged) << analytic.termination;
    EXPECT_TRUE(autodiff.converged) << autodiff.termination;
  }
  // Round-off can decide the last test of the tolerances, one iteration either way.
  EXPECT_NEAR(autodiff.iterations, analytic.iterations, 1);
  EXPECT_EQ(autodiff.solves, analytic.solves);
  EXPECT_NEAR(autodiff.initial_cost, analytic.initial_cost, 1e-9 * analytic.initial_cost);
  EXPECT_NEAR(autodiff.final_cost, analytic.final_cost, 1e-7 * analytic.final_cost);
  ASSERT_EQ(autodiff.cameras.size(), analytic.cameras.size());
  for (std::size_t c = 0; c < analytic.cameras.size(); ++c) {
    const CalibratedCamera &a = analytic.cameras[c], &b = autodiff.cameras[c];
    EXPECT_EQ(b.corners, a.corners) << "camera " << c;
    const Eigen::Matrix<double, 6, 1> d = (a.camera_from_imu.inverse() * b.camera_from_imu).log();
    std::cout << "camera " << c << ": autodiff - analytic |dp| " << 1e3 * d.head<3>().norm() << " mm, |dR| "
              << d.tail<3>().norm() << " rad, dtau " << 1e6 * (b.time_offset_s - a.time_offset_s) << " us\n";
    // Round-off apart: 1 µm, 1 µrad, 10 ns (measured: 1e-8 m, 2e-9 rad, 0.1 ns), and below 1e-3 σ.
    EXPECT_LT(d.head<3>().norm(), 1e-6) << "camera " << c;
    EXPECT_LT(d.tail<3>().norm(), 1e-6) << "camera " << c;
    EXPECT_NEAR(b.time_offset_s, a.time_offset_s, 1e-8) << "camera " << c;
    if (kShort) continue;
    ASSERT_TRUE(a.camera_from_imu_sigma && a.time_offset_sigma_s) << "camera " << c;
    for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(d[i]), 1e-3 * (*a.camera_from_imu_sigma)[i]) << "camera " << c << " " << i;
  }
}

/// Runs the calibration and returns the InvalidArgument's message ("" if none was thrown).
std::string refusal(const CameraImuCalibrationInput& input, CameraImuCalibrationOptions options = {}) {
  try {
    options.compute_covariance = false;
    options.max_iterations = 1;
    calibrate_camera_imu(input, options);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(CameraImuCalibration, RefusesRandomWalkBiasesWithoutARandomWalkInTheNoise) {
  CameraImuCalibrationInput input = default_input();
  input.imu_noise.accelerometer_random_walk = 0.0;
  CameraImuCalibrationOptions options;
  options.bias_model = BiasModel::kRandomWalkSpline;
  EXPECT_NE(refusal(input, options).find("accelerometer_random_walk > 0 as their prior, but it is 0"), std::string::npos)
      << refusal(input, options);
}

// The posterior from ceres::Covariance's sparse QR of the whole Jacobian (the default) against the
// marginalised information: the same solve, the same σ up to round-off.
TEST(CameraImuCalibration, MarginalInformationAndSparseQRGiveTheSamePosterior) {
  CameraImuCalibrationOptions options;
  options.covariance_algorithm = CovarianceAlgorithm::kMarginalInformation;
  const CameraImuCalibrationResult& qr = default_result();
  const CameraImuCalibrationResult marginal = calibrate_camera_imu(default_input(), options);
  ASSERT_EQ(qr.final_cost, marginal.final_cost);
  for (std::size_t c = 0; c < qr.cameras.size(); ++c) {
    ASSERT_TRUE(qr.cameras[c].camera_from_imu_sigma && marginal.cameras[c].camera_from_imu_sigma) << "camera " << c;
    ASSERT_TRUE(qr.cameras[c].time_offset_sigma_s && marginal.cameras[c].time_offset_sigma_s) << "camera " << c;
    const Eigen::Matrix<double, 6, 1>& a = *qr.cameras[c].camera_from_imu_sigma;
    const Eigen::Matrix<double, 6, 1>& b = *marginal.cameras[c].camera_from_imu_sigma;
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(b[i], a[i], 1e-6 * a[i]) << "camera " << c << " T_c_i component " << i;
    EXPECT_NEAR(*marginal.cameras[c].time_offset_sigma_s, *qr.cameras[c].time_offset_sigma_s,
                1e-6 * *qr.cameras[c].time_offset_sigma_s)
        << "camera " << c;
  }
  std::cout << "covariance: sparse QR " << qr.covariance_time_s << " s, marginal information "
            << marginal.covariance_time_s << " s\n";
}

TEST(CameraImuCalibration, OptionsOutOfRangeAreNamedWithTheirValue) {
  struct Case {
    void (*set)(CameraImuCalibrationOptions&);
    const char* expected;
  };
  const Case cases[] = {
      {[](auto& o) { o.pixel_sigma_px = -0.5; }, "pixel_sigma_px = -0.5 is invalid"},
      {[](auto& o) { o.knot_spacing_ns = 0; }, "knot_spacing_ns = 0 is invalid; it must be >= 1"},
      {[](auto& o) { o.huber_scale = std::nan(""); }, "huber_scale = nan is invalid"},
      {[](auto& o) { o.min_frames = 1; }, "min_frames = 1 is invalid; it must be >= 2"},
      {[](auto& o) { o.max_time_offset_s = 0.0; }, "max_time_offset_s = 0 is invalid"},
      {[](auto& o) { o.threads = 0; }, "threads = 0 is invalid"},
      {[](auto& o) { o.max_iterations = 0; }, "max_iterations = 0 is invalid"},
      {[](auto& o) { o.order = 4; }, "order = 4 is not compiled for the calibration; it must be 5"},
      {[](auto& o) { o.model = TrajectoryModel::kSO3; }, "model = so3 cannot be calibrated"},
      {[](auto& o) { o.jacobians = static_cast<JacobianMode>(7); }, "jacobians = 7 is not a JacobianMode"},
  };
  for (const Case& c : cases) {
    CameraImuCalibrationOptions options;
    c.set(options);
    try {
      calibrate_camera_imu(default_input(), options);
      ADD_FAILURE() << "accepted: " << c.expected;
    } catch (const InvalidFitOption& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
  }
}

// The same recording with the corners' σ stated 4× too large and the gyroscope's density 5× too
// small: both are named, the corners as weighing too little, the gyroscope as far above its model.
TEST(CameraImuCalibration, NoiseModelsFarFromTheDataAreNamed) {
  if (kShort) GTEST_SKIP() << kReleaseOnly;
  CameraImuCalibrationInput input = default_input();
  input.imu_noise.gyroscope_noise_density /= 5.0;
  CameraImuCalibrationOptions options;
  options.pixel_sigma_px = 2.0;
  options.compute_covariance = false;
  const CameraImuCalibrationResult result = calibrate_camera_imu(input, options);
  std::string all;
  for (const FitWarning& w : result.warnings) all += w.message + "\n";
  EXPECT_NE(all.find("camera 0: reprojection RMS"), std::string::npos) << all;
  EXPECT_NE(all.find("weigh too little"), std::string::npos) << all;
  EXPECT_NE(all.find("camera 1: reprojection RMS"), std::string::npos) << all;
  EXPECT_NE(all.find("gyroscope: residual RMS"), std::string::npos) << all;
  EXPECT_EQ(all.find("accelerometer"), std::string::npos) << all;
}

TEST(CameraImuCalibration, RefusesACameraWithTooFewFrames) {
  CameraImuCalibrationInput input = default_input();
  std::vector<io::CornerFrame> kept;
  int camera1 = 0;
  for (const io::CornerFrame& frame : input.frames) {
    if (frame.camera != 1 || camera1++ < 5) kept.push_back(frame);
  }
  input.frames = kept;
  const std::string message = refusal(input);
  EXPECT_NE(message.find("camera 1 has 5 usable frames"), std::string::npos) << message;
  EXPECT_NE(message.find("at least 10"), std::string::npos) << message;
}

TEST(CameraImuCalibration, RefusesAnImuThatDoesNotCoverTheFrames) {
  CameraImuCalibrationInput input = default_input();
  input.imu.resize(input.imu.size() / 2);
  const std::string message = refusal(input);
  EXPECT_NE(message.find("do not cover camera 0"), std::string::npos) << message;
}

// A rig turning about its optical axis only, above the board: R_c_i is not determined about the
// other two axes.
TEST(CameraImuCalibration, RefusesARotationAboutOneAxis) {
  auto options = simulation_options();
  const TimeNs t0 = options.motion.t0_ns, dt = 20'000'000;
  const int points = static_cast<int>(6.0 / 0.02) + 3;
  std::vector<SO3d> rotations;
  std::vector<Eigen::Vector3d> positions;
  const SO3d facing_down = SO3d::exp(Eigen::Vector3d(std::numbers::pi, 0.0, 0.0));
  for (int m = 0; m < points; ++m) {
    const double t = 0.02 * m;
    rotations.push_back(facing_down * SO3d::exp(Eigen::Vector3d(0.0, 0.0, 0.6 * std::sin(2.0 * std::numbers::pi * 0.4 * t))));
    positions.push_back(options.target.centre() +
                        Eigen::Vector3d(0.1 * std::sin(2.0 * std::numbers::pi * 0.3 * t), 0.05 * std::cos(t), 0.9));
  }
  const SplitSpline<4> trajectory(t0, dt, rotations, positions);
  const auto sim = simulation::simulate_calibration(options, trajectory);
  CameraImuCalibrationInput input = calibration_input(sim, options);
  for (auto& camera : input.cameras) camera.initial_time_offset_s = 0.003;  // reach the rotation step
  const std::string message = refusal(input);
  EXPECT_NE(message.find("too little rotation"), std::string::npos) << message;
}

}  // namespace
}  // namespace liespline
