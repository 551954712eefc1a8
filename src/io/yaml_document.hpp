#pragma once
// Private to src/io: a YAML file (sensor.yaml, imu.yaml, a Kalibr target yaml) parsed by yaml-cpp
// into one top-level mapping, with every message positioned at file:line:column, duplicate keys
// rejected, and the scalar conversions the readers share.

#include <cstddef>
#include <istream>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

namespace liespline::io::detail {

// A parsed document and what messages need to point into it.
struct YamlDocument {
  std::string source;
  YAML::Node root;
  std::size_t line_count = 0;

  /// TextFormatError at the node's position (at the end of the file for a node without one).
  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& what) const;
  [[noreturn]] void fail_at_end(const std::string& what) const;
};

/// Parses one document whose top level is a mapping with distinct keys (in every nested mapping,
/// too); a byte order mark and OpenCV's "%YAML:1.0" line are accepted. An empty document fails
/// with "no keys; expected " + expected.
YamlDocument load_yaml_mapping(std::istream& in, const std::string& source, std::string_view expected);

/// The scalar `node` as a finite double named `name` in messages.
double finite_yaml_value(const YamlDocument& document, const YAML::Node& node, const std::string& name);

/// The key node of `name` in `map` (for positions), or an undefined node.
YAML::Node yaml_key_node(const YAML::Node& map, std::string_view name);

}  // namespace liespline::io::detail
