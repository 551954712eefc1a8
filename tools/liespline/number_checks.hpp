#pragma once
// CLI11 validators for numeric option values. A value outside its range is a usage error (exit
// status 2, "--option: why" on stderr), caught while the command line is parsed, before any file
// is read; CLI11's own PositiveNumber would print its range as 2.2e-308 to 1.8e308.

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "liespline/io/text_parsing.hpp"

namespace liespline::cli {

/// The shortest text that reads back to x ("-0.1", not "-0.10000000000000001").
inline std::string shortest(double x) { return io::format_shortest(x); }

/// x with `decimals` digits after the point, for the text reports.
inline std::string fixed(double x, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  return buffer;
}

/// A finite number > 0 (and at most `max`, when it is given).
inline CLI::Validator positive_number(std::optional<double> max = std::nullopt) {
  return CLI::Validator(
      [max](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not a number";
        if (!std::isfinite(value) || !(value > 0.0)) return text + " is invalid; it must be finite and > 0";
        if (max && value > *max) return text + " is invalid; it must be at most " + shortest(*max);
        return {};
      },
      max ? "in (0, " + shortest(*max) + "]" : "> 0");
}

/// A finite number >= 0.
inline CLI::Validator non_negative_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not a number";
        if (!std::isfinite(value) || value < 0.0) return text + " is invalid; it must be finite and >= 0";
        return {};
      },
      ">= 0");
}

/// A finite number (each entry of a vector option).
inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not a number";
        if (!std::isfinite(value)) return text + " is invalid; it must be finite";
        return {};
      },
      "finite");
}

/// Durations in seconds become int64 nanoseconds: at most this long, and no shorter than 1 ns
/// unless zero is allowed (an offset such as --from).
inline constexpr double kMaxOptionSeconds = 9e9;  // int64 ns reach 9.2e9 s
inline constexpr double kMinOptionSeconds = 1e-9;

/// Why `seconds` (typed as `text`) is not such a duration ("TEXT is invalid; ..."), or empty.
inline std::string seconds_problem(const std::string& text, double seconds, bool allow_zero) {
  if (!std::isfinite(seconds) || (allow_zero ? seconds < 0.0 : !(seconds > 0.0))) {
    return text + " is invalid; it must be finite and " + (allow_zero ? ">= 0" : "> 0");
  }
  if (!allow_zero && seconds < kMinOptionSeconds) {
    return text + " is invalid; it must be at least " + shortest(kMinOptionSeconds) + " s (1 ns)";
  }
  if (seconds > kMaxOptionSeconds) return text + " is invalid; it must be at most " + shortest(kMaxOptionSeconds) + " s";
  return {};
}

/// A duration in seconds that converts to int64 ns (seconds_problem).
inline CLI::Validator seconds_duration(bool allow_zero = false) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not a number";
        return seconds_problem(text, value, allow_zero);
      },
      allow_zero ? ">= 0" : "> 0");
}

/// The word `word` (e.g. "auto"), or a value `otherwise` accepts.
inline CLI::Validator word_or(std::string word, CLI::Validator otherwise) {
  const std::string description = word + " or " + otherwise.get_description();
  return CLI::Validator(
      [word, otherwise](std::string& text) -> std::string { return text == word ? std::string() : otherwise(text); },
      description);
}

/// An integer in [lo, hi]; negative input for an unsigned option is refused here, not wrapped.
/// Read as CLI11 reads it (strtoll, base prefixes allowed), but with overflow detected: CLI11
/// would saturate 99999999999999999999 and accept it.
inline CLI::Validator integer_in(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long value = std::strtoll(text.c_str(), &end, 0);
        if (text.empty() || *end != '\0') return "'" + text + "' is not an integer";
        if (errno == ERANGE || value < lo || value > hi) {
          return text + " is invalid; it must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        }
        return {};
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace liespline::cli
