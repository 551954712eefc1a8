// fit_trajectory: checks options and measurements, chooses the interval and knots, initialises the
// control points, and dispatches to the fit of the chosen model and order (problem_builder.hpp,
// instantiated per model and order in generated translation units). The reports: fit_report.cpp.

#include "liespline/optimisation/trajectory_fitter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "fit_problem.hpp"
#include "liespline/optimisation/initialisation.hpp"

namespace liespline {
namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out.precision(17);
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

std::string range_text(int lo, int hi) { return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]"; }

void require_positive(double value, const std::string& what) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw InvalidArgument(what + " = " + number(value) + " is invalid; it must be finite and > 0");
  }
}

// ---------------------------------------------------------------- options
void check_options(const FitOptions& o, bool has_poses) {
  const bool autodiff = o.jacobians != JacobianMode::kAnalytic;
  const int lo = autodiff ? kMinAutodiffFitOrder : kMinFitOrder;
  const int hi = autodiff ? kMaxAutodiffFitOrder : kMaxFitOrder;
  if (autodiff ? !is_autodiff_fit_order(o.order) : !is_fit_order(o.order)) {
    const char* mode = o.jacobians == JacobianMode::kAnalytic ? "analytic" : "autodiff";
    throw InvalidArgument("spline order " + std::to_string(o.order) + " is not supported with " + mode +
                          " Jacobians; supported orders are " + range_text(lo, hi));
  }
  if (o.knot_spacing_ns <= 0) {
    throw InvalidArgument("knot spacing " + std::to_string(o.knot_spacing_ns) + " ns is invalid; it must be > 0");
  }
  if (o.interval_begin_ns && o.interval_end_ns && *o.interval_end_ns < *o.interval_begin_ns) {
    throw InvalidArgument("interval end " + std::to_string(*o.interval_end_ns) + " ns is before its begin " +
                          std::to_string(*o.interval_begin_ns) + " ns");
  }
  require_positive(o.pose_noise.position_sigma_m, "pose_noise.position_sigma_m");
  require_positive(o.pose_noise.rotation_sigma_rad, "pose_noise.rotation_sigma_rad");
  if (has_poses && !o.use_pose_rotation && !(o.use_pose_position && o.model != TrajectoryModel::kSO3)) {
    throw InvalidArgument(
        "poses are given but neither their rotation nor their position is used (use_pose_rotation, "
        "use_pose_position; the SO(3) model uses rotations only)");
  }
  if (o.threads < 1) throw InvalidArgument("threads = " + std::to_string(o.threads) + " is invalid; it must be >= 1");
  if (o.max_iterations < 1) {
    throw InvalidArgument("max_iterations = " + std::to_string(o.max_iterations) + " is invalid; it must be >= 1");
  }
  if (o.loss != RobustLoss::kNone) require_positive(o.loss_scale, "loss_scale");
  for (const auto& [value, what] : {std::pair{o.function_tolerance, "function_tolerance"},
                                    std::pair{o.gradient_tolerance, "gradient_tolerance"},
                                    std::pair{o.parameter_tolerance, "parameter_tolerance"}}) {
    if (!std::isfinite(value) || value < 0.0) {
      throw InvalidArgument(std::string(what) + " = " + number(value) + " is invalid; it must be finite and >= 0");
    }
  }
  if (o.smoothness) {
    const SmoothnessPrior& s = *o.smoothness;
    if (s.derivative != 2 && s.derivative != 3) {
      throw InvalidArgument("smoothness.derivative = " + std::to_string(s.derivative) +
                            " is invalid; it must be 2 (acceleration) or 3 (jerk)");
    }
    if (s.derivative >= o.order) {
      throw InvalidArgument("smoothness.derivative = " + std::to_string(s.derivative) + " needs an order > " +
                            std::to_string(s.derivative) + " (the derivative of an order-" +
                            std::to_string(o.order) + " spline is piecewise constant or zero)");
    }
    require_positive(s.rotation_density, "smoothness.rotation_density");
    if (o.model != TrajectoryModel::kSO3) require_positive(s.position_density, "smoothness.position_density");
    if (!std::isfinite(s.rate_hz) || s.rate_hz < 0.0) {
      throw InvalidArgument("smoothness.rate_hz = " + number(s.rate_hz) + " is invalid; it must be >= 0 (0: four per knot)");
    }
  }
  if (o.imu) {
    const ImuFitOptions& imu = *o.imu;
    if (!imu.use_gyroscope && !imu.use_accelerometer) {
      throw InvalidArgument("imu: neither the gyroscope nor the accelerometer is used");
    }
    if (imu.use_accelerometer && o.model == TrajectoryModel::kSO3) {
      throw InvalidArgument("imu.use_accelerometer: the SO(3) model has no position; set it to false or use the "
                            "split or SE(3) model");
    }
    require_positive(imu.noise.rate_hz, "imu.noise.rate_hz");
    if (imu.use_gyroscope) require_positive(imu.noise.gyroscope_noise_density, "imu.noise.gyroscope_noise_density");
    if (imu.use_accelerometer) {
      require_positive(imu.noise.accelerometer_noise_density, "imu.noise.accelerometer_noise_density");
    }
    if (imu.bias_model == BiasModel::kRandomWalkSpline) {
      if (imu.bias_knot_spacing_ns <= 0) {
        throw InvalidArgument("imu.bias_knot_spacing_ns = " + std::to_string(imu.bias_knot_spacing_ns) +
                              " is invalid; it must be > 0");
      }
      if (imu.use_gyroscope && imu.estimate_gyroscope_bias) {
        require_positive(imu.noise.gyroscope_random_walk, "imu.noise.gyroscope_random_walk");
      }
      if (imu.use_accelerometer && imu.estimate_accelerometer_bias) {
        require_positive(imu.noise.accelerometer_random_walk, "imu.noise.accelerometer_random_walk");
      }
    }
    for (const auto& [bias, what] : {std::pair{&imu.initial_gyroscope_bias, "imu.initial_gyroscope_bias"},
                                     std::pair{&imu.initial_accelerometer_bias, "imu.initial_accelerometer_bias"}}) {
      if (*bias && !(*bias)->allFinite()) {
        throw InvalidArgument(std::string(what) + " = " + vector_text(**bias) + " is invalid; it must be finite");
      }
    }
    if (!imu.gravity.allFinite() || !(imu.gravity.norm() > 0.0)) {
      throw InvalidArgument("imu.gravity = " + vector_text(imu.gravity) + " is invalid; it must be finite and non-zero");
    }
    if (!std::isfinite(imu.max_time_offset_s) || imu.max_time_offset_s < 0.0) {
      throw InvalidArgument("imu.max_time_offset_s = " + number(imu.max_time_offset_s) +
                            " is invalid; it must be finite and >= 0");
    }
    if (!std::isfinite(imu.initial_time_offset_s) ||
        std::abs(imu.initial_time_offset_s) > (imu.estimate_time_offset ? imu.max_time_offset_s : 1e6)) {
      throw InvalidArgument("imu.initial_time_offset_s = " + number(imu.initial_time_offset_s) +
                            " s is invalid; it must be finite and within [-max_time_offset_s, max_time_offset_s]");
    }
    if (!has_poses) {
      if (o.model != TrajectoryModel::kSO3) {
        throw InvalidArgument("without poses only the SO(3) model can be fitted (the IMU alone leaves position, "
                              "velocity and gravity unobservable); give poses or use the so3 model");
      }
      if (imu.estimate_gyroscope_bias) {
        throw InvalidArgument("without poses the gyroscope bias is not observable (a constant rate offset is "
                              "indistinguishable from motion); set imu.estimate_gyroscope_bias = false");
      }
    }
  }
}

