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
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include "fit_problem.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"
#include "liespline/optimisation/initialisation.hpp"
#include "option_checks.hpp"

namespace liespline {
namespace {

using fitting::fail;
using fitting::number;
using fitting::require_positive;

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out.precision(17);
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

std::string range_text(int lo, int hi) { return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]"; }

// ---------------------------------------------------------------- options
void check_options(const FitOptions& o, bool has_poses) {
  const bool autodiff = o.jacobians != JacobianMode::kAnalytic;
  const int lo = autodiff ? kMinAutodiffFitOrder : kMinFitOrder;
  const int hi = autodiff ? kMaxAutodiffFitOrder : kMaxFitOrder;
  if (autodiff ? !is_autodiff_fit_order(o.order) : !is_fit_order(o.order)) {
    fail("{0} = " + std::to_string(o.order) + " is not supported with " + std::string(to_name(o.jacobians)) +
             " Jacobians ({1}); supported orders are " + range_text(lo, hi),
         {"order", "jacobians"});
  }
  if (o.knot_spacing_ns && *o.knot_spacing_ns <= 0) {
    fail("{0} = " + std::to_string(*o.knot_spacing_ns) + " ns is invalid; it must be > 0", {"knot_spacing_ns"});
  }
  if (o.interval_begin_ns && o.interval_end_ns && *o.interval_end_ns < *o.interval_begin_ns) {
    fail("{0} = " + std::to_string(*o.interval_end_ns) + " ns is before {1} = " + std::to_string(*o.interval_begin_ns) +
             " ns",
         {"interval_end_ns", "interval_begin_ns"});
  }
  require_positive(o.pose_noise.position_sigma_m, "pose_noise.position_sigma_m");
  require_positive(o.pose_noise.rotation_sigma_rad, "pose_noise.rotation_sigma_rad");
  if (has_poses && !o.use_pose_rotation && !(o.use_pose_position && o.model != TrajectoryModel::kSO3)) {
    fail("poses are given but neither their rotation ({0}) nor their position ({1}) is used; the so3 model ({2}) "
         "uses rotations only",
         {"use_pose_rotation", "use_pose_position", "model"});
  }
  if (o.threads < 1) fail("{0} = " + std::to_string(o.threads) + " is invalid; it must be >= 1", {"threads"});
  if (o.max_iterations < 1) {
    fail("{0} = " + std::to_string(o.max_iterations) + " is invalid; it must be >= 1", {"max_iterations"});
  }
  if (o.loss != RobustLoss::kNone) require_positive(o.loss_scale, "loss_scale");
  for (const auto& [value, path] : {std::pair{o.function_tolerance, "function_tolerance"},
                                    std::pair{o.gradient_tolerance, "gradient_tolerance"},
                                    std::pair{o.parameter_tolerance, "parameter_tolerance"}}) {
    if (!std::isfinite(value) || value < 0.0) {
      fail("{0} = " + number(value) + " is invalid; it must be finite and >= 0", {path});
    }
  }
  if (o.smoothness) {
    const SmoothnessPrior& s = *o.smoothness;
    if (s.derivative != 2 && s.derivative != 3) {
      fail("{0} = " + std::to_string(s.derivative) + " is invalid; it must be 2 (acceleration) or 3 (jerk)",
           {"smoothness.derivative"});
    }
    if (s.derivative >= o.order) {
      fail("{0} = " + std::to_string(s.derivative) + " needs {1} > " + std::to_string(s.derivative) +
               " (the derivative of an order-" + std::to_string(o.order) + " spline is piecewise constant or zero)",
           {"smoothness.derivative", "order"});
    }
    require_positive(s.rotation_density, "smoothness.rotation_density");
    if (o.model != TrajectoryModel::kSO3) require_positive(s.position_density, "smoothness.position_density");
    if (!std::isfinite(s.rate_hz) || s.rate_hz < 0.0) {
      fail("{0} = " + number(s.rate_hz) + " is invalid; it must be >= 0 (0: four per knot)", {"smoothness.rate_hz"});
    }
  }
  if (o.imu) {
    const ImuFitOptions& imu = *o.imu;
    if (!imu.use_gyroscope && !imu.use_accelerometer) {
      fail("neither the gyroscope ({0}) nor the accelerometer ({1}) is used", {"imu.use_gyroscope", "imu.use_accelerometer"});
    }
    if (imu.use_accelerometer && o.model == TrajectoryModel::kSO3) {
      fail("the so3 model ({1}) has no position, so the accelerometer cannot be used ({0}); turn it off or use the "
           "split or se3 model",
           {"imu.use_accelerometer", "model"});
    }
    require_positive(imu.noise.rate_hz, "imu.noise.rate_hz");
    if (imu.use_gyroscope) require_positive(imu.noise.gyroscope_noise_density, "imu.noise.gyroscope_noise_density");
    if (imu.use_accelerometer) {
      require_positive(imu.noise.accelerometer_noise_density, "imu.noise.accelerometer_noise_density");
    }
    if (imu.bias_model == BiasModel::kRandomWalkSpline) {
      if (imu.bias_knot_spacing_ns <= 0) {
        fail("{0} = " + std::to_string(imu.bias_knot_spacing_ns) + " ns is invalid; it must be > 0",
             {"imu.bias_knot_spacing_ns"});
      }
      if (imu.use_gyroscope && imu.estimate_gyroscope_bias) {
        require_positive(imu.noise.gyroscope_random_walk, "imu.noise.gyroscope_random_walk");
      }
      if (imu.use_accelerometer && imu.estimate_accelerometer_bias) {
        require_positive(imu.noise.accelerometer_random_walk, "imu.noise.accelerometer_random_walk");
      }
    }
    for (const auto& [bias, path] : {std::pair{&imu.initial_gyroscope_bias, "imu.initial_gyroscope_bias"},
                                     std::pair{&imu.initial_accelerometer_bias, "imu.initial_accelerometer_bias"}}) {
      if (*bias && !(*bias)->allFinite()) fail("{0} = " + vector_text(**bias) + " is invalid; it must be finite", {path});
    }
    if (!imu.gravity.allFinite() || !(imu.gravity.norm() > 0.0)) {
      fail("{0} = " + vector_text(imu.gravity) + " is invalid; it must be finite and non-zero", {"imu.gravity"});
    }
    if (!std::isfinite(imu.max_time_offset_s) || imu.max_time_offset_s < 0.0) {
      fail("{0} = " + number(imu.max_time_offset_s) + " s is invalid; it must be finite and >= 0",
           {"imu.max_time_offset_s"});
    }
    if (!std::isfinite(imu.initial_time_offset_s) ||
        std::abs(imu.initial_time_offset_s) > (imu.estimate_time_offset ? imu.max_time_offset_s : 1e6)) {
      fail("{0} = " + number(imu.initial_time_offset_s) + " s is invalid; it must be finite and within [-" +
               number(imu.max_time_offset_s) + ", " + number(imu.max_time_offset_s) + "] s ({1})",
           {"imu.initial_time_offset_s", "imu.max_time_offset_s"});
    }
    if (!has_poses) {
      if (o.model != TrajectoryModel::kSO3) {
        fail("without poses only the so3 model ({0}) can be fitted (the IMU alone leaves position, velocity and "
             "gravity unobservable); give poses or use the so3 model",
             {"model"});
      }
      if (imu.estimate_gyroscope_bias) {
        fail("without poses the gyroscope bias is not observable (a constant rate offset is indistinguishable from "
             "motion); turn {0} off",
             {"imu.estimate_gyroscope_bias"});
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

/// Median spacing of consecutive time stamps [ns] (0 for fewer than two samples).
template <class Sample>
double median_step_ns(const std::vector<Sample>& list) {
  if (list.size() < 2) return 0.0;
  std::vector<TimeNs> steps;
  for (std::size_t n = 1; n < list.size(); ++n) steps.push_back(list[n].t_ns - list[n - 1].t_ns);
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return static_cast<double>(*middle);
}

/// The gaps of a sorted list: steps longer than kGapFactor median steps.
template <class Sample>
void find_gaps(const std::vector<Sample>& list, const char* name, std::vector<MeasurementGap>& gaps) {
  if (list.size() < 3) return;
  const double limit = kGapFactor * median_step_ns(list);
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

// ---------------------------------------------------------------- knots
/// Knots from `first` on, at most max_dt apart, whose last knot is `last` (to within 1 ns per
/// segment): the fewest segments of at most max_dt, each ⌈span/segments⌉ long.
KnotGrid honest_knots(TimeNs first, TimeNs last, TimeNs max_dt, int order, const std::vector<MeasurementGap>& gaps) {
  const auto span = static_cast<unsigned long long>(last) - static_cast<unsigned long long>(first);
  const auto dt = static_cast<unsigned long long>(max_dt);
  const unsigned long long segments = span == 0 ? 1 : (span - 1) / dt + 1;
  if (segments > kMaxControlPoints - static_cast<std::size_t>(order) + 1) {
    throw InvalidArgument("the measurements span " + number(ns_to_seconds(last) - ns_to_seconds(first)) + " s (" +
                          std::to_string(first) + " to " + std::to_string(last) + " ns): knots at most " +
                          number(ns_to_seconds(max_dt)) + " s apart would need " + std::to_string(segments + order - 1) +
                          " control points, more than the limit of " + std::to_string(kMaxControlPoints) + "." +
                          gap_text(gaps) + " Fit a shorter time window (--from, --duration) or give a larger knot spacing");
  }
  const TimeNs spacing = span == 0 ? max_dt : static_cast<TimeNs>((span - 1) / segments + 1);
  return KnotGrid::covering(first, last, spacing, order);
}

/// Control point m of a uniform order-K spline has B_m(t) > 0 on the open support
/// (t_{m−K+1}, t_{m+1}). The fit is well posed (Schoenberg–Whitney) when each control point can be
/// given a measurement time of its own inside its support; supports are ordered, so a greedy
/// assignment finds one if any exists. Returns the first control point without one.
/// `times`: sorted and distinct.
std::optional<std::size_t> control_point_without_measurement(const KnotGrid& grid, const std::vector<TimeNs>& times) {
  const auto K = static_cast<std::size_t>(grid.order);
  std::size_t next = 0;
  for (std::size_t m = 0; m < grid.num_control_points; ++m) {
    if (m + 1 >= K) {  // the support starts at knot m − K + 1 ≥ 0 (before t0 every time qualifies)
      const TimeNs lo = grid.knot_ns(m + 1 - K);
      while (next < times.size() && times[next] <= lo) ++next;
    }
    const bool ends_inside = m + 1 <= grid.num_segments();  // else it ends after t_max
    if (next < times.size() && (!ends_inside || times[next] < grid.knot_ns(m + 1))) {
      ++next;
      continue;
    }
    return m;
  }
  return std::nullopt;
}

/// The measurement times that constrain the rotation and the position parts of the spline.
struct ConstrainedTimes {
  std::vector<TimeNs> rotation, position;
  bool has_position_part = false;
};

ConstrainedTimes constrained_times(const fitting::PreparedFit& p, const FitOptions& o) {
  ConstrainedTimes c;
  c.has_position_part = o.model != TrajectoryModel::kSO3;
  const bool accelerometer = c.has_position_part && o.imu && o.imu->use_accelerometer;
  for (const PoseSample& s : p.poses) {
    if (o.use_pose_rotation) c.rotation.push_back(s.t_ns);
    if (o.use_pose_position && c.has_position_part) c.position.push_back(s.t_ns);
  }
  for (const ImuSample& s : p.imu) {
    c.rotation.push_back(s.t_ns);
    if (accelerometer) c.position.push_back(s.t_ns);
  }
  return c;
}

std::vector<TimeNs> sorted_distinct(std::vector<TimeNs> times) {
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

/// FitOptions::bridge_gaps' prior: white-noise acceleration whose density is the RMS of the initial
/// control polygon's second differences (the spline's acceleration, per axis) times √1 s.
SmoothnessPrior bridging_prior(const fitting::PreparedFit& p) {
  const std::vector<PoseSample>& c = p.initial_points;
  const double dt = ns_to_seconds(p.grid.dt_ns);
  double position = 0.0, rotation = 0.0;
  std::size_t n = 0;
  for (std::size_t m = 1; m + 1 < c.size(); ++m, ++n) {
    position += ((c[m + 1].position - 2.0 * c[m].position + c[m - 1].position) / (dt * dt)).squaredNorm() / 3.0;
    const Eigen::Vector3d after = (c[m].rotation.inverse() * c[m + 1].rotation).log();
    const Eigen::Vector3d before = (c[m - 1].rotation.inverse() * c[m].rotation).log();
    rotation += ((after - before) / (dt * dt)).squaredNorm() / 3.0;
  }
  constexpr double kFloor = 1e-3;  // static data: a firm prior, but a positive density
  SmoothnessPrior prior;
  prior.derivative = 2;
  prior.position_density = std::max(kFloor, n > 0 ? std::sqrt(position / static_cast<double>(n)) : 0.0);
  prior.rotation_density = std::max(kFloor, n > 0 ? std::sqrt(rotation / static_cast<double>(n)) : 0.0);
  return prior;
}

std::string control_point_text(const KnotGrid& grid, std::size_t m, const char* part) {
  const auto K = static_cast<std::size_t>(grid.order);
  const std::size_t lo = m + 1 >= K ? m + 1 - K : 0;
  const std::size_t hi = std::min(m + 1, grid.num_segments());
  return std::string(part) + " control point " + std::to_string(m) + " of " + std::to_string(grid.num_control_points) +
         " (its support within the interval: [" + std::to_string(grid.knot_ns(lo)) + ", " +
         std::to_string(grid.knot_ns(hi)) + "] ns)";
}

/// Checks that the measurements determine every control point; where a gap leaves one without a
/// measurement of its own, adds the bridging prior to `options` (FitOptions::bridge_gaps) or throws.
void check_coverage(const fitting::PreparedFit& p, FitOptions& options, std::optional<SmoothnessPrior>& bridging) {
  if (options.smoothness) return;  // the prior determines what the measurements leave open
  const ConstrainedTimes c = constrained_times(p, options);
  const auto check = [&](const std::vector<TimeNs>& measured, const char* part) {
    const std::vector<TimeNs> times = sorted_distinct(measured);
    const std::size_t distinct = times.size();
    if (distinct < static_cast<std::size_t>(options.order)) {
      throw InvalidArgument("too few measurements: the " + std::string(part) + " of an order-" +
                            std::to_string(options.order) + " spline needs measurements at " +
                            std::to_string(options.order) + " distinct times or more, even for one segment; there " +
                            (distinct == 1 ? "is 1" : "are " + std::to_string(distinct)) + ". Give more measurements, " +
                            "a lower order (--order " + std::to_string(std::max(kMinFitOrder, 3)) + " needs 3), " +
                            "or a smoothness prior (--smoothness acceleration), which then determines the rest");
    }
    const std::optional<std::size_t> m = control_point_without_measurement(p.grid, times);
    if (!m || bridging) return;
    if (options.bridge_gaps) {
      bridging = bridging_prior(p);
      return;
    }
    throw InvalidArgument("too few measurements for the knots: " + control_point_text(p.grid, *m, part) +
                          " has no measurement of its own (every control point needs one inside its support)." +
                          gap_text(p.gaps) + " A smoothness prior (--smoothness acceleration) bridges gaps, as does "
                          "the default gap bridging (without --no-bridge-gaps)");
  };
  check(c.rotation, "rotation");
  if (c.has_position_part && !c.position.empty()) check(c.position, "position");
  if (c.has_position_part && c.position.empty()) {
    throw InvalidArgument("no measurement constrains the position: use the pose positions or the accelerometer, "
                          "or the so3 model");
  }
  if (bridging) options.smoothness = bridging;
}

/// The measurements and knots of one fit: all measurements, or (hold_out) every other one in
/// each list with the rest held out, on knots at most max_dt apart.
struct FitPlan {
  fitting::PreparedFit prepared;
  FitOptions options;  ///< with the bridging prior, if one was needed
  std::optional<SmoothnessPrior> bridging;
};

template <class Sample>
void split_alternate(std::vector<Sample>& kept, std::vector<Sample>& held_out) {
  std::vector<Sample> all = std::move(kept);
  kept.clear();
  for (std::size_t n = 0; n < all.size(); ++n) (n % 2 == 0 ? kept : held_out).push_back(all[n]);
}

FitPlan plan_fit(const fitting::PreparedFit& measurements, const FitOptions& options, TimeNs max_dt, bool hold_out) {
  FitPlan plan{measurements, options, std::nullopt};
  fitting::PreparedFit& p = plan.prepared;
  if (hold_out) {
    split_alternate(p.poses, p.held_out_poses);
    split_alternate(p.imu, p.held_out_imu);
  }
  p.grid = honest_knots(p.t_min_ns, p.t_max_ns, max_dt, options.order, p.gaps);
  p.t_max_ns = p.grid.t_max_ns();
  // Initial control points: interpolated poses, or the integrated gyroscope (minus its bias).
  if (!p.imu_only) {
    p.initial_points = initial_control_points(p.grid, p.poses);
  } else {
    std::vector<ImuSample> corrected = p.imu;
    const Eigen::Vector3d b = options.imu->initial_gyroscope_bias.value_or(Eigen::Vector3d::Zero());
    for (ImuSample& s : corrected) s.gyro = options.imu->imu_to_body.act(s.gyro - b);
    p.initial_points = initial_control_points(p.grid, integrate_gyro(corrected, SO3d()));
  }
  check_coverage(p, plan.options, plan.bridging);
  return plan;
}

using FitFunction = fitting::FitOutcome (*)(const fitting::PreparedFit&, const FitOptions&);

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

  /// One reweighting step: each sensor's scale times the RMS of its normalised residuals over the
  /// axes (the variance-component estimate Σz²/3N of a fit with these scales). `changed`, if
  /// given: whether some scale moved by more than 2 %.
  SensorSigmas reweighted(const std::vector<SensorResidualRms>& residuals, bool* changed_out = nullptr) const {
    SensorSigmas next = *this;
    bool changed = false;
    for (const SensorResidualRms& s : residuals) {
      const double factor = std::sqrt(s.normalised_rms.squaredNorm() / 3.0);
      if (!std::isfinite(factor) || !(factor > 0.0)) continue;  // exact data: nothing to scale by
      double& scale = next.scale.at(s.sensor);
      const double scaled = std::clamp(scale * factor, 1e-6, 1e6);
      changed = changed || std::abs(scaled / scale - 1.0) > 0.02;
      scale = scaled;
    }
    if (changed_out) *changed_out = changed;
    return next;
  }
};

/// Adds the solver's work of `from` (iterations, solves, times) to `into`.
void add_solver_work(const FitReport& from, FitReport& into) {
  into.iterations += from.iterations;
  into.solves += from.solves;
  into.solve_time_s += from.solve_time_s;
  into.solve_times += from.solve_times;
}

/// FitOptions::estimate_noise, iterative reweighting: each round multiplies every sensor's σ by
/// the RMS of its normalised residuals over the axes (the variance-component estimate Σz²/3N of
/// the last fit) and fits again, until no sensor's factor differs from 1 by more than 2 %. The
/// report is the last fit's, with the solver counts and times of all rounds.
/// `start`: the scales to begin with (those the knot-spacing search reached, or 1).
FitResult fit_with_estimated_noise(FitFunction fit, const fitting::PreparedFit& p, const FitOptions& given,
                                   SensorSigmas start = {}) {
  SensorSigmas sigmas = start;
  FitResult result = fit(p, sigmas.applied_to(given)).result;
  FitReport totals = result.report;
  int rounds = 1;
  for (; rounds < kMaxNoiseRounds; ++rounds) {
    bool changed = false;
    const SensorSigmas next = sigmas.reweighted(result.report.residual_rms, &changed);
    if (!changed) break;
    sigmas = next;
    result = fit(p, sigmas.applied_to(given)).result;
    add_solver_work(result.report, totals);
  }
  FitReport& report = result.report;
  report.noise_rounds = rounds;
  report.iterations = totals.iterations;
  report.solves = totals.solves;
  report.solve_time_s = totals.solve_time_s;
  report.solve_times = totals.solve_times;
  report.initial_cost = totals.initial_cost;  // of the first fit, with the start scales
  for (SensorResidualRms& s : report.residual_rms) s.sigma_scale = sigmas.scale.at(s.sensor);
  report.warnings = noise_model_warnings(report.residual_rms);
  return result;
}

/// The fit of a plan, with FitOptions::estimate_noise if set (from the scales `start`).
FitResult fit_plan(FitFunction fit, const FitPlan& plan, const SensorSigmas& start = {}) {
  FitResult result = plan.options.estimate_noise ? fit_with_estimated_noise(fit, plan.prepared, plan.options, start)
                                                 : fit(plan.prepared, plan.options).result;
  result.report.bridging_prior = plan.bridging;
  return result;
}


/// Mean over the sensors of log(held-out RMS): in physical units, so that trials whose σ differ
/// (reweighted as the search goes) compare; a difference of scores is the log of the geometric
/// mean of the sensors' RMS ratios, whatever their σ.
double held_out_score(const std::vector<SensorResidualRms>& held_out) {
  double sum = 0.0;
  for (const SensorResidualRms& s : held_out) sum += std::log(std::max(s.rms.norm(), 1e-300));
  return held_out.empty() ? 0.0 : sum / static_cast<double>(held_out.size());
}

/// The largest relative improvement of a sensor's held-out RMS from `coarse` to `fine`, and its name.
std::pair<double, std::string> best_improvement(const KnotSpacingTrial& coarse, const KnotSpacingTrial& fine) {
  std::pair<double, std::string> best{-std::numeric_limits<double>::infinity(), ""};
  for (const SensorResidualRms& f : fine.held_out) {
    for (const SensorResidualRms& c : coarse.held_out) {
      if (c.sensor != f.sensor || !(c.rms.norm() > 0.0)) continue;
      const double improvement = 1.0 - f.rms.norm() / c.rms.norm();
      if (improvement > best.first) best = {improvement, f.sensor};
    }
  }
  return best;
}

std::string seconds_text(TimeNs t) {
  std::ostringstream out;
  out << std::setprecision(4) << ns_to_seconds(t) << " s";
  return out.str();
}

std::string percent_text(double fraction) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << 100.0 * fraction << " %";
  return out.str();
}

/// FitOptions::knot_spacing_ns unset: fits on every other measurement at Δt = kAutoKnotSpacingStartNs,
/// Δt/2, …, scored by the residuals at the measurements left out (docs/fitting.md, "Knot
/// spacing"); then the fit of all measurements at the best trial's spacing.
FitResult fit_with_chosen_knots(FitFunction fit, const fitting::PreparedFit& measurements, const FitOptions& options) {
  // The densest list sets the finest spacing worth trying: kMinSamplesPerKnot of its held-in samples.
  double densest_step = std::numeric_limits<double>::infinity();
  for (const double step : {median_step_ns(measurements.poses), median_step_ns(measurements.imu)}) {
    if (step > 0.0) densest_step = std::min(densest_step, step);
  }
  const double finest = std::isfinite(densest_step) ? 2.0 * kMinSamplesPerKnot * densest_step : 1.0;
  TimeNs dt = std::max<TimeNs>(kAutoKnotSpacingStartNs, static_cast<TimeNs>(std::ceil(finest)));

  // With FitOptions::estimate_noise each trial is weighted by one reweighting step from the last
  // (so that a sensor whose stated noise is far off, as an IMU's static sensor.yaml in flight, does
  // not steer the search); the scales carry on into the final fit.
  FitOptions trial_options = options;
  trial_options.estimate_noise = false;
  SensorSigmas sigmas;
  std::vector<KnotSpacingTrial> trials;
  FitReport work;
  std::string reason;
  for (;; dt /= 2) {
    if (!trials.empty() && static_cast<double>(dt) < finest) {
      reason = "the next spacing, " + seconds_text(dt) + ", would leave fewer than " + number(kMinSamplesPerKnot) +
               " samples of the densest list per knot";
      break;
    }
    std::optional<FitPlan> plan;
    try {
      plan = plan_fit(measurements, sigmas.applied_to(trial_options), dt, true);
    } catch (const InvalidArgument& e) {
      if (trials.empty()) {  // too few measurements to hold half out: one fit at the start spacing
        reason = "too few measurements for held-out trials (" + std::string(e.what()) + ")";
        break;
      }
      reason = "at " + seconds_text(dt) + " the trial cannot be laid out (" + std::string(e.what()) + ")";
      break;
    }
    const fitting::FitOutcome outcome = fit(plan->prepared, plan->options);
    add_solver_work(outcome.result.report, work);
    trials.push_back({plan->prepared.grid.dt_ns, outcome.held_out, held_out_score(outcome.held_out), false});
    if (options.estimate_noise) sigmas = sigmas.reweighted(outcome.result.report.residual_rms);
    if (trials.size() < 2) continue;
    const KnotSpacingTrial& trial = trials.back();
    const KnotSpacingTrial& coarse = trials[trials.size() - 2];
    const auto [improvement, sensor] = best_improvement(coarse, trial);
    if (improvement > kKnotSearchImprovement && trial.score < coarse.score) continue;
    reason = "halving the spacing to " + seconds_text(trial.dt_ns) + " improved no sensor's held-out RMS by more than " +
             percent_text(kKnotSearchImprovement) + " (the most: " + sensor + ", " + percent_text(improvement) + ")" +
             (trial.score >= coarse.score ? " and made their geometric mean worse" : "");
    break;
  }
  TimeNs chosen = trials.empty() ? dt : trials.front().dt_ns;
  if (!trials.empty()) {
    auto best = std::min_element(trials.begin(), trials.end(),
                                 [](const KnotSpacingTrial& a, const KnotSpacingTrial& b) { return a.score < b.score; });
    best->chosen = true;
    chosen = best->dt_ns;
  }
  FitResult result = fit_plan(fit, plan_fit(measurements, options, chosen, false), sigmas);
  FitReport& report = result.report;
  add_solver_work(work, report);
  report.knot_spacing_trials = std::move(trials);
  report.knot_spacing_choice =
      (report.knot_spacing_trials.empty()
           ? "the start spacing " + seconds_text(chosen)
           : "the lowest held-out residuals of " + std::to_string(report.knot_spacing_trials.size()) +
                 " trial spacing(s) from " + seconds_text(report.knot_spacing_trials.front().dt_ns) + " down: " +
                 seconds_text(chosen)) +
      "; the search stopped because " + reason;
  return result;
}

}  // namespace

namespace {
std::string with_option_names(const std::string& text, const std::vector<std::string>& option_paths,
                              const InvalidFitOption::OptionName& name_of) {
  std::string out;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t open = text.find('{', at), close = text.find('}', open);
    if (open == std::string::npos || close == std::string::npos) {
      out += text.substr(at);
      break;
    }
    const std::string index = text.substr(open + 1, close - open - 1);
    const bool is_index = !index.empty() && index.size() <= 2 && index.find_first_not_of("0123456789") == std::string::npos &&
                          std::stoul(index) < option_paths.size();
    out += text.substr(at, open - at) + (is_index ? name_of(option_paths[std::stoul(index)]) : text.substr(open, close - open + 1));
    at = close + 1;
  }
  return out;
}
}  // namespace

InvalidFitOption::InvalidFitOption(std::string text, std::vector<std::string> option_paths)
    : InvalidArgument(with_option_names(text, option_paths, [](const std::string& path) { return path; })),
      text_(std::move(text)), option_paths_(std::move(option_paths)) {}

std::string InvalidFitOption::message(const OptionName& name_of) const {
  return with_option_names(text_, option_paths_, name_of);
}

FitResult fit_trajectory(const FitInput& input, const FitOptions& options) {
  const bool use_imu = options.imu.has_value();
  if (input.poses.empty() && (!use_imu || input.imu.empty())) {
    fail(use_imu ? "no measurements: the pose and IMU lists are both empty"
                 : "no measurements: the pose list is empty (and no IMU options ({0}) are set)",
         {"imu"});
  }
  if (use_imu && input.imu.empty()) fail("IMU options ({0}) are set but the IMU list is empty", {"imu"});
  if (!use_imu && !input.imu.empty()) {
    fail("the IMU list has " + std::to_string(input.imu.size()) +
             " samples but no IMU options ({0}) are set; give them (at least the IMU noise) or pass no IMU samples",
         {"imu"});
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
  p.t_max_ns = requested_end;  // the knots end there (plan_fit)
  p.poses = inside(poses, "poses", p.t_min_ns, requested_end, options.out_of_range, p.dropped_poses, input.poses);
  p.imu = inside(imu, "imu", p.t_min_ns, requested_end, options.out_of_range, p.dropped_imu, input.imu);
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

  const FitFunction fit = fit_function(options.model, options.order);
  if (!options.knot_spacing_ns) return fit_with_chosen_knots(fit, p, options);
  return fit_plan(fit, plan_fit(p, options, *options.knot_spacing_ns, false));
}

}  // namespace liespline
