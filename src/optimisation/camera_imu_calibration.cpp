// The camera–IMU calibration problem (camera_imu_calibration.hpp): initialisation from the
// planar poses and angular rates, then one joint Ceres problem over the split spline of order
// kCalibrationOrder, the cameras' T_c_i, τ_c and (optionally) intrinsics, gravity and the IMU
// biases.

#include "liespline/optimisation/camera_imu_calibration.hpp"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "camera_imu_problem.hpp"
#include "fixed_format.hpp"
#include "option_checks.hpp"
#include "liespline/calibration/camera_imu_rotation.hpp"
#include "liespline/calibration/planar_pose.hpp"
#include "liespline/calibration/time_offset_correlation.hpp"
#include "liespline/camera/projection_uncertainty.hpp"
#include "liespline/optimisation/initialisation.hpp"

namespace liespline {
namespace fitting {
namespace {

constexpr int K = kCalibrationOrder;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Option checks name the options by their CameraImuCalibrationOptions paths (option_checks.hpp).
void check_options(const CameraImuCalibrationOptions& o) {
  const auto at_least = [](long long value, long long lo, const char* path) {
    if (value < lo) fail("{0} = " + std::to_string(value) + " is invalid; it must be >= " + std::to_string(lo), {path});
  };
  if (o.model == TrajectoryModel::kSO3) {
    fail("{0} = so3 cannot be calibrated (it has no position); use split or se3", {"model"});
  }
  if (o.order != kCalibrationOrder) {
    fail("{0} = " + std::to_string(o.order) + " is not compiled for the calibration; it must be " +
             std::to_string(kCalibrationOrder),
         {"order"});
  }
  at_least(o.knot_spacing_ns, 1, "knot_spacing_ns");
  require_positive(o.pixel_sigma_px, "pixel_sigma_px");
  require_positive(o.huber_scale, "huber_scale");
  at_least(o.min_frames, 2, "min_frames");
  require_positive(o.max_time_offset_s, "max_time_offset_s");
  if (!std::isfinite(o.min_excitation_rad_s) || o.min_excitation_rad_s < 0.0) {
    fail("{0} = " + number(o.min_excitation_rad_s) + " is invalid; it must be finite and >= 0", {"min_excitation_rad_s"});
  }
  if (o.bias_model == BiasModel::kRandomWalkSpline) at_least(o.bias_knot_spacing_ns, 1, "bias_knot_spacing_ns");
  if (o.jacobians != JacobianMode::kAnalytic && o.jacobians != JacobianMode::kAutodiff) {
    fail("{0} = " + std::to_string(static_cast<int>(o.jacobians)) + " is not a JacobianMode", {"jacobians"});
  }
  at_least(o.threads, 1, "threads");
  at_least(o.max_iterations, 1, "max_iterations");
  require_positive(o.function_tolerance, "function_tolerance");
  require_positive(o.gradient_tolerance, "gradient_tolerance");
  require_positive(o.parameter_tolerance, "parameter_tolerance");
}

void check_input(const CameraImuCalibrationInput& input, const CameraImuCalibrationOptions& options) {
  check_options(options);
  if (input.cameras.empty()) throw InvalidArgument("camera-IMU calibration: no cameras given");
  if (!std::isfinite(input.gravity_magnitude) || !(input.gravity_magnitude > 0.0)) {
    throw InvalidArgument("camera-IMU calibration: gravity magnitude " + std::to_string(input.gravity_magnitude) +
                          " m/s^2 is invalid; it must be finite and > 0");
  }
  for (const CalibrationCamera& camera : input.cameras) camera.intrinsics.check();
  for (const io::CornerFrame& frame : input.frames) {
    if (frame.camera < 0 || frame.camera >= static_cast<int>(input.cameras.size())) {
      throw InvalidArgument("camera-IMU calibration: a frame at " + std::to_string(frame.t_ns) + " ns names camera " +
                            std::to_string(frame.camera) + ", but " + std::to_string(input.cameras.size()) +
                            " cameras are given");
    }
    for (const io::CornerPixel& corner : frame.corners) {
      if (!input.target.is_valid_corner(corner.corner_id)) {
        throw InvalidArgument("camera-IMU calibration: corner id " + std::to_string(corner.corner_id) + " of the frame at " +
                              std::to_string(frame.t_ns) + " ns is not on the target");
      }
    }
  }
  if (input.imu.size() < 3) throw InvalidArgument("camera-IMU calibration: fewer than 3 IMU samples");
  for (std::size_t n = 1; n < input.imu.size(); ++n) {
    if (input.imu[n].t_ns <= input.imu[n - 1].t_ns) {
      throw InvalidArgument("camera-IMU calibration: IMU sample " + std::to_string(n) +
                            " is not later than the one before; times must increase strictly");
    }
  }
  imu_weights(input.imu_noise);  // throws for densities or a rate that are not > 0
  if (options.bias_model == BiasModel::kRandomWalkSpline) {
    for (const auto& [value, name] : {std::pair{input.imu_noise.gyroscope_random_walk, "gyroscope_random_walk"},
                                      std::pair{input.imu_noise.accelerometer_random_walk, "accelerometer_random_walk"}}) {
      if (!std::isfinite(value) || !(value > 0.0)) {
        throw InvalidArgument("camera-IMU calibration: random-walk biases need the IMU noise's " + std::string(name) +
                              " > 0 as their prior, but it is " + number(value));
      }
    }
  }
}

/// Step 1: T_c_t per frame of `camera`, frames in time order.
CameraStart posed_frames(const CameraImuCalibrationInput& input, int camera) {
  CameraStart start;
  std::vector<const io::CornerFrame*> frames;
  for (const io::CornerFrame& frame : input.frames) {
    if (frame.camera == camera) frames.push_back(&frame);
  }
  std::sort(frames.begin(), frames.end(), [](const auto* a, const auto* b) { return a->t_ns < b->t_ns; });
  const CameraIntrinsics& intrinsics = input.cameras[camera].intrinsics;
  for (const io::CornerFrame* frame : frames) {
    std::vector<Eigen::Vector3d> points, bearings;
    for (const io::CornerPixel& corner : frame->corners) {
      Eigen::Vector3d bearing;
      if (!intrinsics.unproject(corner.pixel, &bearing)) continue;
      points.push_back(input.target.corner_position(corner.corner_id));
      bearings.push_back(bearing.normalized());
    }
    try {
      const calibration::PlanarPoseResult pose = calibration::estimate_planar_pose(points, bearings);
      if (pose.valid) {
        start.frames.push_back({frame, pose.camera_from_target.inverse()});
        continue;
      }
    } catch (const InvalidArgument&) {
      // too few or collinear corners: the frame has no pose
    }
    ++start.rejected;
  }
  return start;
}

/// The IMU gyroscope's mean over [t0, t1] (IMU clock); false without samples there.
bool mean_gyroscope(const std::vector<ImuSample>& imu, TimeNs t0, TimeNs t1, Eigen::Vector3d* mean) {
  auto it = std::lower_bound(imu.begin(), imu.end(), t0, [](const ImuSample& s, TimeNs t) { return s.t_ns < t; });
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (; it != imu.end() && it->t_ns <= t1; ++it, ++count) sum += it->gyro;
  if (count == 0) return false;
  *mean = sum / count;
  return true;
}

/// Step 2: τ_c and R_c_i (and a gyroscope bias) from the angular rates between consecutive frames.
void rotation_and_time_offset(const CameraImuCalibrationInput& input, const CameraImuCalibrationOptions& options,
                              int camera, CameraStart& start) {
  const std::string name = "camera-IMU calibration: camera " + std::to_string(camera);
  const auto& frames = start.frames;
  // Rates over intervals longer than a few frame periods (a rejected frame between) are a chord
  // of the motion, not its rate: they are left out.
  std::vector<TimeNs> spacing;
  for (std::size_t k = 1; k < frames.size(); ++k) spacing.push_back(frames[k].frame->t_ns - frames[k - 1].frame->t_ns);
  std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
  const TimeNs longest = 5 * spacing[spacing.size() / 2] / 2;
  struct Rate {
    TimeNs t0, t1;
    Eigen::Vector3d omega;
  };
  std::vector<Rate> rates;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const TimeNs t0 = frames[k - 1].frame->t_ns, t1 = frames[k].frame->t_ns;
    if (t1 - t0 > longest) continue;
    const SO3d step = frames[k - 1].world_from_camera.rotation().inverse() * frames[k].world_from_camera.rotation();
    rates.push_back({t0, t1, step.log() / ns_to_seconds(t1 - t0)});
  }
  if (input.cameras[camera].initial_time_offset_s) {
    start.time_offset_s = *input.cameras[camera].initial_time_offset_s;
  } else {
    // The camera's speed is the mean over a frame interval, stamped at its middle; the IMU's is
    // sampled at its rate. The frame-rate signal smooths the peaks (docs/calibration.md gives the
    // resulting bias); the joint solve removes what is left.
    std::vector<calibration::ScalarSample> camera_speed, imu_speed;
    for (const Rate& r : rates) camera_speed.push_back({r.t0 + (r.t1 - r.t0) / 2, r.omega.norm()});
    for (const ImuSample& s : input.imu) imu_speed.push_back({s.t_ns, s.gyro.norm()});
    if (camera_speed.size() < 3) throw InvalidArgument(name + ": fewer than 3 consecutive frames for the angular rates");
    const calibration::TimeOffsetResult tau = calibration::estimate_time_offset(
        camera_speed, imu_speed, {.max_offset_ns = seconds_to_ns(options.max_time_offset_s)});
    if (!tau.valid) {
      throw InvalidArgument(name + ": the time offset is not determined by the angular speeds (" + tau.why_not +
                            "); give initial_time_offset_s");
    }
    start.time_offset_s = tau.offset_s;
  }
  const TimeNs tau_ns = seconds_to_ns(start.time_offset_s);
  std::vector<Eigen::Vector3d> camera_rates, imu_rates;
  for (const Rate& r : rates) {
    Eigen::Vector3d gyro;
    if (!mean_gyroscope(input.imu, r.t0 + tau_ns, r.t1 + tau_ns, &gyro)) continue;
    camera_rates.push_back(r.omega);
    imu_rates.push_back(gyro);
  }
  if (camera_rates.size() < 3) throw InvalidArgument(name + ": fewer than 3 frame intervals with IMU samples");
  const calibration::CameraImuRotationResult rotation = calibration::estimate_camera_imu_rotation(
      camera_rates, imu_rates, {.estimate_gyro_bias = true, .min_excitation_rad_s = options.min_excitation_rad_s});
  if (!rotation.valid) throw InvalidArgument(name + ": too little rotation for the calibration: " + rotation.why_not);
  start.gyroscope_bias = rotation.gyro_bias;
  start.camera_from_imu = input.cameras[camera].initial_camera_from_imu.value_or(
      SE3d(rotation.camera_from_imu, Eigen::Vector3d::Zero()));
}

/// Step 3: the knot grid over the frames' IMU times and the start values of the unknowns.
CalibrationUnknowns start_values(const CameraImuCalibrationInput& input, const CameraImuCalibrationOptions& options,
                      const std::vector<CameraStart>& starts) {
  // The frames' times on the camera clocks widened by the largest |τ_c|, where the IMU has
  // samples: room for τ_c to move every frame, and knots that do not depend on the start values
  // of τ_c (so that solves from different starts solve the same problem).
  TimeNs first = std::numeric_limits<TimeNs>::max(), last = std::numeric_limits<TimeNs>::min();
  for (const CameraStart& s : starts) {
    first = std::min(first, s.frames.front().frame->t_ns);
    last = std::max(last, s.frames.back().frame->t_ns);
  }
  const TimeNs margin = seconds_to_ns(options.max_time_offset_s);
  first = std::max(first - margin, input.imu.front().t_ns);
  last = std::min(last + margin, input.imu.back().t_ns);
  CalibrationUnknowns x{KnotGrid::covering(first, last, options.knot_spacing_ns, K), options.model == TrajectoryModel::kSE3};
  // The IMU poses of the first camera's frames, T_w_i = T_w_c·T_c_i at t + τ_c, interpolated at
  // the control points (as the fitter starts).
  std::vector<PoseSample> poses;
  const TimeNs tau0 = seconds_to_ns(starts.front().time_offset_s);
  for (const PosedFrame& f : starts.front().frames) {
    const SE3d X = f.world_from_camera * starts.front().camera_from_imu;
    poses.push_back({f.frame->t_ns + tau0, X.rotation(), X.translation()});
  }
  for (const PoseSample& p : initial_control_points(x.grid, poses)) {
    if (x.se3) {
      x.poses.push_back(SE3d(p.rotation, p.position).parameters());
    } else {
      x.rotations.push_back(p.rotation.parameters());
      x.positions.push_back(p.position);
    }
  }
  // The mean specific force in the world is −g plus the mean acceleration, which is small over a
  // recording that starts and ends at low speed.
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  for (const ImuSample& s : input.imu) {
    if (s.t_ns >= poses.front().t_ns && s.t_ns <= poses.back().t_ns)
      up += interpolate_pose(poses, static_cast<double>(s.t_ns)).rotation.act(s.accel);
  }
  x.gravity = -up.normalized() * input.gravity_magnitude;
  // Both bias models over the trajectory's interval; the accelerometer bias starts at 0.
  const auto bias = [&](const Eigen::Vector3d& initial) {
    return BiasBlocks(options.bias_model, x.grid.t_min_ns(), x.grid.t_max_ns(), options.bias_knot_spacing_ns, initial);
  };
  x.gyroscope_bias = bias(starts.front().gyroscope_bias);
  x.accelerometer_bias = bias(Eigen::Vector3d::Zero());
  for (const CalibrationCamera& camera : input.cameras) {
    x.intrinsics.push_back(Eigen::Map<const Eigen::VectorXd>(camera.intrinsics.parameters.data(),
                                                             Eigen::Index(camera.intrinsics.parameters.size())));
  }
  for (const CameraStart& s : starts) {
    x.camera_from_imu.push_back(s.camera_from_imu.parameters());
    x.tau0_s.push_back(s.time_offset_s);
    x.delta_tau_s.push_back(0.0);
  }
  return x;
}

/// What in the result is far from its noise model or otherwise doubtful (CameraImuCalibrationResult::warnings).
std::vector<FitWarning> calibration_warnings(const CameraImuCalibrationResult& result,
                                             const CameraImuCalibrationOptions& options) {
  std::vector<FitWarning> warnings = noise_model_warnings(result.imu_residual_rms);
  // The IMU residuals of a fitting calibration alternate in sign: the spline absorbs their lower
  // half-spectrum, leaving a lag-1 correlation near −2/π (camera_imu_calibration.hpp). Positive
  // correlation is a slow error the model does not explain, although the RMS may still look fine
  // (a drifting bias held constant: RMS 1.1–1.8, lag-1 up to 0.87, T_c_i 9σ off in the tests).
  for (const SensorResidualRms& imu : result.imu_residual_rms) {
    Eigen::Index axis = 0;
    const double correlation = imu.lag1_correlation.maxCoeff(&axis);
    const bool named = std::any_of(warnings.begin(), warnings.end(), [&](const FitWarning& w) { return w.sensor == imu.sensor; });
    if (named || !(correlation > kSystematicImuCorrelation)) continue;
    warnings.push_back({imu.sensor, imu.sensor + ": the residuals are correlated in time (lag-1 correlation " +
                                        fixed(correlation, 2) + " on " + "xyz"[axis] +
                                        ", where a fitting calibration gives about -0.6): an error the model does not "
                                        "explain, most often a bias that drifts (use random-walk biases, bias_model), or "
                                        "noise densities far too small; T_c_i and the time offsets may be off by more "
                                        "than their sigma"});
  }
  if (!result.converged) {
    warnings.push_back({"solver", "the solver did not converge (" + result.termination +
                                      "): the calibration may be off; allow more iterations (max_iterations " +
                                      std::to_string(options.max_iterations) + ") or give better start values"});
  }
  for (std::size_t c = 0; c < result.cameras.size(); ++c) {
    const CalibratedCamera& camera = result.cameras[c];
    const std::string name = "camera " + std::to_string(c);
    const double level = camera.reprojection_rms_px / options.pixel_sigma_px;
    if (level > kNoiseModelFactor) {
      warnings.push_back({name, name + ": reprojection RMS " + fixed(camera.reprojection_rms_px, 3) + " px is " +
                                    fixed(level, 1) + "x the corner sigma of " + fixed(options.pixel_sigma_px, 3) +
                                    " px: intrinsics that do not fit this camera, a rolling shutter, mis-detected "
                                    "corners, or a pixel sigma set too small; the posterior sigmas are too optimistic"});
    } else if (camera.corners > 0 && level < 1.0 / kNoiseModelFactor) {
      warnings.push_back({name, name + ": reprojection RMS " + fixed(camera.reprojection_rms_px, 3) + " px is only " +
                                    fixed(level, 2) + "x the corner sigma of " + fixed(options.pixel_sigma_px, 3) +
                                    " px: the corners weigh too little against the IMU and the posterior sigmas "
                                    "are pessimistic; a pixel sigma near the RMS weighs them right"});
    }
    // Gaussian corners put ~0.5 % beyond 3σ on some axis; a few percent is a distribution with tails.
    const double outlier_share = camera.corners ? double(camera.outliers) / double(camera.corners) : 0.0;
    if (outlier_share > 0.02) {
      warnings.push_back({name, name + ": " + std::to_string(camera.outliers) + " of " + std::to_string(camera.corners) +
                                    " corners (" + fixed(100.0 * outlier_share, 1) + " %) lie beyond " +
                                    fixed(kCornerOutlierSigmas, 0) + " sigma: mis-detected corners or a camera model "
                                    "that does not fit the lens"});
    }
    if (camera.frames > 0 && double(camera.frames_rejected) > 0.1 * double(camera.frames)) {
      warnings.push_back({name, name + ": " + std::to_string(camera.frames_rejected) + " of " +
                                    std::to_string(camera.frames) + " frames have no target pose (too few corners, "
                                    "corners on one line, or corners the intrinsics do not unproject) and are not used"});
    }
    if (std::abs(camera.time_offset_s) >= options.max_time_offset_s * (1.0 - 1e-6)) {
      warnings.push_back({name, name + ": the time offset " + fixed(1e3 * camera.time_offset_s, 3) +
                                    " ms is at its bound (max_time_offset_s " + fixed(options.max_time_offset_s, 3) +
                                    " s): the true offset may be larger; raise the bound"});
    }
    if (const auto& pixel = camera.intrinsics_pixel_uncertainty; pixel && pixel->max_sigma_px > kIntrinsicsPixelSigmaLimitPx) {
      warnings.push_back({name, name + ": the recording does not determine the intrinsics: with their posterior "
                                    "covariance a direction in the camera frame lands within " +
                                    fixed(pixel->max_sigma_px, 2) + " px (1 sigma) near pixel (" +
                                    fixed(pixel->at_pixel.x(), 0) + ", " + fixed(pixel->at_pixel.y(), 0) +
                                    "), more than " + fixed(kIntrinsicsPixelSigmaLimitPx, 1) +
                                    " px; show the target at varied distances and angles over the whole image, or "
                                    "hold the intrinsics fixed at a camera calibration's; the estimate, T_c_i and the "
                                    "time offset may be off by more than their sigma"});
    }
    if (options.compute_covariance && (!camera.camera_from_imu_sigma || !camera.time_offset_sigma_s ||
                                       (options.estimate_intrinsics && !camera.intrinsics_sigma))) {
      warnings.push_back({name, name + ": no posterior sigma: the problem is rank deficient at the solution, some "
                                    "unknown is not determined by the data (too little rotation or acceleration, or, "
                                    "with estimated intrinsics, too few views of the target across the image)"});
    }
  }
  return warnings;
}

void set_intrinsics_covariance(const Eigen::MatrixXd& covariance, CalibratedCamera& camera) {
  const Eigen::VectorXd sigma = covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  camera.intrinsics_sigma = std::vector<double>(sigma.data(), sigma.data() + sigma.size());
  camera.intrinsics_covariance = covariance;
}

/// Σ of T_c_i, τ_c and estimated intrinsics per camera from ceres::Covariance (a sparse QR of the
/// whole Jacobian).
void ceres_covariance_sigmas(ceres::Problem& problem, CalibrationUnknowns& x, std::vector<CalibratedCamera>& cameras) {
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    if (!problem.HasParameterBlock(x.camera_from_imu[c].data())) continue;
    blocks.emplace_back(x.camera_from_imu[c].data(), x.camera_from_imu[c].data());
    blocks.emplace_back(&x.delta_tau_s[c], &x.delta_tau_s[c]);
    if (!problem.IsParameterBlockConstant(x.intrinsics[c].data()))
      blocks.emplace_back(x.intrinsics[c].data(), x.intrinsics[c].data());
  }
  if (!covariance.Compute(blocks, &problem)) return;  // rank-deficient: left unset
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    if (!problem.HasParameterBlock(x.camera_from_imu[c].data())) continue;
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> C;
    double variance = 0.0;
    if (covariance.GetCovarianceBlockInTangentSpace(x.camera_from_imu[c].data(), x.camera_from_imu[c].data(),
                                                    C.data()) &&
        C.allFinite()) {
      cameras[c].camera_from_imu_sigma = C.diagonal().cwiseMax(0.0).cwiseSqrt();
    }
    if (covariance.GetCovarianceBlock(&x.delta_tau_s[c], &x.delta_tau_s[c], &variance) && std::isfinite(variance) &&
        variance >= 0.0) {
      cameras[c].time_offset_sigma_s = std::sqrt(variance);
    }
    const Eigen::Index n = x.intrinsics[c].size();
    Eigen::MatrixXd C_intrinsics(n, n);  // symmetric: the storage order does not matter
    if (!problem.IsParameterBlockConstant(x.intrinsics[c].data()) &&
        covariance.GetCovarianceBlock(x.intrinsics[c].data(), x.intrinsics[c].data(), C_intrinsics.data()) &&
        C_intrinsics.allFinite()) {
      set_intrinsics_covariance(C_intrinsics, cameras[c]);
    }
  }
}

