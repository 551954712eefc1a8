#include "sample_times.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "liespline/core/errors.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/io/text_parsing.hpp"

namespace liespline::cli {
namespace {

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::string interval(TimeNs t_min_ns, TimeNs t_max_ns) {
  return "[" + std::to_string(t_min_ns) + ", " + std::to_string(t_max_ns) + "] ns";
}

// A double as the user typed it (17 significant digits at most, no trailing zeros).
std::string number(double x) {
  std::ostringstream text;
  text.precision(17);
  text << x;
  return text.str();
}

}  // namespace

SampleTimes read_times_file(const std::string& path) {
  std::ifstream in = io::open_text_file(path, "times file");
  SampleTimes samples;
  samples.source = path;
  std::string line;
  for (std::size_t line_number = 1; std::getline(in, line); ++line_number) {
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    // The same byte-order-mark rule as every reader of liespline::io.
    const std::string_view text = trimmed(line_number == 1 ? io::without_byte_order_mark(line) : line);
    if (text.empty()) throw io::FormatError(where + "blank line; expected one int64 timestamp in ns per line");
    TimeNs t = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), t);
    if (error == std::errc::result_out_of_range) {
      throw io::FormatError(where + io::quoted_excerpt(text) + " does not fit in int64 ns [" +
                            std::to_string(std::numeric_limits<TimeNs>::min()) + ", " +
                            std::to_string(std::numeric_limits<TimeNs>::max()) + "]");
    }
    if (error != std::errc() || end != text.data() + text.size()) {
      throw io::FormatError(where + io::quoted_excerpt(text) + " is not an integer timestamp in ns");
    }
    if (!samples.times.empty() && t <= samples.times.back()) {
      throw io::FormatError(where + std::to_string(t) + " ns is not after " + std::to_string(samples.times.back()) +
                            " ns on line " + std::to_string(samples.lines.back()) +
                            "; timestamps must be strictly increasing");
    }
    if (samples.times.size() == kMaxSamples) {
      throw io::FormatError(where + "more than " + std::to_string(kMaxSamples) + " timestamps");
    }
    samples.times.push_back(t);
    samples.lines.push_back(line_number);
  }
  if (in.bad()) throw io::FileError("cannot read times file '" + path + "'");
  if (samples.times.empty()) throw io::FormatError(path + ": no timestamps; expected one int64 timestamp in ns per line");
  return samples;
}

SampleTimes rate_grid(TimeNs t_min_ns, TimeNs t_max_ns, double rate_hz) {
  const std::string rate = number(rate_hz);
  if (!std::isfinite(rate_hz) || !(rate_hz > 0.0)) {
    throw InvalidArgument("--rate " + rate + " Hz is invalid; it must be a positive finite number");
  }
  const double period = std::round(1e9 / rate_hz);
  if (period < 1.0) {
    throw InvalidArgument("--rate " + rate + " Hz has a period below 1 ns; the valid range is (0, 2e9] Hz");
  }
  // t_max − t_min fits in int64 (the spline checks it); a period beyond it samples t_min only.
  const TimeNs span_ns = t_max_ns - t_min_ns;
  const bool single = period > static_cast<double>(span_ns);
  const TimeNs period_ns = single ? 1 : static_cast<TimeNs>(period);
  const std::size_t count = single ? 1 : static_cast<std::size_t>(span_ns / period_ns) + 1;
  if (count > kMaxSamples) {
    throw InvalidArgument("--rate " + rate + " Hz gives " + std::to_string(count) + " samples over " +
                          interval(t_min_ns, t_max_ns) + "; at most " + std::to_string(kMaxSamples) +
                          " are allowed");
  }
  SampleTimes samples;
  samples.source = "--rate " + rate + " Hz (period " + number(period) + " ns)";
  samples.times.reserve(count);
  for (std::size_t i = 0; i < count; ++i) samples.times.push_back(t_min_ns + static_cast<TimeNs>(i) * period_ns);
  return samples;
}

void require_inside(const SampleTimes& samples, TimeNs t_min_ns, TimeNs t_max_ns, const std::string& spline_source) {
  std::size_t outside = 0, first = 0;
  for (std::size_t i = 0; i < samples.times.size(); ++i) {
    if (samples.times[i] < t_min_ns || samples.times[i] > t_max_ns) {
      if (outside++ == 0) first = i;
    }
  }
  if (outside == 0) return;
  const std::string where =
      samples.lines.empty() ? samples.source : samples.source + ":" + std::to_string(samples.lines[first]);
  throw InvalidArgument(where + ": time " + std::to_string(samples.times[first]) +
                        " ns is outside the valid interval " + interval(t_min_ns, t_max_ns) + " of " +
                        spline_source + " (" + std::to_string(outside) + " of " +
                        std::to_string(samples.times.size()) + " times are outside)");
}

}  // namespace liespline::cli
