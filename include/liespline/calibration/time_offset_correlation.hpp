#pragma once
// The camera–IMU time offset from the cross-correlation of two scalar signals, typically the
// angular speeds |ω_c|(t) (camera, e.g. 20 Hz, from the camera poses) and |ω_i|(t) (gyroscope,
// e.g. 200 Hz): speeds do not depend on the still unknown rotation between the sensors.
//
// Sign (Kalibr's timeshift_cam_imu): t_imu = t_cam + τ. An instant the camera stamps t is stamped
// t + τ by the IMU, so the camera signal at t matches the IMU signal at t + τ.
//
// Method: both signals are resampled by linear interpolation onto one grid (origin the first
// camera time, step the finer signal's median spacing unless given); for every lag L in
// [−max_offset, +max_offset] (in grid steps) the normalised (Pearson) correlation of c_k and
// i_{k+L} is taken over their overlap (lags overlapping less than half of the camera grid are
// skipped); the best lag is refined by the parabola through it and its neighbours. Refused
// (valid = false, why_not says why) when a signal is constant, the IMU covers less than half of
// the camera grid, the peak is below min_peak_correlation or lies at the edge of the lag range,
// or another local maximum more than peak_separation_steps away reaches max_second_peak_ratio of
// it (a periodic motion). The error grows as the camera signal gets sparse (aliasing): evaluate a
// camera spline densely rather than at the frame times only (docs/calibration.md has numbers).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "liespline/core/errors.hpp"
#include "liespline/core/time.hpp"

