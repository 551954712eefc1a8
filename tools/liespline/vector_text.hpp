#pragma once
// A 3-vector in the demos' text reports: "(x, y, z)" with a fixed number of decimals.

#include <string>

#include <Eigen/Core>

#include "number_checks.hpp"

namespace liespline::cli {

inline std::string vector_text(const Eigen::Vector3d& v, int decimals) {
  return "(" + fixed(v.x(), decimals) + ", " + fixed(v.y(), decimals) + ", " + fixed(v.z(), decimals) + ")";
}

}  // namespace liespline::cli
