#pragma once
// Internal to liespline::fit: numbers in the words of reports and warnings.

#include <ios>
#include <sstream>
#include <string>

namespace liespline::fitting {

/// `value` in fixed notation with `digits` decimals.
inline std::string fixed(double value, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

}  // namespace liespline::fitting
