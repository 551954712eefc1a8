#pragma once
// Time convention: every time in liespline is an int64 count of nanoseconds (`TimeNs`).
// Seconds as double are a convenience only: a double holds integers exactly up to 2^53 ns
// (about 104 days), so a Unix-epoch timestamp in seconds (1.4e9 s) keeps only ~0.2 µs resolution.
// Convert once at the boundary and keep integers inside.

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "liespline/core/errors.hpp"

namespace liespline {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNanosecondsPerSecond = 1'000'000'000;

/// Nanoseconds → seconds. Exact for |t| < 2^53 ns.
constexpr double ns_to_seconds(TimeNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }

/// Seconds → nanoseconds, rounded to the nearest nanosecond. Throws InvalidArgument for NaN,
/// infinity or values outside the int64 range.
inline TimeNs seconds_to_ns(double t_s) {
  const double ns = std::round(t_s * 1e9);
  // 2^63 is exactly representable; anything at or beyond it does not fit in int64.
  constexpr double kLimit = 9223372036854775808.0;
  if (!std::isfinite(ns) || ns >= kLimit || ns < -kLimit) {
    throw InvalidArgument("time " + std::to_string(t_s) +
                          " s cannot be represented as int64 nanoseconds (valid: |t| < 9.2e9 s)");
  }
  return static_cast<TimeNs>(ns);
}

}  // namespace liespline
