#pragma once
// CLI11 validators for numeric option values. A value outside its range is a usage error (exit
// status 2, "--option: why" on stderr), caught while the command line is parsed, before any file
// is read; CLI11's own PositiveNumber would print its range as 2.2e-308 to 1.8e308.

#include <charconv>
#include <cmath>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace liespline::cli {

/// The shortest text that reads back to x ("-0.1", not "-0.10000000000000001").
inline std::string shortest(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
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

/// The word `word` (e.g. "auto"), or a finite number > 0.
inline CLI::Validator word_or_positive_number(std::string word) {
  const CLI::Validator number = positive_number();
  return CLI::Validator(
      [word, number](std::string& text) -> std::string { return text == word ? std::string() : number(text); },
      word + " or > 0");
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

/// An integer in [lo, hi]; negative input for an unsigned option is refused here, not wrapped.
inline CLI::Validator integer_in(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        long long value = 0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not an integer";
        if (value < lo || value > hi) {
          return text + " is invalid; it must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        }
        return {};
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace liespline::cli
