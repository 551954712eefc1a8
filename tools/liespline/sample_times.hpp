#pragma once
// The times at which `eval` samples a spline: read from a --times file, or a --rate grid.
//
// --times FILE: one int64 timestamp in nanoseconds per line, optionally surrounded by spaces or
// tabs (and a Windows line ending). Timestamps must be strictly increasing; blank, malformed,
// unsorted or duplicate lines are errors naming FILE:LINE.
//
// --rate HZ: the period is rounded once to whole nanoseconds, P = round(1e9 / HZ), and the grid is
// t_i = t_min + i·P in exact integer arithmetic for every t_i ≤ t_max (so t_max is included
// exactly when t_max − t_min is a multiple of P). The realised rate is 1e9 / P Hz.

#include <cstddef>
#include <string>
#include <vector>

#include "liespline/core/time.hpp"

namespace liespline::cli {

/// The most samples one evaluation produces; bounds memory and output size.
inline constexpr std::size_t kMaxSamples = 50'000'000;

struct SampleTimes {
  std::vector<TimeNs> times;
  std::vector<std::size_t> lines;  ///< line number of each time in `source`; empty for a grid
  std::string source;              ///< the times file, or a description of the grid
};

/// Throws io::FileError if the file cannot be read, io::FormatError (FILE:LINE, the offending
/// text) for a malformed, blank, unsorted or duplicate line, or for a file without timestamps.
SampleTimes read_times_file(const std::string& path);

/// Throws InvalidArgument for a rate that is not a positive finite number, whose period rounds
/// below 1 ns, or whose grid would exceed kMaxSamples.
SampleTimes rate_grid(TimeNs t_min_ns, TimeNs t_max_ns, double rate_hz);

/// Throws InvalidArgument naming the first time outside [t_min, t_max] (with its line), how many
/// are outside, and the valid interval of `spline_source`.
void require_inside(const SampleTimes& samples, TimeNs t_min_ns, TimeNs t_max_ns, const std::string& spline_source);

}  // namespace liespline::cli
