#pragma once
// What the calibration layer's input checks share: value text for messages (full precision by
// default, so that a user can find the offending value in their data) and the check of two lists
// that must pair up.

#include <cstddef>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "liespline/core/errors.hpp"

namespace liespline::calibration::detail {

inline std::string vector_text(const Eigen::Vector3d& v, int precision = 17) {
  std::ostringstream s;
  s.precision(precision);
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

/// Two lists whose elements pair up one to one, with at least `minimum` pairs; the message reads
/// "<context>: 3 <first_name> but 2 <second_name>; <pairing>" or "<context>: 2 <pair_name>; at
/// least 3 are needed".
struct PairedLists {
  const char* context;
  const char* first_name;
  const char* second_name;
  const char* pairing;
  const char* pair_name;
};

inline void check_paired_sizes(const PairedLists& lists, std::size_t first_size, std::size_t second_size,
                               std::size_t minimum) {
  if (first_size != second_size) {
    throw InvalidArgument(std::string(lists.context) + ": " + std::to_string(first_size) + " " + lists.first_name +
                          " but " + std::to_string(second_size) + " " + lists.second_name + "; " + lists.pairing);
  }
  if (first_size < minimum) {
    throw InvalidArgument(std::string(lists.context) + ": " + std::to_string(first_size) + " " + lists.pair_name +
                          "; at least " + std::to_string(minimum) + " are needed");
  }
}

}  // namespace liespline::calibration::detail
