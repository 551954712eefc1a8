#pragma once
// Option values that CLI11 reads as plain numbers and liespline checks and converts: 3-vectors
// ("--gravity 0,0,-9.81" or "--gravity 0 0 -9.81") and durations in seconds → int64 ns.

#include <cmath>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "liespline/core/errors.hpp"
#include "liespline/core/time.hpp"
#include "number_checks.hpp"

namespace liespline::cli {

/// Registers an option taking exactly three numbers, comma- or space-separated.
inline CLI::Option* add_vector3_option(CLI::App* app, const std::string& name, std::vector<double>& value,
                                       const std::string& description) {
  return app->add_option(name, value, description + " (X,Y,Z)")->expected(3)->delimiter(',')->capture_default_str();
}

/// Throws InvalidArgument for a non-finite entry.
inline Eigen::Vector3d vector3_option(const std::vector<double>& value, const std::string& name) {
  const Eigen::Vector3d v(value.at(0), value.at(1), value.at(2));
  if (!v.allFinite()) {
    throw InvalidArgument(name + " " + shortest(v(0)) + "," + shortest(v(1)) + "," + shortest(v(2)) +
                          " is invalid; every entry must be finite");
  }
  return v;
}

/// A positive duration in seconds → ns (rounded); throws InvalidArgument otherwise.
inline TimeNs seconds_option_to_ns(double seconds, const std::string& name) {
  if (!std::isfinite(seconds) || !(seconds > 0.0) || seconds > 9e9) {
    throw InvalidArgument(name + " " + shortest(seconds) + " s is invalid; it must be a positive finite number of seconds");
  }
  const TimeNs ns = seconds_to_ns(seconds);
  if (ns <= 0) throw InvalidArgument(name + " is below 1 ns");
  return ns;
}

}  // namespace liespline::cli
