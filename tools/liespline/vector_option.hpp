#pragma once
// Option values that CLI11 reads as plain numbers and liespline checks and converts: 3-vectors
// ("--gravity 0,0,-9.81" or "--gravity 0 0 -9.81") and durations in seconds → int64 ns.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "liespline/core/time.hpp"
#include "number_checks.hpp"
#include "usage_error.hpp"

namespace liespline::cli {

/// Registers an option taking exactly three finite numbers, comma- or space-separated.
inline CLI::Option* add_vector3_option(CLI::App* app, const std::string& name, std::vector<double>& value,
                                       const std::string& description) {
  return app->add_option(name, value, description + " (X,Y,Z)")
      ->expected(3)
      ->delimiter(',')
      ->check(finite_number())
      ->capture_default_str();
}

/// A 3-vector as the default value of an option registered by add_vector3_option.
inline std::vector<double> vector3_default(const Eigen::Vector3d& value) { return {value.x(), value.y(), value.z()}; }

/// The value of an option registered by add_vector3_option.
inline Eigen::Vector3d vector3_option(const std::vector<double>& value) {
  return Eigen::Vector3d(value.at(0), value.at(1), value.at(2));
}

/// A duration in seconds → ns (rounded). Options checked by seconds_duration() pass; any other
/// value is a usage error naming the option (seconds_problem).
inline TimeNs seconds_option_to_ns(double seconds, const std::string& name) {
  const std::string problem = seconds_problem(shortest(seconds), seconds, false);
  if (!problem.empty()) throw_usage_error(name + ": " + problem);
  return seconds_to_ns(seconds);
}

}  // namespace liespline::cli
