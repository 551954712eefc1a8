#pragma once
// Continuous-time trajectory fitting: a uniform B-spline (joint SE(3), split R^3 × SO(3) or SO(3)
// alone) fitted by Ceres Levenberg–Marquardt to pose and IMU measurements, with smoothness priors,
// IMU biases, gravity on the sphere, an IMU-to-body rotation and an IMU clock offset.
//
//   FitInput input{poses, imu};
//   FitOptions options;                              // split model, K = 4, knot spacing chosen from the data
//   options.imu = ImuFitOptions{.noise = io::read_imu_noise("sensor.yaml")};
//   const FitResult fit = fit_trajectory(input, options);
//   std::cout << format_report(fit.report);
//
// Conventions (those of the whole library): times int64 ns; a pose is the body frame in the world
// frame (R body → world, p the body origin in world coordinates); quaternions x, y, z, w; angular
// rates and rotation errors in the body frame, errors of a rotation are Log(R_meas⁻¹·R(t));
// gravity is the world gravity vector g (e.g. (0, 0, −9.81) m/s² in a z-up world, so an IMU at
// rest reads +9.81 upwards). The IMU residuals are those of residuals/imu_residuals.hpp:
//   gyroscope      e = R_BIᵀ ω(t + τ) + b_g(t) − ω_meas
//   accelerometer  e = R_BIᵀ R(t + τ)ᵀ(p̈(t + τ) − g) + b_a(t) − a_meas
// with t the IMU time stamp and τ the IMU clock offset (imu_time_offset_s: the trajectory time of
// an IMU sample is its stamp plus τ).
//
// Runtime choices (model, order) are dispatched to explicit instantiations in the compiled
// library liespline::fit (src/optimisation, one per model and order of fit_orders.hpp); this
// header is Ceres-free (core and io types only).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "liespline/core/errors.hpp"
#include "liespline/measurements/samples.hpp"
#include "liespline/core/time.hpp"
#include "liespline/groups/so3.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/read_options.hpp"
#include "liespline/io/spline_description.hpp"
#include "liespline/optimisation/fit_orders.hpp"  // generated from the CMake list of compiled orders