// ---------------------------------------------------------------- measurements
/// Sorted strictly increasing (or duplicates skipped by policy) and finite; returns the count of
/// skipped duplicates. `check` validates one sample's values.
template <class Sample, class Check>
std::vector<Sample> checked_list(const std::vector<Sample>& list, const char* name, io::DuplicatePolicy duplicates,
                                 std::size_t& skipped, Check&& check) {
  std::vector<Sample> out;
  out.reserve(list.size());
  for (std::size_t n = 0; n < list.size(); ++n) {
    const Sample& s = list[n];
    const std::string where = std::string(name) + "[" + std::to_string(n) + "] at " + std::to_string(s.t_ns) + " ns";
    if (n > 0 && s.t_ns < list[n - 1].t_ns) {
      throw InvalidArgument(where + " is earlier than " + name + "[" + std::to_string(n - 1) + "] at " +
                            std::to_string(list[n - 1].t_ns) + " ns; measurements must be sorted by time");
    }
    check(s, where);
    if (n > 0 && s.t_ns == list[n - 1].t_ns) {
      if (duplicates == io::DuplicatePolicy::kError) {
        throw InvalidArgument(where + " repeats the time stamp of " + name + "[" + std::to_string(n - 1) +
                              "]; time stamps must be strictly increasing (the duplicates policy keep-first "
                              "keeps the first)");
      }
      ++skipped;
      continue;
    }
    out.push_back(s);
  }
  return out;
}

