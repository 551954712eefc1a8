#pragma once
// Text of values for the calibration layer's messages: full precision by default, so that a user
// can find the offending value in their data.

#include <sstream>
#include <string>

#include <Eigen/Core>

namespace liespline::calibration::detail {

inline std::string vector_text(const Eigen::Vector3d& v, int precision = 17) {
  std::ostringstream s;
  s.precision(precision);
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

}  // namespace liespline::calibration::detail