namespace liespline::calibration {

struct ScalarSample {
  TimeNs t_ns;
  double value;
};

struct TimeOffsetOptions {
  TimeNs max_offset_ns = 200'000'000;  ///< τ is searched in [−max, +max]
  TimeNs grid_step_ns = 0;             ///< 0: the finer signal's median sample spacing
  double min_peak_correlation = 0.5;
  double max_second_peak_ratio = 0.9;  ///< refuse a second local maximum at this fraction of the peak
  int peak_separation_steps = 3;       ///< local maxima closer than this many grid steps are the peak's own
};

struct TimeOffsetResult {
  double offset_s = 0.0;   ///< τ [s], t_imu = t_cam + τ, with its sub-step refinement
  TimeNs offset_ns = 0;    ///< τ rounded to whole nanoseconds
  double peak_correlation = 0.0;
  /// The highest other local maximum (NaN when there is none) and its lag [ns].
  double second_peak_correlation = std::numeric_limits<double>::quiet_NaN();
  TimeNs second_peak_offset_ns = 0;
  TimeNs grid_step_ns = 0;  ///< the resampling step used
  bool valid = false;
  std::string why_not;  ///< empty when valid
};

namespace detail {

/// a − b, refusing what does not fit in int64 (times near the ends of its range).
inline TimeNs difference_ns(TimeNs a, TimeNs b) {
  TimeNs d = 0;
  if (__builtin_sub_overflow(a, b, &d)) {
    throw InvalidArgument("time offset: the times " + std::to_string(a) + " and " + std::to_string(b) +
                          " ns are too far apart (their difference overflows int64)");
  }
  return d;
}

inline TimeNs floor_div(TimeNs a, TimeNs b) { return a / b - (a % b < 0 ? 1 : 0); }  // b > 0
inline TimeNs ceil_div(TimeNs a, TimeNs b) { return a / b + (a % b > 0 ? 1 : 0); }   // b > 0

inline void check_signal(const std::vector<ScalarSample>& signal, const char* name) {
  if (signal.size() < 3) {
    throw InvalidArgument(std::string("time offset: the ") + name + " signal has " + std::to_string(signal.size()) +
                          " samples; at least 3 are needed");
  }
  for (std::size_t k = 0; k < signal.size(); ++k) {
    if (!std::isfinite(signal[k].value)) {
      std::ostringstream msg;
      msg << "time offset: " << name << " sample " << k << " (t = " << signal[k].t_ns << " ns) has value "
          << signal[k].value << "; values must be finite";
      throw InvalidArgument(msg.str());
    }
    if (k > 0 && !(signal[k].t_ns > signal[k - 1].t_ns)) {
      throw InvalidArgument(std::string("time offset: ") + name + " sample " + std::to_string(k) + " at " +
                            std::to_string(signal[k].t_ns) + " ns does not follow sample " + std::to_string(k - 1) +
                            " at " + std::to_string(signal[k - 1].t_ns) + " ns; times must increase strictly");
    }
  }
}

inline TimeNs median_spacing_ns(const std::vector<ScalarSample>& signal) {
  std::vector<TimeNs> steps;
  steps.reserve(signal.size() - 1);
  for (std::size_t k = 1; k < signal.size(); ++k) steps.push_back(difference_ns(signal[k].t_ns, signal[k - 1].t_ns));
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

/// True when the values vary by less than rounding could explain (no information on time).
inline bool is_constant(const std::vector<ScalarSample>& signal) {
  const auto [lo, hi] = std::minmax_element(signal.begin(), signal.end(),
                                            [](const ScalarSample& a, const ScalarSample& b) { return a.value < b.value; });
  return !(hi->value - lo->value > 1e-12 * std::max(std::abs(hi->value), std::abs(lo->value)));
}

/// The signal at origin + (first + m)·step for m = 0 .. count − 1 (all inside its time range), by
/// linear interpolation, walking the samples once.
inline std::vector<double> resample(const std::vector<ScalarSample>& signal, TimeNs origin, TimeNs first,
                                    TimeNs count, TimeNs step) {
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(count));
  std::size_t a = 0;
  for (TimeNs m = 0; m < count; ++m) {
    const TimeNs t = origin + (first + m) * step;
    while (a + 2 < signal.size() && signal[a + 1].t_ns <= t) ++a;
    const ScalarSample& s0 = signal[a];
    const ScalarSample& s1 = signal[a + 1];
    const double u = static_cast<double>(t - s0.t_ns) / static_cast<double>(s1.t_ns - s0.t_ns);
    out.push_back(s0.value + u * (s1.value - s0.value));
  }
  return out;
}

/// Pearson correlation of a[0..n) and b[0..n) (two passes: means first, no cancellation); NaN
/// when either has no spread.
inline double pearson(const double* a, const double* b, std::size_t n) {
  double mean_a = 0.0, mean_b = 0.0;
  for (std::size_t k = 0; k < n; ++k) mean_a += a[k], mean_b += b[k];
  mean_a /= static_cast<double>(n);
  mean_b /= static_cast<double>(n);
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double da = a[k] - mean_a, db = b[k] - mean_b;
    ab += da * db, aa += da * da, bb += db * db;
  }
  if (!(aa > 0.0) || !(bb > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return ab / std::sqrt(aa * bb);
}

}  // namespace detail

/// τ with t_imu = t_cam + τ from the camera's and the IMU's scalar signals (times in int64 ns,
/// strictly increasing, each signal at least 3 samples). Throws InvalidArgument for malformed
/// input or options; a τ the data do not determine gives valid = false and why_not.
inline TimeOffsetResult estimate_time_offset(const std::vector<ScalarSample>& camera,
                                             const std::vector<ScalarSample>& imu,
                                             const TimeOffsetOptions& options = {}) {
  detail::check_signal(camera, "camera");
  detail::check_signal(imu, "IMU");
  if (!(options.max_offset_ns > 0) || options.grid_step_ns < 0 || !(options.peak_separation_steps >= 1) ||
      !(options.min_peak_correlation > -1.0 && options.min_peak_correlation <= 1.0) ||
      !(options.max_second_peak_ratio > 0.0 && options.max_second_peak_ratio <= 1.0)) {
    std::ostringstream msg;
    msg << "time offset: options out of range (max_offset_ns = " << options.max_offset_ns
        << " must be > 0, grid_step_ns = " << options.grid_step_ns
        << " >= 0, peak_separation_steps = " << options.peak_separation_steps
        << " >= 1, min_peak_correlation = " << options.min_peak_correlation
        << " in (-1, 1], max_second_peak_ratio = " << options.max_second_peak_ratio << " in (0, 1])";
    throw InvalidArgument(msg.str());
  }
  TimeOffsetResult result;
  const TimeNs step = options.grid_step_ns > 0
                          ? options.grid_step_ns
                          : std::min(detail::median_spacing_ns(camera), detail::median_spacing_ns(imu));
  result.grid_step_ns = step;
  constexpr TimeNs kMaxGridSamples = 100'000'000;  // 800 MB of doubles: surely a wrong step or range
  const TimeNs max_lag = options.max_offset_ns / step;
  if (max_lag < 2 || max_lag > kMaxGridSamples) {
    throw InvalidArgument("time offset: max_offset_ns = " + std::to_string(options.max_offset_ns) + " spans " +
                          std::to_string(max_lag) + " grid steps of " + std::to_string(step) +
                          " ns; it must span from 2 to " + std::to_string(kMaxGridSamples));
  }
  for (const auto* signal : {&camera, &imu}) {
    if (detail::is_constant(*signal)) {
      result.why_not = std::string("time offset: the ") + (signal == &camera ? "camera" : "IMU") +
                       " signal is constant (value " + std::to_string(signal->front().value) +
                       "): a time offset needs motion that varies in time";
      return result;
    }
  }

  // Camera grid k = 0..K at origin + k·step; IMU grid j = j_lo..j_hi, kept to the lags searched.
  const TimeNs origin = camera.front().t_ns;
  const TimeNs camera_count = detail::difference_ns(camera.back().t_ns, origin) / step + 1;
  const TimeNs j_lo = std::max(detail::ceil_div(detail::difference_ns(imu.front().t_ns, origin), step), -max_lag);
  const TimeNs j_hi =
      std::min(detail::floor_div(detail::difference_ns(imu.back().t_ns, origin), step), camera_count - 1 + max_lag);
  if (camera_count > kMaxGridSamples || j_hi - j_lo + 1 > kMaxGridSamples) {
    throw InvalidArgument("time offset: a grid step of " + std::to_string(step) + " ns over these signals needs more than " +
                          std::to_string(kMaxGridSamples) + " samples; choose a larger grid_step_ns");
  }
  // Lags are compared only where both cover at least half of the camera grid.
  const TimeNs min_overlap = std::max<TimeNs>(8, (camera_count + 1) / 2);
  if (j_hi - j_lo + 1 < min_overlap) {
    result.why_not = "time offset: the IMU signal overlaps the camera signal by " +
                     std::to_string(std::max<TimeNs>(j_hi - j_lo + 1, 0)) + " grid steps of " + std::to_string(step) +
                     " ns; at least " + std::to_string(min_overlap) + " are needed (half of the camera's span)";
    return result;
  }
  const std::vector<double> c = detail::resample(camera, origin, 0, camera_count, step);
  const std::vector<double> i = detail::resample(imu, origin, j_lo, j_hi - j_lo + 1, step);

  const std::size_t lag_count = static_cast<std::size_t>(2 * max_lag + 1);
  std::vector<double> rho(lag_count, std::numeric_limits<double>::quiet_NaN());
  for (TimeNs lag = -max_lag; lag <= max_lag; ++lag) {
    const TimeNs k_lo = std::max<TimeNs>(0, j_lo - lag), k_hi = std::min(camera_count - 1, j_hi - lag);
    if (k_hi - k_lo + 1 < min_overlap) continue;
    rho[static_cast<std::size_t>(lag + max_lag)] =
        detail::pearson(c.data() + k_lo, i.data() + (k_lo + lag - j_lo), static_cast<std::size_t>(k_hi - k_lo + 1));
  }
  std::size_t best = lag_count;
  for (std::size_t m = 0; m < lag_count; ++m) {
    if (std::isfinite(rho[m]) && (best == lag_count || rho[m] > rho[best])) best = m;
  }
  const auto lag_ns = [&](std::size_t m) { return (static_cast<TimeNs>(m) - max_lag) * step; };
  if (best == lag_count) {
    result.why_not = "time offset: no lag in the range has a defined correlation (a signal without spread over the overlap)";
    return result;
  }
  result.peak_correlation = rho[best];
  result.offset_ns = lag_ns(best);
  result.offset_s = ns_to_seconds(result.offset_ns);
  std::ostringstream msg;
  if (!(rho[best] >= options.min_peak_correlation)) {
    msg << "time offset: the correlation peak " << rho[best] << " at " << ns_to_seconds(lag_ns(best))
        << " s is below min_peak_correlation = " << options.min_peak_correlation
        << ": the signals do not show the same motion";
    result.why_not = msg.str();
    return result;
  }
  if (best == 0 || best + 1 == lag_count || !std::isfinite(rho[best - 1]) || !std::isfinite(rho[best + 1])) {
    msg << "time offset: the correlation peak " << rho[best] << " lies at the edge of the searched range, at "
        << ns_to_seconds(lag_ns(best)) << " s; widen max_offset_ns (" << options.max_offset_ns << " ns)";
    result.why_not = msg.str();
    return result;
  }
  // Other local maxima (the ends count when they rise towards the edge: a peak may lie beyond).
  for (std::size_t m = 0; m < lag_count; ++m) {
    const auto distance = static_cast<TimeNs>(m > best ? m - best : best - m);
    if (distance <= options.peak_separation_steps || !std::isfinite(rho[m])) continue;
    const bool above_left = m == 0 || !(rho[m - 1] > rho[m]);
    const bool above_right = m + 1 == lag_count || !(rho[m + 1] > rho[m]);
    if (above_left && above_right &&
        !(rho[m] <= result.second_peak_correlation)) {  // NaN (none yet) compares false
      result.second_peak_correlation = rho[m];
      result.second_peak_offset_ns = lag_ns(m);
    }
  }
  // Sub-step refinement: the vertex of the parabola through the peak and its neighbours.
  const double left = rho[best - 1], centre = rho[best], right = rho[best + 1];
  const double curvature = left - 2.0 * centre + right;
  const double shift = curvature < 0.0 ? std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5) : 0.0;
  const double offset_ns = (static_cast<double>(static_cast<TimeNs>(best) - max_lag) + shift) * static_cast<double>(step);
  result.offset_s = offset_ns * 1e-9;
  result.offset_ns = static_cast<TimeNs>(std::llround(offset_ns));
  if (result.second_peak_correlation >= options.max_second_peak_ratio * rho[best]) {
    msg << "time offset: the correlation peak " << rho[best] << " at " << result.offset_s
        << " s is not distinct: another local maximum " << result.second_peak_correlation << " at "
        << ns_to_seconds(result.second_peak_offset_ns) << " s reaches " << options.max_second_peak_ratio
        << " of it (a periodic motion?); record a less regular motion or narrow max_offset_ns";
    result.why_not = msg.str();
    return result;
  }
  result.valid = true;
  return result;
}

}  // namespace liespline::calibration