void check_pose(const PoseSample& p, const std::string& where) {
  if (!p.position.allFinite()) {
    throw InvalidArgument(where + ": position " + vector_text(p.position) + " is invalid; it must be finite");
  }
  const Eigen::Vector4d q = p.rotation.parameters();
  const double norm = q.norm();
  if (!q.allFinite() || !(std::abs(norm - 1.0) <= SO3d::kUnitNormTolerance)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << where << ": quaternion [" << q.transpose() << "] (norm " << norm
        << ") is invalid; it must be finite with norm in [1 - " << SO3d::kUnitNormTolerance << ", 1 + "
        << SO3d::kUnitNormTolerance << "]";
    throw InvalidArgument(msg.str());
  }
}

void check_imu(const ImuSample& s, const std::string& where) {
  if (!s.gyro.allFinite()) throw InvalidArgument(where + ": gyro " + vector_text(s.gyro) + " is invalid; it must be finite");
  if (!s.accel.allFinite()) {
    throw InvalidArgument(where + ": accel " + vector_text(s.accel) + " is invalid; it must be finite");
  }
}

/// Keeps the samples inside [lo, hi]; outside, throws or counts by policy.
template <class Sample>
std::vector<Sample> inside(std::vector<Sample> list, const char* name, TimeNs lo, TimeNs hi, OutOfRangePolicy policy,
                           std::size_t& dropped, const std::vector<Sample>& original) {
  std::vector<Sample> out;
  out.reserve(list.size());
  for (const Sample& s : list) {
    if (s.t_ns >= lo && s.t_ns <= hi) {
      out.push_back(s);
      continue;
    }
    if (policy == OutOfRangePolicy::kThrow) {
      const auto it = std::lower_bound(original.begin(), original.end(), s.t_ns,
                                       [](const Sample& a, TimeNs t) { return a.t_ns < t; });
      throw MeasurementOutOfRange(name, static_cast<std::size_t>(it - original.begin()), s.t_ns, lo, hi);
    }
    ++dropped;
  }
  return out;
}

/// The gaps of a sorted list: steps longer than kGapFactor median steps.
template <class Sample>
void find_gaps(const std::vector<Sample>& list, const char* name, std::vector<MeasurementGap>& gaps) {
  if (list.size() < 3) return;
  std::vector<TimeNs> steps;
  for (std::size_t n = 1; n < list.size(); ++n) steps.push_back(list[n].t_ns - list[n - 1].t_ns);
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  const double limit = kGapFactor * static_cast<double>(*middle);
  for (std::size_t n = 1; n < list.size(); ++n) {
    if (static_cast<double>(list[n].t_ns - list[n - 1].t_ns) > limit) gaps.push_back({name, list[n - 1].t_ns, list[n].t_ns});
  }
}

