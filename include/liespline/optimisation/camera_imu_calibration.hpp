#pragma once
// Camera–IMU calibration (issue 13 item 5): the extrinsics T_c_i and clock offsets τ_c of one or
// more cameras relative to an IMU, jointly with the IMU's trajectory (a spline), gravity and
// gyroscope and accelerometer biases (constant, or random-walk splines), from calibration-target
// corners and IMU samples.
//
//   CameraImuCalibrationInput input{frames, target, {{intrinsics0}, {intrinsics1}}, imu, noise};
//   const CameraImuCalibrationResult result = calibrate_camera_imu(input);
//
// Conventions (corner_residual.hpp): T_c_i maps IMU-frame points into the camera frame (Kalibr's
// T_cam_imu); τ_c is Kalibr's timeshift_cam_imu, t_imu = t_cam + τ_c; the world is the target
// frame; the spline carries T_w_i(t) on the IMU clock. The intrinsics are held at their given
// values, or estimated with the rest (estimate_intrinsics: the given values are the start).
//
// Steps (docs/calibration.md, "The calibration problem"):
//  1. per frame T_c_t from the unprojected corners (estimate_planar_pose); frames it rejects are
//     skipped and counted;
//  2. per camera the angular rates between consecutive frames, Log(R_k⁻¹R_{k+1})/Δt, against the
//     gyroscope's mean over the same interval: τ_c by cross-correlating the angular speeds
//     (estimate_time_offset), then R_c_i and a gyroscope bias (estimate_camera_imu_rotation);
//     the translation of T_c_i starts at 0 (as Kalibr's does) unless a start value is given;
//  3. the spline's control points from the IMU poses T_w_c·T_c_i of the first camera,
//     interpolated at the control points' times; gravity from the mean of R_w_i·a_meas over the
//     recording (its mean acceleration is small); accelerometer bias 0; a random-walk bias spline
//     starts at the constant start value;
//  4. one Levenberg–Marquardt solve of everything (the intrinsics too with estimate_intrinsics): corner residuals (one batch block per camera
//     frame, Huber per corner), gyroscope/accelerometer residuals (one batch block per knot
//     interval) and, for random-walk biases, the random-walk prior; re-solved (at most
//     kMaxCalibrationSolves times) while τ_c moves frames across knots;
//  5. T_c_i, τ_c (and estimated intrinsics) with their posterior σ: ceres::Covariance
//     (SPARSE_QR), or the inverse of the Gauss–Newton information of the calibration blocks
//     marginalised over the rest.
//
// Compiled for the split R³ × SO(3) and the joint SE(3) trajectory at order 5 only (the paper's
// Table 3: K = 5, Δt = 10 ms), one instantiation each per JacobianMode (the autodiff one in a
// translation unit of its own, so that the two compile in parallel), to keep the compile time
// down; other orders and the SO(3) model are refused with InvalidArgument. This header is Ceres-free.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/camera/camera_models.hpp"
#include "liespline/camera/projection_uncertainty.hpp"
#include "liespline/core/time.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/io/corner_observations.hpp"
#include "liespline/io/spline_description.hpp"
#include "liespline/measurements/imu_noise.hpp"
#include "liespline/measurements/samples.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"