namespace liespline {

// The choices below (and io::DuplicatePolicy) have one name each, shared by the CLI and Python:
// fit_choice_names.hpp.

/// Which spline represents the trajectory.
enum class TrajectoryModel {
  kSplit,  ///< R^3 × SO(3): a position spline and a rotation spline on the same knots
  kSE3,    ///< joint SE(3) cumulative spline
  kSO3,    ///< orientation only (poses contribute their rotation, the IMU its gyroscope)
};

/// How Ceres gets the Jacobians of every residual.
enum class JacobianMode {
  kAnalytic,  ///< our analytic Jacobians (include/liespline/jacobians)
  kAutodiff,  ///< ceres::Jet through our O(k) recurrences, one residual block per measurement: a check
              ///< of the analytic Jacobians (the prior work's product rule lives in bench/ and tests/)
};

/// How the measurements of one sensor are grouped into Ceres residual blocks (analytic Jacobians).
enum class ResidualBlocks {
  /// One block per sensor and knot interval, over all of that sensor's samples in the interval:
  /// the segment's increments and their Jacobians are formed once for all of its samples, and
  /// Ceres handles ~10x fewer blocks. A robust loss still acts on each sample (its residual and
  /// Jacobian are rescaled inside the block so that the cost and gradient are those of the
  /// per-measurement formulation).
  kPerSegment,
  /// One block per measurement: the paper's formulation (docs/mathematics.md §5.1), for comparison.
  kPerMeasurement,
};

/// Robust loss on the pose and IMU residuals (never on priors), with its scale in whitened (σ) units.
enum class RobustLoss { kNone, kHuber, kCauchy };

/// What to do with a measurement outside the spline's interval (FitOptions::interval_*).
enum class OutOfRangePolicy {
  kThrow,  ///< liespline::OutOfRange naming the list, the index, the time and the interval
  kDrop,   ///< leave it out; FitReport::dropped_poses / dropped_imu count them
};

/// IMU bias over time.
enum class BiasModel {
  kConstant,          ///< one value per sensor for the whole fit
  kRandomWalkSpline,  ///< a linear R^3 spline (order kBiasSplineOrder = 2), knots every bias_knot_spacing_ns,
                      ///< with the random-walk prior b_{m+1} − b_m ~ N(0, σ_b²·Δt_b·𝟙) between control points
                      ///< (the random walk sampled at the knots, linearly interpolated)
};

/// Order of the bias splines of BiasModel::kRandomWalkSpline (linear, continuous: a random walk has
/// no smoother derivative to follow).
inline constexpr int kBiasSplineOrder = 2;

/// Isotropic noise of a pose measurement: each residual component is error/σ.
struct PoseNoise {
  double position_sigma_m = 0.01;      ///< [m], per world axis of p(t) − p_meas
  double rotation_sigma_rad = 0.01;    ///< [rad], per body axis of Log(R_meas⁻¹·R(t))
};

/// The IMU part of a fit. Without poses only the SO(3) model with the gyroscope is well posed
/// (the gyroscope bias is then not observable and must not be estimated).
struct ImuFitOptions {
  /// Noise as in EuRoC/Kalibr sensor.yaml (continuous densities and random walks, rate_hz).
  /// Per-sample σ = density·√rate_hz (sqrt_information.hpp); T_BS is ignored (see imu_to_body).
  io::ImuNoise noise;
  /// R_BI: rotates IMU-frame vectors into the body frame (identity: the IMU is the body frame).
  /// The IMU sits at the body origin; a lever arm is not modelled.
  SO3d imu_to_body;
  bool use_gyroscope = true;
  bool use_accelerometer = true;  ///< not with TrajectoryModel::kSO3 (it has no position)
  bool estimate_gyroscope_bias = true;      ///< false: held at initial_gyroscope_bias
  bool estimate_accelerometer_bias = true;  ///< false: held at initial_accelerometer_bias
  BiasModel bias_model = BiasModel::kConstant;
  TimeNs bias_knot_spacing_ns = 1'000'000'000;  ///< Δt_b of the bias splines [ns]
  /// Start values [rad/s], [m/s²] in the IMU frame; std::nullopt: the gyroscope bias from the mean
  /// of ω_meas − R_BIᵀω over the pose-initialised trajectory, the accelerometer bias zero.
  std::optional<Eigen::Vector3d> initial_gyroscope_bias;
  std::optional<Eigen::Vector3d> initial_accelerometer_bias;
  /// World gravity g [m/s²]. Its magnitude stays fixed; with estimate_gravity its direction is
  /// estimated on the 2-sphere, starting (when poses exist) from the mean of p̈ − R·R_BI·a_meas
  /// over the first second of IMU data (scaled to |gravity|).
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  bool estimate_gravity = true;
  bool estimate_imu_rotation = false;  ///< estimate R_BI (starting from imu_to_body)
  /// Estimate the IMU clock offset τ [s], bounded by |τ| ≤ max_time_offset_s. The fit first solves
  /// with τ held at initial_time_offset_s, then frees τ from that minimum, so its final cost is
  /// never above the fit without the offset (FitReport::final_cost_without_time_offset): the same
  /// residuals, none dropped; an IMU sample whose t + τ falls outside the spline's interval is
  /// evaluated on the end segment's polynomial continued past the end. τ enters every residual
  /// continuously (through the time Jacobian); the report gives τ with its posterior σ.
  bool estimate_time_offset = false;
  double initial_time_offset_s = 0.0;
  double max_time_offset_s = 0.05;
};

/// Smoothness prior: the derivative of order `derivative` (2: body angular acceleration ω̇ and
/// world p̈; 3: jerk ω̈ and p⃛; for SE(3) the body twist's derivatives) pulled to zero at samples
/// every 1/rate_hz seconds, as the discretised integral ∫‖x⁽ⁿ⁾‖²/q dt of a white-noise model:
/// per-sample σ = density/√Δs (sqrt_information.hpp, random_walk_derivative_sigma). It keeps gaps
/// in the data well posed.
struct SmoothnessPrior {
  int derivative = 3;              ///< 2 (acceleration) or 3 (jerk)
  double rotation_density = 1.0;   ///< √q of the rotation part [rad/s^n·√s]
  double position_density = 1.0;   ///< √q of the position part [m/s^n·√s] (ignored for kSO3)
  double rate_hz = 0.0;            ///< prior samples per second; 0: four per knot interval
};

/// One solver iteration, as Ceres reports it (ceres::IterationSummary).
struct FitProgress {
  int iteration = 0;
  double cost = 0.0;                ///< ½‖r‖² after the iteration
  double cost_change = 0.0;
  double gradient_max_norm = 0.0;
  double elapsed_s = 0.0;           ///< since the solve started
  bool step_accepted = false;
};

struct FitOptions {
  TrajectoryModel model = TrajectoryModel::kSplit;
  int order = 4;                             ///< spline order K (degree K − 1), one of kFitOrders
                                             ///< (fit_orders.hpp; kAutodiffFitOrders with autodiff)
  /// The largest knot spacing Δt [ns], > 0; std::nullopt (the default): chosen from the data by
  /// held-out residuals (docs/fitting.md, "Knot spacing"): fits on every other measurement with
  /// Δt = kAutoKnotSpacingStartNs, halved while the residuals at the left-out measurements
  /// improve (FitReport::knot_spacing_trials). Either way the spacing is shortened (by less than
  /// Δt/segments) so that a whole number of segments spans the interval exactly.
  std::optional<TimeNs> knot_spacing_ns;
  /// The spline's interval [t_min, t_max]; each unset end defaults to the earliest / latest
  /// measurement used. t0 = t_min, and the last knot is t_max (to within 1 ns per segment): no
  /// stretch of the spline lies beyond the data.
  std::optional<TimeNs> interval_begin_ns, interval_end_ns;
  OutOfRangePolicy out_of_range = OutOfRangePolicy::kThrow;
  /// Equal consecutive time stamps within a list: kError throws (naming both), kKeepFirst keeps
  /// the first and counts the others in FitReport::duplicate_poses / duplicate_imu (as the
  /// readers' io::ReadOptions::duplicates does for files).
  io::DuplicatePolicy duplicates = io::DuplicatePolicy::kError;

