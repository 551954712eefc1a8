#pragma once
// A stretch of time without measurements in one list. The fitter finds them and reports them;
// spline files carry the gaps of the data a spline was fitted to, so that `eval` can say which
// sample times lie where the spline is bridged by its prior rather than measured.

#include <string>

#include "liespline/core/time.hpp"

namespace liespline {

/// Consecutive samples of one list (kGapFactor times the list's median sampling period apart).
struct MeasurementGap {
  std::string list;      ///< "poses" or "imu"
  TimeNs begin_ns = 0;   ///< the last sample before the gap
  TimeNs end_ns = 0;     ///< the first sample after it
};

/// True when t lies strictly between the samples that bound the gap.
inline bool inside(const MeasurementGap& gap, TimeNs t_ns) { return gap.begin_ns < t_ns && t_ns < gap.end_ns; }

}  // namespace liespline