namespace liespline {

/// The trajectory order calibrate_camera_imu is compiled for.
inline constexpr int kCalibrationOrder = 5;
/// The most solves (the first, then again while τ_c moves frames across knots).
inline constexpr int kMaxCalibrationSolves = 3;

/// One camera: its intrinsics (fixed, or the start of estimate_intrinsics) and optional start values.
struct CalibrationCamera {
  CameraIntrinsics intrinsics;
  std::optional<SE3d> initial_camera_from_imu;  ///< T_c_i; unset: from the angular rates, translation 0
  std::optional<double> initial_time_offset_s;  ///< τ_c [s]; unset: by cross-correlation
};

struct CameraImuCalibrationInput {
  /// Corner frames of all cameras (CornerFrame::camera indexes `cameras`), camera clock, any order.
  std::vector<io::CornerFrame> frames;
  calibration::CalibrationTarget target{calibration::AprilGrid{}};
  std::vector<CalibrationCamera> cameras;
  /// IMU samples, strictly increasing times, covering the frames (on the IMU clock).
  std::vector<ImuSample> imu;
  ImuNoise imu_noise;  ///< densities and rate_hz as in sensor.yaml (T_BS is not used)
  double gravity_magnitude = 9.81;  ///< |g| [m/s²], held fixed; its direction is estimated
};

/// How the posterior σ are computed; both give the same values up to round-off.
enum class CovarianceAlgorithm {
  /// ceres::Covariance with SPARSE_QR of the whole Jacobian: 0.49 s on the one-minute Table 3
  /// recording (docs/benchmarks.md), where a frame is a 7-row block.
  kCeresSparseQR,
  /// The calibration blocks' information marginalised over the rest (a Schur complement on the
  /// Gauss–Newton matrix): the cross-check, 24× slower there (11.9 s).
  kMarginalInformation,
};

struct CameraImuCalibrationOptions {
  TrajectoryModel model = TrajectoryModel::kSplit;  ///< kSplit or kSE3 (kSO3 has no position)
  int order = kCalibrationOrder;                    ///< only kCalibrationOrder is compiled
  TimeNs knot_spacing_ns = 10'000'000;              ///< Δt, the paper's 10 ms
  /// σ of a corner per pixel axis. 1 px: a corner detector on real images is good to a few tenths
  /// of a pixel at best and worse under blur; too small a σ would let the corners drown the IMU
  /// and shrink the posterior σ below what the data support.
  double pixel_sigma_px = 1.0;
  bool huber = true;          ///< Huber loss on each corner
  double huber_scale = 2.0;   ///< [σ]: corners beyond 2σ count linearly (Gaussian: ~14 % of them)
  int min_frames = 10;        ///< usable frames (planar pose accepted) every camera must have
  double max_time_offset_s = 0.05;  ///< |τ_c| bound of the search and of the solve
  double min_excitation_rad_s = 0.05;  ///< RMS rate every axis must see (estimate_camera_imu_rotation)
  /// The IMU biases over time (trajectory_fitter.hpp): constant, as in the paper's Table 3, or a
  /// linear random-walk spline with knots every bias_knot_spacing_ns and the IMU noise's random
  /// walks as its prior (which must then be > 0), for long recordings or IMUs whose bias drifts.
  BiasModel bias_model = BiasModel::kConstant;
  TimeNs bias_knot_spacing_ns = 1'000'000'000;  ///< Δt_b of the random-walk bias splines
  /// Estimate every camera's intrinsics (all parameters, distortion included) jointly, from the
  /// given values. The target must then be seen at varied distances and angles over the image;
  /// intrinsics the motion does not determine leave the posterior σ unset (warned about).
  bool estimate_intrinsics = false;
  /// How Ceres gets the Jacobians (the fitter's choice, fit_choice_names.hpp): analytic, one block
  /// per camera frame and per IMU knot interval; or ceres::Jet through the same residuals, one block
  /// per camera frame (the trajectory evaluated once, the Huber loss inside) and one per IMU
  /// sample, as the paper's Ceres variants have: the reference the analytic speed-up is measured
  /// against (`liespline demo --calibration`). Both solve the same problem.
  JacobianMode jacobians = JacobianMode::kAnalytic;
  int threads = 1;
  int max_iterations = 50;
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;
  bool compute_covariance = true;  ///< the posterior σ of T_c_i, τ_c and estimated intrinsics
  CovarianceAlgorithm covariance_algorithm = CovarianceAlgorithm::kCeresSparseQR;
  /// Keep every corner's error after the solve in CalibratedCamera::corner_errors (for plots; a
  /// 60 s stereo recording has ~10⁶ corners, so off by default).
  bool keep_corner_errors = false;
  std::function<void(const FitProgress&)> progress;  ///< once per solver iteration
};

/// An IMU sensor whose residuals' lag-1 correlation exceeds this on some axis is warned about:
/// those of a fitting calibration are near −2/π ≈ −0.64 (the spline absorbs the noise below half
/// its knot rate), white noise would give 0, and a slow unmodelled error (a drifting bias held
/// constant) drives it towards 1.
inline constexpr double kSystematicImuCorrelation = 0.25;

/// With estimate_intrinsics: the largest pixel σ of the intrinsics' posterior over the image
/// (CalibratedCamera::intrinsics_pixel_uncertainty) beyond which the result warns that the
/// recording does not determine them. A parameter's own σ cannot say it: ξ and the focal lengths
/// trade off, so ±27 % on fu can be 2 px in the image, and what matters is the image. Measured
/// with the default 1 px corner σ on simulated TUM-VI-like stereo recordings (0.5 px corners):
/// 0.52–0.55 px for 10 s at 20 Hz and 0.60–0.66 px for 6 s (estimates within 3σ), against
/// 2.0–3.8 px for 3.5 s at 10 Hz with every fourth corner, where the estimate slides along the
/// ξ–focal-length ridge (fu 191 → 336 ± 52 px) and α ends 5.3σ off: the linearised σ no longer
/// describe the error there, which is why a limit near the corner σ is a warning.
inline constexpr double kIntrinsicsPixelSigmaLimitPx = 1.0;

/// A corner error component beyond this many σ after the solve counts as an outlier.
inline constexpr double kCornerOutlierSigmas = 3.0;

/// One corner of the solve after it: projected − measured pixel [px] (unweighted, no robust loss).
struct CornerError {
  TimeNs t_ns = 0;         ///< the image time stamp, camera clock
  int corner_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< the measured (u, v)
  Eigen::Vector2d error_px = Eigen::Vector2d::Zero();
};

struct CalibratedCamera {
  SE3d camera_from_imu;                 ///< T_c_i
  SE3d initial_camera_from_imu;         ///< its start value
  /// Posterior σ of T_c_i in its tangent (ρ, φ) [m, rad] at T_c_i·Exp(δ); unset without covariance.
  std::optional<Eigen::Matrix<double, 6, 1>> camera_from_imu_sigma;
  double time_offset_s = 0.0;           ///< τ_c
  double initial_time_offset_s = 0.0;   ///< its start value
  std::optional<double> time_offset_sigma_s;
  /// The intrinsics after the solve: the input's, or the estimate with estimate_intrinsics.
  CameraIntrinsics intrinsics;
  /// With estimate_intrinsics and the covariance: the posterior σ of each parameter (Kalibr's
  /// order, the units of the parameter); else unset.
  std::optional<std::vector<double>> intrinsics_sigma;
  /// The posterior covariance of the intrinsics those σ come from (P×P, the same order).
  std::optional<Eigen::MatrixXd> intrinsics_covariance;
  /// That covariance in pixels: the largest σ with which a fixed direction in the camera frame
  /// lands in the image, over a 9×9 lattice of the whole image (projection_uncertainty.hpp).
  /// Above kIntrinsicsPixelSigmaLimitPx the result warns that the recording does not determine the
  /// intrinsics. Unset without intrinsics_sigma.
  std::optional<ProjectionUncertainty> intrinsics_pixel_uncertainty;
  std::size_t frames = 0;               ///< frames of this camera in the input
  std::size_t frames_used = 0;          ///< in the solve
  std::size_t frames_rejected = 0;      ///< refused by the planar pose (not used at all)
  std::size_t frames_outside = 0;       ///< t + τ_c outside the spline (dropped before the solve)
  std::size_t corners = 0;              ///< corners in the solve
  double reprojection_rms_px = 0.0;     ///< √(mean of the squared error components) [px]
  std::size_t outliers = 0;             ///< corners with a component beyond kCornerOutlierSigmas·σ
  /// With CameraImuCalibrationOptions::keep_corner_errors: every corner of the solve whose
  /// projection is valid, frame after frame in time order; else empty.
  std::vector<CornerError> corner_errors;
};

struct CameraImuCalibrationResult {
  std::vector<CalibratedCamera> cameras;
  /// Constant biases, or the time average of the bias splines [rad/s], [m/s²] (IMU frame).
  Eigen::Vector3d gyroscope_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accelerometer_bias = Eigen::Vector3d::Zero();
  /// With BiasModel::kRandomWalkSpline: the bias splines (Rn, dim 3, order kBiasSplineOrder, on
  /// the IMU clock); else unset.
  std::optional<io::SplineDescription> gyroscope_bias_spline, accelerometer_bias_spline;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();             ///< world (target) frame [m/s²]
  double gyroscope_normalised_rms = 0.0;      ///< RMS of the whitened gyroscope residual components
  double accelerometer_normalised_rms = 0.0;  ///< the same for the accelerometer
  /// The gyroscope's and the accelerometer's residuals against their noise model, per IMU axis
  /// (as the fitter reports them: trajectory_fitter.hpp, SensorResidualRms).
  std::vector<SensorResidualRms> imu_residual_rms;
  /// What is far from its noise model or otherwise doubtful (no convergence, a τ_c at its bound,
  /// no posterior σ, many frames rejected, IMU residuals correlated in time), each in words with
  /// the likely cause.
  std::vector<FitWarning> warnings;
  std::size_t imu_samples = 0;                ///< inside the spline, used
  TimeNs t_min_ns = 0, t_max_ns = 0, dt_ns = 0;  ///< the spline's interval and knot spacing
  std::size_t num_control_points = 0;
  int iterations = 0;          ///< LM iterations over all solves
  int solves = 0;
  double initial_cost = 0.0;   ///< ½‖r‖² at the start of the first solve (robust loss applied)
  double final_cost = 0.0;     ///< at the end of the last
  std::string termination;
  bool converged = false;
  double initialisation_time_s = 0.0, solve_time_s = 0.0, covariance_time_s = 0.0;  ///< wall clock
  /// Parts of solve_time_s as Ceres reports them, summed over the solves [s].
  double jacobian_evaluation_time_s = 0.0, residual_evaluation_time_s = 0.0, linear_solver_time_s = 0.0;
};

/// Throws InvalidArgument (naming what is missing) for: no cameras, a frame of an unknown camera
/// or with a corner id off the target, invalid intrinsics, a model or order not compiled, a
/// camera with fewer than options.min_frames usable frames, IMU samples not strictly increasing
/// or not covering the frames' span (within max_time_offset_s), random-walk biases with a random
/// walk in the IMU noise that is not > 0, a τ_c the angular speeds do not
/// determine (no start value), too little rotation about some axis (the rotation step names it);
/// InvalidFitOption (an InvalidArgument naming the option by its field name and its value) for
/// options out of range.
CameraImuCalibrationResult calibrate_camera_imu(const CameraImuCalibrationInput& input,
                                                const CameraImuCalibrationOptions& options = {});

}  // namespace liespline