  PoseNoise pose_noise;
  bool use_pose_rotation = true;
  bool use_pose_position = true;  ///< ignored for kSO3

  std::optional<ImuFitOptions> imu;  ///< IMU residuals only when set (and FitInput::imu not empty)
  std::optional<SmoothnessPrior> smoothness;
  /// Without a smoothness prior: when some control point has no measurement inside its support
  /// (a gap in the data), add an acceleration prior whose densities come from the data (the RMS
  /// of the initial trajectory's acceleration and angular acceleration, times √1 s: a weak prior
  /// that the measurements dominate wherever there are any), reported in FitReport::bridging_prior.
  /// false: such a gap is an InvalidArgument naming it.
  bool bridge_gaps = true;

  JacobianMode jacobians = JacobianMode::kAnalytic;
  ResidualBlocks residual_blocks = ResidualBlocks::kPerSegment;  ///< with JacobianMode::kAnalytic
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 1.0;  ///< [σ]: Huber/Cauchy scale in whitened units

  int threads = 1;          ///< Ceres num_threads (≥ 1)
  int max_iterations = 50;  ///< Levenberg–Marquardt iterations (≥ 1)
  double function_tolerance = 1e-8;   ///< Ceres: |Δcost|/cost
  double gradient_tolerance = 1e-10;  ///< Ceres: max-norm of the projected gradient
  double parameter_tolerance = 1e-8;  ///< Ceres: |Δx|/(|x| + tol)
  /// Estimate each sensor's noise level from the data: re-fit with every sensor's σ (position,
  /// rotation, gyroscope, accelerometer; the IMU's white-noise densities) scaled by its normalised
  /// residual RMS until no scale changes by more than 2 % (at most kMaxNoiseRounds fits). The
  /// report gives the scales (SensorResidualRms::sigma_scale); docs/fitting.md has the method.
  /// On by default: the given σ are then start values, and the sensors are weighted by what their
  /// data show (a motion-capture system's σ is rarely known, and an IMU's static sensor.yaml
  /// values leave out vibration). false: the given σ are the noise model.
  bool estimate_noise = true;
  std::function<void(const FitProgress&)> progress;  ///< called once per solver iteration
};

/// The most fits FitOptions::estimate_noise makes.
inline constexpr int kMaxNoiseRounds = 8;

/// The automatic knot spacing (FitOptions::knot_spacing_ns unset): the first, coarsest trial [ns];
/// the search halves it while some sensor's held-out residual RMS improves by more than
/// kKnotSearchImprovement and their geometric mean improves at all, and takes the trial with the
/// lowest geometric mean. Trials stop at kMinSamplesPerKnot samples of the densest list per knot.
/// With estimate_noise each trial's σ are one reweighting step on from the last trial's.
inline constexpr TimeNs kAutoKnotSpacingStartNs = 400'000'000;
inline constexpr double kKnotSearchImprovement = 0.10;
inline constexpr double kMinSamplesPerKnot = 2.0;
/// The most control points a fit lays out (about 1 GB of Ceres' structures per million): a time
/// span that would need more is an InvalidArgument naming the span, the spacing and this limit.
inline constexpr std::size_t kMaxControlPoints = 2'000'000;

/// Measurements, each list sorted by strictly increasing time (equal times: FitOptions::duplicates),
/// all values finite. Rotations are SO3d, unit by construction; the fitter re-checks the norm.
struct FitInput {
  std::vector<PoseSample> poses;
  std::vector<ImuSample> imu;
};

/// The residuals of one sensor after the fit, against its noise model, per axis (world axes for
/// position, body axes for rotation, IMU axes for the IMU), over the `count` measurements used;
/// without the robust loss. docs/fitting.md ("Residuals against the noise model") explains them.
struct SensorResidualRms {
  std::string sensor;  ///< "position", "rotation", "gyroscope", "accelerometer"
  std::string unit;    ///< "m", "rad", "rad/s", "m/s^2"
  std::size_t count = 0;
  Eigen::Vector3d rms = Eigen::Vector3d::Zero();    ///< residual RMS [unit]
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  ///< the noise model's σ of one measurement [unit]
  /// rms / sigma: near 1 (a little below, as the fit absorbs some noise) when the data follow the model.
  Eigen::Vector3d normalised_rms = Eigen::Vector3d::Zero();
  /// Correlation of consecutive residuals: near 0 (±1/√count) for white noise, near 1 when the
  /// residual is unmodelled motion (knots too coarse) or a clock offset.
  Eigen::Vector3d lag1_correlation = Eigen::Vector3d::Zero();
  /// 1.4826·median|residual/σ|: the normalised RMS that Gaussian residuals would have, from their
  /// bulk alone (outliers do not move it). Near normalised_rms for Gaussian residuals.
  Eigen::Vector3d normalised_robust_scale = Eigen::Vector3d::Zero();
  /// Share of the measurements with a component beyond kOutlierSigmas·σ (Gaussian noise: < 1e-5).
  double outlier_fraction = 0.0;
  /// sigma / the σ given in FitOptions: 1, or the scale FitOptions::estimate_noise found.
  double sigma_scale = 1.0;
};

/// A residual component beyond this many σ counts towards SensorResidualRms::outlier_fraction.
inline constexpr double kOutlierSigmas = 5.0;
/// A sensor whose normalised RMS is above this factor, or below its inverse, gets a FitWarning.
inline constexpr double kNoiseModelFactor = 3.0;

/// A sensor whose residuals are far from its noise model: which one, and the likely cause in words.
struct FitWarning {
  std::string sensor;   ///< as in SensorResidualRms
  std::string message;  ///< what was measured, the likely cause and what to try
};

/// Consecutive samples further apart than this many median sampling periods leave a gap.
inline constexpr double kGapFactor = 5.0;

/// One fit of the automatic knot-spacing search: on every other measurement, with the residuals at
/// the ones left out (per sensor, against its noise model as in FitReport::residual_rms).
struct KnotSpacingTrial {
  TimeNs dt_ns = 0;
  std::vector<SensorResidualRms> held_out;
  double score = 0.0;   ///< mean over the sensors of log(held-out RMS [unit]); lower is better
  bool chosen = false;
};

/// Where Ceres spent a solve's time (sums over all solves) [s], from ceres::Solver::Summary.
struct SolveTimes {
  double residual_evaluation_s = 0.0;  ///< residuals alone (line searches, cost checks of a step)
  double jacobian_evaluation_s = 0.0;  ///< residuals with Jacobians
  double linear_solver_s = 0.0;        ///< forming and solving the normal equations
  double other_s = 0.0;                ///< the rest of Ceres' total (preprocessing, bookkeeping)

