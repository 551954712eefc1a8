#pragma once
// Where a measurement falls on a spline, fixed when its residual is built: segment `index`
// (its first control point), normalised time u ∈ [0, 1] and 1/Δt per second.
//
// Time offsets. A residual that estimates a sensor's clock offset τ [s] evaluates its segment at
//   u(τ) = u + τ/Δt,
// keeping the segment chosen at construction. For u(τ) slightly outside [0, 1] this is the
// segment's polynomial continued past its knot, which agrees with the neighbouring segment up
// to the (K−2)-th derivative, so the error grows like |Δu|^(K−1). The fitter should check
// contains(τ) after a solve and rebuild residuals whose measurement left its segment.
// At the ends of the interval there is no neighbouring segment: locate_continued places a time
// up to one knot interval outside it on the end segment's continued polynomial (u ∈ [−1, 2]),
// which is what a clock offset needs for the samples nearest the ends.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "liespline/core/errors.hpp"
#include "liespline/core/time.hpp"
#include "liespline/spline/knot_grid.hpp"

namespace liespline {

struct SegmentLocation {
  std::size_t index = 0;  ///< first control point of the segment
  double u = 0.0;         ///< normalised time at the measurement
  double inv_dt = 1.0;    ///< 1/Δt [1/s]

  /// u at a time offset τ [s] (the measurement is evaluated at t + τ).
  double u_at(double tau) const { return u + tau * inv_dt; }
  /// Whether t + τ still lies in this segment, i.e. u(τ) ∈ [0, 1].
  bool contains(double tau) const {
    const double v = u_at(tau);
    return v >= 0.0 && v <= 1.0;
  }
};

/// The segment of the knot grid at time t.
/// @return segment index, u ∈ [0, 1] and 1/Δt [1/s]
/// @throws OutOfRange outside the grid's interval.
inline SegmentLocation locate(const KnotGrid& grid, TimeNs t) {
  const SegmentTime s = grid.segment(t);
  return {s.index, s.u, grid.inverse_dt_seconds()};
}

/// The largest |u − clamp(u, 0, 1)| a residual accepts: the segment's polynomial continued by one
/// knot interval past either of its ends (locate_continued).
inline constexpr double kMaxSegmentContinuation = 1.0;

/// As locate(grid, t), but a time before the interval is placed on the first segment (u < 0) and
/// one after it on the last (u > 1), clamped to kMaxSegmentContinuation knot intervals outside.
inline SegmentLocation locate_continued(const KnotGrid& grid, TimeNs t) {
  if (grid.contains(t)) return locate(grid, t);
  const double dt = static_cast<double>(grid.dt_ns);
  const double beyond = std::min(kMaxSegmentContinuation * dt, t < grid.t_min_ns()
                                                                    ? static_cast<double>(grid.t_min_ns() - t)
                                                                    : static_cast<double>(t - grid.t_max_ns()));
  if (t < grid.t_min_ns()) return {0, -beyond / dt, grid.inverse_dt_seconds()};
  return {grid.num_segments() - 1, 1.0 + beyond / dt, grid.inverse_dt_seconds()};
}

/// The segment of a spline (UniformSpline or SplitSpline) at time t; throws OutOfRange outside
/// the spline's valid interval.
template <class Spline>
SegmentLocation locate(const Spline& spline, TimeNs t) {
  const auto s = spline.segment(t);
  return {s.index, s.u, static_cast<double>(kNanosecondsPerSecond) / static_cast<double>(spline.dt_ns())};
}

namespace detail {

/// Throws InvalidArgument unless u and 1/Δt are finite, u ∈ [−1, 2] (kMaxSegmentContinuation) and 1/Δt > 0.
inline void check_location(const SegmentLocation& at, const char* what) {
  if (!std::isfinite(at.u) || at.u < -kMaxSegmentContinuation || at.u > 1.0 + kMaxSegmentContinuation ||
      !std::isfinite(at.inv_dt) || !(at.inv_dt > 0.0)) {
    throw InvalidArgument(std::string(what) + ": segment location u = " + std::to_string(at.u) +
                          ", 1/dt = " + std::to_string(at.inv_dt) +
                          " is invalid; u must be in [-1, 2] (the segment, or its polynomial continued by one "
                          "knot interval) and 1/dt finite and > 0 (use locate() or locate_continued())");
  }
}

}  // namespace detail

}  // namespace liespline

namespace liespline::detail {

/// u of the evaluation: the location's u, plus τ/Δt when a time-offset block is given.
template <class T>
T evaluation_u(const SegmentLocation& at, const T* tau) {
  return tau == nullptr ? T(at.u) : T(at.u) + tau[0] * T(at.inv_dt);
}

}  // namespace liespline::detail