std::string gap_text(const std::vector<MeasurementGap>& gaps) {
  if (gaps.empty()) return "";
  const auto longest = std::max_element(gaps.begin(), gaps.end(), [](const MeasurementGap& a, const MeasurementGap& b) {
    return a.end_ns - a.begin_ns < b.end_ns - b.begin_ns;
  });
  return " The measurements have " + std::to_string(gaps.size()) + " gap(s); the longest: " + longest->list +
         " from " + std::to_string(longest->begin_ns) + " to " + std::to_string(longest->end_ns) + " ns (" +
         number(ns_to_seconds(longest->end_ns - longest->begin_ns)) + " s).";
}

/// Every control point must be touched by some measurement (or prior): control point m enters
/// segments m−K+1 … m.
void check_coverage(const fitting::PreparedFit& p, int order, bool rotation_measured, bool position_measured,
                    bool position_part) {
  const std::size_t N = p.grid.num_control_points;
  const TimeNs dt = p.grid.dt_ns;
  const auto check = [&](const std::vector<TimeNs>& times, const char* part) {
    std::vector<bool> touched(N, false);
    for (TimeNs t : times) {
      std::size_t i = static_cast<std::size_t>((t - p.grid.t0_ns) / dt);
      i = std::min(i, N - static_cast<std::size_t>(order));
      for (int j = 0; j < order; ++j) touched[i + j] = true;
    }
    for (std::size_t m = 0; m < N; ++m) {
      if (touched[m]) continue;
      const auto lo = static_cast<TimeNs>(std::max<long long>(0, static_cast<long long>(m) - order + 1));
      const TimeNs hi = std::min<TimeNs>(static_cast<TimeNs>(m) + 1, static_cast<TimeNs>(N - order + 1));
      throw InvalidArgument("too few measurements for the knots: " + std::string(part) + " control point " +
                            std::to_string(m) + " of " + std::to_string(N) + " (its support [" +
                            std::to_string(p.grid.t0_ns + lo * dt) + ", " + std::to_string(p.grid.t0_ns + hi * dt) +
                            "] ns) has no measurement." + gap_text(p.gaps) +
                            " A smoothness prior (acceleration) bridges gaps; a knot spacing larger than " +
                            std::to_string(dt) + " ns avoids them only if the motion is slow enough for it");
    }
  };
  std::vector<TimeNs> rotation_times, position_times;
  for (const PoseSample& s : p.poses) {
    if (rotation_measured) rotation_times.push_back(s.t_ns);
    if (position_measured) position_times.push_back(s.t_ns);
  }
  for (const ImuSample& s : p.imu) {
    rotation_times.push_back(s.t_ns);
    if (position_part) position_times.push_back(s.t_ns);  // accelerometer
  }
  check(rotation_times, "rotation");
  if (position_part || position_measured) check(position_times, "position");
}

using FitFunction = FitResult (*)(const fitting::PreparedFit&, const FitOptions&);

/// fit_model<Trajectory, K> for every K of kFitOrders (the generated instantiations).
template <template <int> class Trajectory, std::size_t... I>
constexpr std::array<FitFunction, sizeof...(I)> fit_functions(std::index_sequence<I...>) {
  return {&fitting::fit_model<Trajectory, kFitOrders[I]>...};
}

FitFunction fit_function(TrajectoryModel model, int order) {
  using Orders = std::make_index_sequence<kFitOrders.size()>;
  static constexpr auto kSplit = fit_functions<fitting::SplitTrajectory>(Orders{});
  static constexpr auto kSE3 = fit_functions<fitting::SE3Trajectory>(Orders{});
  static constexpr auto kSO3 = fit_functions<fitting::SO3Trajectory>(Orders{});
  const auto index = static_cast<std::size_t>(order - kMinFitOrder);
  switch (model) {
    case TrajectoryModel::kSplit: return kSplit[index];
    case TrajectoryModel::kSE3: return kSE3[index];
    case TrajectoryModel::kSO3: return kSO3[index];
  }
  throw InvalidArgument("internal: unknown trajectory model");
}