  SolveTimes& operator+=(const SolveTimes& o) {
    residual_evaluation_s += o.residual_evaluation_s;
    jacobian_evaluation_s += o.jacobian_evaluation_s;
    linear_solver_s += o.linear_solver_s;
    other_s += o.other_s;
    return *this;
  }
};

struct FitReport {
  int iterations = 0;            ///< LM iterations (all solves of the final fit and of estimate_noise)
  int solves = 0;                ///< Ceres solves: 1; 2 or more with the time offset (held, then free,
                                 ///< then again while τ moves measurements across knots);
                                 ///< more when FitOptions::estimate_noise re-fitted
  int noise_rounds = 0;          ///< fits made by FitOptions::estimate_noise (0 when it is off)
  double solve_time_s = 0.0;     ///< Ceres total time (all solves) [s]
  SolveTimes solve_times;        ///< solve_time_s broken down
  double initial_cost = 0.0;     ///< ½‖r‖² at the start (of the first solve)
  double final_cost = 0.0;       ///< ½‖r‖² at the end
  std::string termination;       ///< Ceres' termination message
  bool converged = false;        ///< Ceres CONVERGENCE (false: iteration limit or failure)
  std::vector<SensorResidualRms> residual_rms;  ///< one entry per sensor used
  std::vector<FitWarning> warnings;             ///< sensors far from their noise model (noise_model_warnings)
  std::vector<MeasurementGap> gaps;             ///< in the measurements used, in time order per list
  /// The automatic knot spacing's fits, coarsest first (empty with a given spacing), and why the
  /// spacing dt_ns was chosen, in words.
  std::vector<KnotSpacingTrial> knot_spacing_trials;
  std::string knot_spacing_choice;
  /// The acceleration prior FitOptions::bridge_gaps added, if any.
  std::optional<SmoothnessPrior> bridging_prior;
  /// Constant bias, or the time average of the bias spline [rad/s], [m/s²] (IMU frame).
  std::optional<Eigen::Vector3d> gyroscope_bias, accelerometer_bias;
  std::optional<Eigen::Vector3d> gravity;      ///< world gravity g [m/s²] (accelerometer used)
  std::optional<double> imu_time_offset_s;     ///< τ [s] (IMU used)
  /// Posterior σ of τ [s] from the solve's covariance (ceres::Covariance), under the noise model
  /// as given (see SensorResidualRms::normalised_rms); unset if τ was not estimated or is not observable.
  std::optional<double> imu_time_offset_sigma_s;
  /// With τ estimated: the final cost of the first solve, τ held at its start value.
  std::optional<double> final_cost_without_time_offset;
  std::optional<SO3d> imu_to_body;             ///< R_BI (IMU used)
  std::size_t dropped_poses = 0, dropped_imu = 0;  ///< outside the interval (OutOfRangePolicy::kDrop)
  std::size_t duplicate_poses = 0, duplicate_imu = 0;  ///< skipped by io::DuplicatePolicy::kKeepFirst
  TimeNs t_min_ns = 0, t_max_ns = 0, dt_ns = 0;     ///< the spline's interval and knot spacing
  int order = 0;
  std::size_t num_control_points = 0;
  std::size_t num_residual_blocks = 0;
  std::size_t num_parameters = 0;  ///< tangent-space unknowns (estimated blocks only)
};

struct FitResult {
  /// The trajectory: group SE3 / R3xSO3 / SO3, order, t0, Δt, control points (io::save-able).
  io::SplineDescription spline;
  /// Bias splines (Rn, dim 3, order kBiasSplineOrder) with BiasModel::kRandomWalkSpline.
  std::optional<io::SplineDescription> gyroscope_bias_spline, accelerometer_bias_spline;
  FitReport report;
};

/// An invalid FitOptions value, or an invalid combination. The message names the options it is
/// about as FitOptions member paths ("pose_noise.position_sigma_m", "imu.noise.rate_hz"), written
/// {0}, {1}, ... in the text, so that each front end can spell them as its user wrote them (the CLI
/// as its options, Python as its keywords) through message(); what() spells the C++ paths.
class InvalidFitOption : public InvalidArgument {
 public:
  using OptionName = std::function<std::string(const std::string& option_path)>;
  InvalidFitOption(std::string text, std::vector<std::string> option_paths);
  /// The message with each {i} replaced by name_of(option_paths()[i]).
  std::string message(const OptionName& name_of) const;
  const std::vector<std::string>& option_paths() const { return option_paths_; }

