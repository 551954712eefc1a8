#pragma once
// The sample times of a simulated sensor: t_k = t_begin + k·P with the integer period
// P = round(1e9 / rate) ns, for every t_k ≤ t_end (the realised rate is 1e9 / P Hz).

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "liespline/core/errors.hpp"
#include "liespline/core/time.hpp"

namespace liespline::simulation {

/// The highest sensor rate: a period of 1 ns.
inline constexpr double kMaxSampleRateHz = 1e9;

/// The period in ns of a sensor at rate_hz; throws InvalidArgument unless the rate is finite,
/// positive and at most kMaxSampleRateHz.
inline TimeNs sample_period_ns(double rate_hz, const char* what) {
  if (!std::isfinite(rate_hz) || !(rate_hz > 0.0) || rate_hz > kMaxSampleRateHz) {
    std::ostringstream msg;
    msg.precision(17);
    msg << what << " = " << rate_hz << " Hz is invalid; it must be in (0, 1e9] Hz";
    throw InvalidArgument(msg.str());
  }
  return static_cast<TimeNs>(std::llround(1e9 / rate_hz));
}

/// Throws InvalidArgument for an invalid rate, t_end < t_begin or more than 100 million samples.
inline std::vector<TimeNs> sample_grid(TimeNs t_begin_ns, TimeNs t_end_ns, double rate_hz, const char* what) {
  const TimeNs period = sample_period_ns(rate_hz, what);
  if (t_end_ns < t_begin_ns) {
    throw InvalidArgument(std::string(what) + ": the interval end " + std::to_string(t_end_ns) +
                          " ns is before its start " + std::to_string(t_begin_ns) + " ns");
  }
  constexpr TimeNs kMaxSamples = 100'000'000;
  const TimeNs count = (t_end_ns - t_begin_ns) / period + 1;
  if (count > kMaxSamples) {
    throw InvalidArgument(std::string(what) + " gives " + std::to_string(count) + " samples; at most " +
                          std::to_string(kMaxSamples) + " are allowed");
  }
  std::vector<TimeNs> times;
  times.reserve(static_cast<std::size_t>(count));
  for (TimeNs k = 0; k < count; ++k) times.push_back(t_begin_ns + k * period);
  return times;
}

}  // namespace liespline::simulation