/// σ of each sensor, as FitOptions states it (the IMU's as its white-noise densities).
struct SensorSigmas {
  std::map<std::string, double> scale{{"position", 1.0}, {"rotation", 1.0}, {"gyroscope", 1.0}, {"accelerometer", 1.0}};

  FitOptions applied_to(const FitOptions& given) const {
    FitOptions o = given;
    o.pose_noise.position_sigma_m *= scale.at("position");
    o.pose_noise.rotation_sigma_rad *= scale.at("rotation");
    if (o.imu) {
      o.imu->noise.gyroscope_noise_density *= scale.at("gyroscope");
      o.imu->noise.accelerometer_noise_density *= scale.at("accelerometer");
    }
    return o;
  }
};

/// FitOptions::estimate_noise, iterative reweighting: each round multiplies every sensor's σ by
/// the RMS of its normalised residuals over the axes (the variance-component estimate Σz²/3N of
/// the last fit) and fits again, until no sensor's factor differs from 1 by more than 2 %. The
/// report is the last fit's, with the solver counts and times of all rounds.
FitResult fit_with_estimated_noise(FitFunction fit, const fitting::PreparedFit& p, const FitOptions& given) {
  SensorSigmas sigmas;
  FitResult result = fit(p, given);
  FitReport totals = result.report;
  int rounds = 1;
  for (; rounds < kMaxNoiseRounds; ++rounds) {
    SensorSigmas next = sigmas;
    bool changed = false;
    for (const SensorResidualRms& s : result.report.residual_rms) {
      const double factor = std::sqrt(s.normalised_rms.squaredNorm() / 3.0);
      if (!std::isfinite(factor) || !(factor > 0.0)) continue;  // exact data: nothing to scale by
      double& scale = next.scale.at(s.sensor);
      const double scaled = std::clamp(scale * factor, 1e-6, 1e6);
      changed = changed || std::abs(scaled / scale - 1.0) > 0.02;
      scale = scaled;
    }
    if (!changed) break;
    sigmas = next;
    result = fit(p, sigmas.applied_to(given));
    totals.iterations += result.report.iterations;
    totals.solves += result.report.solves;
    totals.solve_time_s += result.report.solve_time_s;
    totals.solve_times.residual_evaluation_s += result.report.solve_times.residual_evaluation_s;
    totals.solve_times.jacobian_evaluation_s += result.report.solve_times.jacobian_evaluation_s;
    totals.solve_times.linear_solver_s += result.report.solve_times.linear_solver_s;
    totals.solve_times.other_s += result.report.solve_times.other_s;
  }
  FitReport& report = result.report;
  report.noise_rounds = rounds;
  report.iterations = totals.iterations;
  report.solves = totals.solves;
  report.solve_time_s = totals.solve_time_s;
  report.solve_times = totals.solve_times;
  report.initial_cost = totals.initial_cost;  // of the first fit, with the given σ
  for (SensorResidualRms& s : report.residual_rms) s.sigma_scale = sigmas.scale.at(s.sensor);
  report.warnings = noise_model_warnings(report.residual_rms);
  return result;
}

}  // namespace