/// The same Σ from the Gauss–Newton information H = JᵀJ at the solution (the robust loss
/// applied, as ceres::Covariance has it), marginalised over the rest: with the blocks ordered
/// t (the trajectory, the biases and gravity), c (T_c_i, τ_c and estimated intrinsics of every camera),
///   Σ_cc = S⁻¹,   S = H_cc − H_ct·H_tt⁻¹·H_tc   (the Schur complement),
/// with a sparse Cholesky factor of H_tt (a residual touches K consecutive control points, plus a
/// few bias and gravity columns, which the fill-reducing ordering puts last). Equal to the QR's Σ
/// up to round-off; the cross-check, slower than the QR since a frame is a 7-row block
/// (docs/benchmarks.md).
void marginal_information_sigmas(ceres::Problem& problem, CalibrationUnknowns& x,
                                 std::vector<CalibratedCamera>& cameras) {
  std::vector<double*> blocks;
  int tangent = 0;
  const auto add = [&](double* block) {
    if (!problem.HasParameterBlock(block) || problem.IsParameterBlockConstant(block)) return -1;
    blocks.push_back(block);
    const int offset = tangent;
    tangent += problem.ParameterBlockTangentSize(block);
    return offset;
  };
  for (auto& X : x.poses) add(X.data());
  for (auto& R : x.rotations) add(R.data());
  for (auto& p : x.positions) add(p.data());
  for (double* b : x.gyroscope_bias.estimated_blocks()) add(b);
  for (double* b : x.accelerometer_bias.estimated_blocks()) add(b);
  add(x.gravity.data());
  const int marginalised = tangent;
  std::vector<int> extrinsics(cameras.size(), -1), time_offset(cameras.size(), -1), intrinsics(cameras.size(), -1);
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    extrinsics[c] = add(x.camera_from_imu[c].data());
    time_offset[c] = add(&x.delta_tau_s[c]);
    intrinsics[c] = add(x.intrinsics[c].data());
  }
  const int calibration = tangent - marginalised;

  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = blocks;
  evaluate.apply_loss_function = true;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &crs)) return;
  const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>> J(
      crs.num_rows, crs.num_cols, static_cast<Eigen::Index>(crs.values.size()), crs.rows.data(), crs.cols.data(),
      crs.values.data());
  const Eigen::SparseMatrix<double> H = (J.transpose() * J).pruned();
  const Eigen::SparseMatrix<double> H_tt = H.topLeftCorner(marginalised, marginalised);
  const Eigen::MatrixXd H_tc = H.topRightCorner(marginalised, calibration);
  const Eigen::MatrixXd H_cc = H.bottomRightCorner(calibration, calibration);
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> H_tt_factor(H_tt);
  if (H_tt_factor.info() != Eigen::Success) return;  // the trajectory, biases or gravity are not determined
  const Eigen::MatrixXd S = H_cc - H_tc.transpose() * H_tt_factor.solve(H_tc);
  // Rank deficiency (an unobservable calibration direction): an eigenvalue at round-off level.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(S);
  if (eigen.info() != Eigen::Success || !(eigen.eigenvalues().minCoeff() > 1e-12 * eigen.eigenvalues().maxCoeff())) return;
  const Eigen::MatrixXd Sigma =
      eigen.eigenvectors() * eigen.eigenvalues().cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    const int e = extrinsics[c] - marginalised, tau = time_offset[c] - marginalised;
    if (extrinsics[c] >= 0) cameras[c].camera_from_imu_sigma = Sigma.diagonal().segment<6>(e).cwiseSqrt();
    if (time_offset[c] >= 0) cameras[c].time_offset_sigma_s = std::sqrt(Sigma(tau, tau));
    if (intrinsics[c] >= 0) {
      const Eigen::Index first = intrinsics[c] - marginalised, n = Eigen::Index(x.intrinsics[c].size());
      set_intrinsics_covariance(Sigma.block(first, first, n, n), cameras[c]);
    }
  }
}

}  // namespace

