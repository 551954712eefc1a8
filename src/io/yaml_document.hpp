#pragma once
// The yaml-cpp side shared by the YAML readers (sensor.yaml / imu.yaml, Kalibr camchain.yaml):
// a parsed document that points its messages at file:line:column, duplicate keys rejected, and
// the checks of numbers and rigid transforms. Private to the io library (yaml-cpp is not public).

#include <cstddef>
#include <istream>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "liespline/io/io_errors.hpp"

namespace liespline::io::detail {

// A parsed document and what messages need to point into it.
struct YamlDocument {
  std::string source;
  YAML::Node root;
  std::size_t line_count = 0;

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& what) const;
  [[noreturn]] void fail_at_end(const std::string& what) const;
};

/// Reads and parses one YAML document whose top level is a mapping with distinct keys in every
/// mapping; `expected` says what an empty file should have held. TextFormatError otherwise,
/// FileError if the stream cannot be read.
YamlDocument load_yaml_document(std::istream& in, const std::string& source, std::string_view expected);

/// The number in a scalar node; TextFormatError (naming `name`) for a list, a non-number or a
/// non-finite value.
double finite_value(const YamlDocument& document, const YAML::Node& node, const std::string& name);

/// Why T is not a rigid transform (bottom row (0, 0, 0, 1) exactly; rotation block orthonormal
/// within kRigidRotationTolerance with determinant +1), naming it `name`; empty if it is one.
inline constexpr double kRigidRotationTolerance = 1e-6;
std::string rigid_transform_problem(const Eigen::Matrix4d& T, std::string_view name);

/// The key node of `name` in `map` (for positions), or an undefined node.
YAML::Node key_node(const YAML::Node& map, std::string_view name);

}  // namespace liespline::io::detail