FitResult fit_trajectory(const FitInput& input, const FitOptions& options) {
  const bool use_imu = options.imu.has_value();
  if (input.poses.empty() && (!use_imu || input.imu.empty())) {
    throw InvalidArgument(use_imu ? "no measurements: the pose and IMU lists are both empty"
                                  : "no measurements: the pose list is empty (and no IMU options are set)");
  }
  if (use_imu && input.imu.empty()) {
    throw InvalidArgument("IMU options are set but the IMU list is empty");
  }
  if (!use_imu && !input.imu.empty()) {
    throw InvalidArgument("FitInput has " + std::to_string(input.imu.size()) +
                          " IMU samples but no IMU options are set; give them (at least the IMU noise) or pass no IMU "
                          "samples");
  }
  check_options(options, !input.poses.empty());

  fitting::PreparedFit p;
  const auto poses = checked_list(input.poses, "poses", options.duplicates, p.duplicate_poses, check_pose);
  const auto imu = checked_list(input.imu, "imu", options.duplicates, p.duplicate_imu, check_imu);

  // The interval: the user's ends, else the extent of the data.
  TimeNs first = std::numeric_limits<TimeNs>::max(), last = std::numeric_limits<TimeNs>::min();
  if (!poses.empty()) first = poses.front().t_ns, last = poses.back().t_ns;
  if (!imu.empty()) first = std::min(first, imu.front().t_ns), last = std::max(last, imu.back().t_ns);
  p.t_min_ns = options.interval_begin_ns.value_or(first);
  const TimeNs requested_end = options.interval_end_ns.value_or(last);
  if (requested_end < p.t_min_ns) {
    throw InvalidArgument("interval end " + std::to_string(requested_end) + " ns is before its begin " +
                          std::to_string(p.t_min_ns) + " ns");
  }
  p.grid = KnotGrid::covering(p.t_min_ns, requested_end, options.knot_spacing_ns, options.order);
  // The grid's end is rounded up to a knot; measurements are checked against the requested end.
  p.t_max_ns = p.grid.t_max_ns();
  p.poses = inside(poses, "poses", p.t_min_ns, requested_end, options.out_of_range, p.dropped_poses, input.poses);
  p.imu = inside(imu, "imu", p.t_min_ns, requested_end, options.out_of_range, p.dropped_imu, input.imu);
  if (options.imu && options.imu->estimate_time_offset) {
    // t + τ must stay inside the spline for every |τ| ≤ max_time_offset_s.
    const TimeNs margin = seconds_to_ns(options.imu->max_time_offset_s);
    const auto before = p.imu.size();
    std::erase_if(p.imu, [&](const ImuSample& s) { return s.t_ns - margin < p.t_min_ns || s.t_ns + margin > p.t_max_ns; });
    p.imu_outside_time_offset_margin = before - p.imu.size();
  }
  if (p.poses.empty() && p.imu.empty()) {
    throw InvalidArgument("no measurements inside the interval [" + std::to_string(p.t_min_ns) + ", " +
                          std::to_string(requested_end) + "] ns");
  }
  if (!input.poses.empty() && p.poses.empty()) {
    throw InvalidArgument("no pose inside the interval [" + std::to_string(p.t_min_ns) + ", " +
                          std::to_string(requested_end) + "] ns");
  }
  p.imu_only = p.poses.empty();
  find_gaps(p.poses, "poses", p.gaps);
  find_gaps(p.imu, "imu", p.gaps);

  // Initial control points: interpolated poses, or the integrated gyroscope (minus its bias).
  if (!p.imu_only) {
    p.initial_points = initial_control_points(p.grid, p.poses);
  } else {
    std::vector<ImuSample> corrected = p.imu;
    const Eigen::Vector3d b = options.imu->initial_gyroscope_bias.value_or(Eigen::Vector3d::Zero());
    for (ImuSample& s : corrected) s.gyro = options.imu->imu_to_body.act(s.gyro - b);
    p.initial_points = initial_control_points(p.grid, integrate_gyro(corrected, SO3d()));
  }

  const bool has_position = options.model != TrajectoryModel::kSO3;
  if (!options.smoothness) {
    check_coverage(p, options.order, options.use_pose_rotation, options.use_pose_position && has_position,
                   has_position && options.imu && options.imu->use_accelerometer);
  }

  const FitFunction fit = fit_function(options.model, options.order);
  return options.estimate_noise ? fit_with_estimated_noise(fit, p, options) : fit(p, options);
}

}  // namespace liespline