void posterior_sigmas(ceres::Problem& problem, CalibrationUnknowns& x, std::vector<CalibratedCamera>& cameras,
                      CovarianceAlgorithm algorithm) {
  if (algorithm == CovarianceAlgorithm::kCeresSparseQR) ceres_covariance_sigmas(problem, x, cameras);
  else marginal_information_sigmas(problem, x, cameras);
}

CalibrationStart initialise_calibration(const CameraImuCalibrationInput& input,
                                        const CameraImuCalibrationOptions& options,
                                        CameraImuCalibrationResult& result) {
  const Clock::time_point start = Clock::now();
  check_input(input, options);
  result.cameras.resize(input.cameras.size());
  std::vector<CameraStart> starts;
  for (int c = 0; c < static_cast<int>(input.cameras.size()); ++c) {
    starts.push_back(posed_frames(input, c));
    CalibratedCamera& out = result.cameras[c];
    out.frames = starts.back().frames.size() + starts.back().rejected;
    out.frames_rejected = starts.back().rejected;
    if (starts.back().frames.size() < static_cast<std::size_t>(options.min_frames)) {
      throw InvalidArgument("camera-IMU calibration: camera " + std::to_string(c) + " has " +
                            std::to_string(starts.back().frames.size()) + " usable frames (" +
                            std::to_string(out.frames) + " given, " + std::to_string(out.frames_rejected) +
                            " without a target pose); at least " + std::to_string(options.min_frames) + " are needed");
    }
    // The IMU must cover the frames (up to the largest clock offset allowed) for the rates and the spline.
    const TimeNs slack = seconds_to_ns(options.max_time_offset_s);
    const TimeNs first = starts.back().frames.front().frame->t_ns, last = starts.back().frames.back().frame->t_ns;
    if (input.imu.front().t_ns > first + slack || input.imu.back().t_ns < last - slack) {
      std::ostringstream msg;
      msg << "camera-IMU calibration: the IMU samples [" << input.imu.front().t_ns << ", " << input.imu.back().t_ns
          << "] ns do not cover camera " << c << "'s frames [" << first << ", " << last
          << "] ns (within the largest time offset, " << options.max_time_offset_s << " s)";
      throw InvalidArgument(msg.str());
    }
    rotation_and_time_offset(input, options, c, starts.back());
    out.initial_camera_from_imu = starts.back().camera_from_imu;
    out.initial_time_offset_s = starts.back().time_offset_s;
  }
  CalibrationUnknowns x = start_values(input, options, starts);
  result.initialisation_time_s = seconds_since(start);
  return {std::move(starts), std::move(x)};
}

