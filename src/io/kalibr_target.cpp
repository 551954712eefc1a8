// Kalibr's target yaml: the document parsed by yaml-cpp (yaml_document.hpp), then the target's
// values taken from it with positions (file:line:column) in every message.

#include "liespline/io/kalibr_target.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "liespline/io/io_errors.hpp"
#include "liespline/io/text_parsing.hpp"
#include "timed_rows.hpp"
#include "yaml_document.hpp"

namespace liespline::io {
namespace {

using calibration::TargetType;
using detail::YamlDocument;

// Kalibr's key names, in the order the structs hold the values: two counts, then two lengths.
constexpr std::array<std::string_view, 4> kAprilGridKeys = {"tagCols", "tagRows", "tagSize", "tagSpacing"};
constexpr std::array<std::string_view, 4> kCheckerboardKeys = {"targetCols", "targetRows", "rowSpacingMeters",
                                                               "colSpacingMeters"};

const std::array<std::string_view, 4>& keys_of(TargetType type) {
  return type == TargetType::kAprilGrid ? kAprilGridKeys : kCheckerboardKeys;
}

std::string keys_text(TargetType type) {
  std::string text = "target_type";
  for (const std::string_view key : keys_of(type)) text += ", " + std::string(key);
  return text;
}

class TargetReader {
 public:
  TargetReader(const YamlDocument& document, TargetType type) : document_(document), type_(type) {}

  // By value: assigning to an existing YAML::Node would assign into the node it refers to.
  YAML::Node value_of(std::size_t key_index) const {
    const std::string key(keys_of(type_)[key_index]);
    const YAML::Node value = document_.root[key];
    if (!value) {
      document_.fail_at_end("missing key '" + key + "'; a target_type '" + std::string(to_name(type_)) +
                            "' file needs " + keys_text(type_));
    }
    if (!value.IsScalar()) document_.fail(value.Mark(), key + " must be a single value, not a list or nested block");
    return value;
  }

  int count(std::size_t key_index, int minimum) const {
    const YAML::Node node = value_of(key_index);
    const std::string& text = node.Scalar();
    const std::string_view key = keys_of(type_)[key_index];
    const std::string range = "[" + std::to_string(minimum) + ", " + std::to_string(calibration::kMaxTargetGridSide) + "]";
    long long value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    const bool integer = (error == std::errc() || error == std::errc::result_out_of_range) && end == text.data() + text.size();
    if (!integer) {
      document_.fail(node.Mark(), std::string(key) + " = " + quoted_excerpt(text) + " is not an integer; expected an integer in " + range);
    }
    if (error == std::errc::result_out_of_range || value < minimum || value > calibration::kMaxTargetGridSide) {
      document_.fail(node.Mark(), std::string(key) + " = " + escaped_text(text) + " is out of range; valid: " + range);
    }
    return int(value);
  }

  double length(std::size_t key_index, bool zero_allowed) const {
    const YAML::Node node = value_of(key_index);
    const std::string key(keys_of(type_)[key_index]);
    const double value = detail::finite_value(document_, node, key);
    if (zero_allowed ? !(value >= 0.0) : !(value > 0.0)) {
      document_.fail(node.Mark(), key + " = " + escaped_text(node.Scalar()) + " is out of range; valid: a finite number " +
                                      (zero_allowed ? ">= 0" : "> 0"));
    }
    return value;
  }

 private:
  const YamlDocument& document_;
  TargetType type_;
};

}  // namespace

calibration::CalibrationTarget read_kalibr_target(std::istream& in, const std::string& source) {
  const YamlDocument document = detail::load_yaml_document(
      in, source, "a Kalibr target yaml: target_type ('" + choice_names_text<TargetType>() + "') and its keys");
  const YAML::Node type_node = document.root["target_type"];
  if (!type_node) {
    document.fail_at_end("missing key 'target_type'; valid values: " + choice_names_text<TargetType>());
  }
  if (!type_node.IsScalar()) document.fail(type_node.Mark(), "target_type must be a single value, not a list or nested block");
  TargetType type{};
  try {
    type = from_name<TargetType>(type_node.Scalar());
  } catch (const InvalidArgument& e) {
    document.fail(type_node.Mark(), e.what());
  }
  // A key of the other type means the target_type is wrong (or the file mixes two targets).
  const TargetType other = type == TargetType::kAprilGrid ? TargetType::kCheckerboard : TargetType::kAprilGrid;
  for (const std::string_view key : keys_of(other)) {
    if (const YAML::Node node = detail::key_node(document.root, key)) {
      document.fail(node.Mark(), "key '" + std::string(key) + "' belongs to a target_type '" + std::string(to_name(other)) +
                                     "' file, but target_type is '" + std::string(to_name(type)) + "', whose keys are " +
                                     keys_text(type));
    }
  }
  const TargetReader reader(document, type);
  if (type == TargetType::kAprilGrid) {
    const int cols = reader.count(0, calibration::kMinAprilGridSide);
    const int rows = reader.count(1, calibration::kMinAprilGridSide);
    return calibration::CalibrationTarget(
        calibration::AprilGrid{cols, rows, reader.length(2, false), reader.length(3, true)});
  }
  const int cols = reader.count(0, calibration::kMinCheckerboardSide);
  const int rows = reader.count(1, calibration::kMinCheckerboardSide);
  return calibration::CalibrationTarget(
      calibration::Checkerboard{cols, rows, reader.length(2, false), reader.length(3, false)});
}

calibration::CalibrationTarget read_kalibr_target(const std::filesystem::path& path) {
  std::ifstream in = open_text_file(path, "target yaml");
  return read_kalibr_target(in, path.string());
}

void write_kalibr_target(std::ostream& out, const calibration::CalibrationTarget& target) {
  const auto& keys = keys_of(target.type());
  const auto line = [&](std::size_t index, const std::string& value) { return std::string(keys[index]) + ": " + value + "\n"; };
  std::string text = "target_type: '" + std::string(to_name(target.type())) + "'\n";
  if (const auto* grid = std::get_if<calibration::AprilGrid>(&target.geometry())) {
    text += line(0, std::to_string(grid->tag_cols)) + line(1, std::to_string(grid->tag_rows)) +
            line(2, format_double(grid->tag_size_m)) + line(3, format_double(grid->tag_spacing));
  } else {
    const calibration::Checkerboard& board = std::get<calibration::Checkerboard>(target.geometry());
    text += line(0, std::to_string(board.target_cols)) + line(1, std::to_string(board.target_rows)) +
            line(2, format_double(board.row_spacing_m)) + line(3, format_double(board.col_spacing_m));
  }
  out << text;
}

void write_kalibr_target(const std::filesystem::path& path, const calibration::CalibrationTarget& target) {
  detail::write_text_file(path, [&](std::ostream& out) { write_kalibr_target(out, target); });
}

}  // namespace liespline::io