 private:
  std::string text_;
  std::vector<std::string> option_paths_;
};

/// A measurement outside the spline's interval (OutOfRangePolicy::kThrow): an OutOfRange whose
/// message also names the list ("poses", "imu") and the index.
class MeasurementOutOfRange : public OutOfRange {
 public:
  MeasurementOutOfRange(std::string list, std::size_t index, TimeNs t_ns, TimeNs t_min_ns, TimeNs t_max_ns)
      : OutOfRange(t_ns, t_min_ns, t_max_ns), list_(std::move(list)), index_(index),
        message_(list_ + "[" + std::to_string(index) + "]: " + OutOfRange::what()) {}
  const char* what() const noexcept override { return message_.c_str(); }
  const std::string& list() const { return list_; }
  std::size_t index() const { return index_; }

 private:
  std::string list_;
  std::size_t index_;
  std::string message_;
};

/// Fits the trajectory.
/// @param input    poses and IMU samples, each list sorted by time
/// @param options  model, order, knots, noise, sensors, priors, loss and solver settings
/// @return the spline (and bias splines) with the report of the solve
/// @throws InvalidArgument for invalid options or measurements (naming the list, index, time and
///         the valid range or value); MeasurementOutOfRange (an OutOfRange) for a measurement
///         outside the interval with OutOfRangePolicy::kThrow.
FitResult fit_trajectory(const FitInput& input, const FitOptions& options);

/// The warnings for the sensors of `residuals` whose σ was estimated (sigma_scale ≠ 1) at more than
/// kNoiseModelFactor times, or less than 1/kNoiseModelFactor of, the given σ; for the others, those
/// whose normalised RMS (on some axis) is above
/// kNoiseModelFactor or below 1/kNoiseModelFactor, each naming the likely cause: correlated
/// residuals (lag-1 correlation > 0.5: knots too coarse, or a time offset), outliers (the bulk,
/// normalised_robust_scale, within the factor, with more than 1% beyond kOutlierSigmas·σ), or
/// white residuals at the wrong level (the stated noise is off).
std::vector<FitWarning> noise_model_warnings(const std::vector<SensorResidualRms>& residuals);

/// Human-readable report (the CLI's default output), one item a line, with the solve time's breakdown.
std::string format_report(const FitReport& report);
/// The report as a JSON object keyed by the FitReport field names (solve_times and each residual_rms
/// entry as objects, vectors as arrays, the quaternion as [qx, qy, qz, qw], unset values null): the
/// one serialisation of a report, which the CLI's --report-json and demo --json embed.
std::string report_to_json(const FitReport& report);

}  // namespace liespline