void finish_calibration(const CameraImuCalibrationInput& input, const CameraImuCalibrationOptions& options,
                        const CalibrationUnknowns& x, CameraImuCalibrationResult& result) {
  for (std::size_t c = 0; c < result.cameras.size(); ++c) {
    result.cameras[c].camera_from_imu = SE3d::from_parameters_projected(x.camera_from_imu[c]);
    result.cameras[c].time_offset_s = x.tau0_s[c] + x.delta_tau_s[c];
    result.cameras[c].intrinsics = input.cameras[c].intrinsics;
    const Eigen::VectorXd& estimate = x.intrinsics[c];
    result.cameras[c].intrinsics.parameters.assign(estimate.data(), estimate.data() + estimate.size());
    if (result.cameras[c].intrinsics_covariance) {
      result.cameras[c].intrinsics_pixel_uncertainty =
          projection_uncertainty(result.cameras[c].intrinsics, *result.cameras[c].intrinsics_covariance);
    }
  }
  result.gyroscope_bias = x.gyroscope_bias.result(result.gyroscope_bias_spline);
  result.accelerometer_bias = x.accelerometer_bias.result(result.accelerometer_bias_spline);
  result.gravity = x.gravity;
  result.imu_samples = 0;
  for (const ImuSample& s : input.imu) result.imu_samples += x.grid.contains(s.t_ns) ? 1 : 0;
  result.t_min_ns = x.grid.t_min_ns();
  result.t_max_ns = x.grid.t_max_ns();
  result.dt_ns = x.grid.dt_ns;
  result.num_control_points = x.grid.num_control_points;
  result.warnings = calibration_warnings(result, options);
}

}  // namespace fitting

CameraImuCalibrationResult calibrate_camera_imu(const CameraImuCalibrationInput& input,
                                                const CameraImuCalibrationOptions& options) {
  constexpr int K = kCalibrationOrder;
  CameraImuCalibrationResult result;
  fitting::CalibrationStart start = fitting::initialise_calibration(input, options, result);
  if (options.jacobians == JacobianMode::kAutodiff) {
    fitting::solve_calibration_by_autodiff(input, options, start, result);
  } else if (start.x.se3) {
    fitting::solve_calibration<SE3PoseModel<K>>(input, options, start, fitting::AnalyticBlocks{}, result);
  } else {
    fitting::solve_calibration<SplitPoseModel<K>>(input, options, start, fitting::AnalyticBlocks{}, result);
  }
  fitting::finish_calibration(input, options, start.x, result);
  return result;
}

}  // namespace liespline
