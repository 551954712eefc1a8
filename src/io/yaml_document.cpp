// The shared yaml-cpp layer of the YAML readers (see yaml_document.hpp).

#include "yaml_document.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <vector>

#include <Eigen/Dense>

#include "liespline/io/text_parsing.hpp"

namespace liespline::io::detail {

void YamlDocument::fail(const YAML::Mark& mark, const std::string& what) const {
  if (mark.is_null()) fail_at_end(what);
  throw TextFormatError(source, std::size_t(mark.line) + 1, std::size_t(mark.column) + 1, what);
}

void YamlDocument::fail_at_end(const std::string& what) const {
  throw TextFormatError(source, line_count + 1, 1, what);
}

namespace {


// YAML lets a later key silently replace an earlier one; for calibration values that hides a
// mistake, so every mapping must have distinct keys.
// `parent` is the key of the enclosing mapping ("" at the top level), named in the message.
void reject_duplicate_keys(const YamlDocument& document, const YAML::Node& node, const std::string& parent) {
  if (node.IsSequence()) {
    for (const YAML::Node& item : node) reject_duplicate_keys(document, item, parent);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string("<not a scalar>");
    const auto [it, inserted] = first_line.emplace(key, entry.first.Mark().line + 1);
    if (!inserted) {
      document.fail(entry.first.Mark(), "duplicate key '" + escaped_text(key) + "'" +
                                            (parent.empty() ? "" : " in " + escaped_text(parent)) +
                                            " (already set on line " + std::to_string(it->second) +
                                            "); each key may appear once");
    }
    reject_duplicate_keys(document, entry.second, key);
  }
}

}  // namespace

YamlDocument load_yaml_document(std::istream& in, const std::string& source, std::string_view expected) {
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw FileError("cannot read '" + source + "'");
  text.erase(0, text.size() - without_byte_order_mark(text).size());
  // OpenCV (EuRoC, Kimera) writes "%YAML:1.0", which is not a YAML directive: blank that line,
  // keeping the line numbers.
  if (text.starts_with("%YAML:")) text.erase(0, std::min(text.find('\n'), text.size()));
  YamlDocument document{source, {}, std::size_t(std::count(text.begin(), text.end(), '\n'))};
  if (!text.empty() && text.back() != '\n') ++document.line_count;
  try {
    const std::vector<YAML::Node> documents = YAML::LoadAll(text);
    if (documents.size() > 1) {
      document.fail(documents[1].Mark(), "a second document ('---') is not supported; expected one");
    }
    if (!documents.empty()) document.root = documents.front();
  } catch (const YAML::Exception& e) {
    document.fail(e.mark, "not valid YAML: " + escaped_text(e.msg));
  }
  if (!document.root.IsDefined() || document.root.IsNull()) {
    document.fail_at_end("no keys; expected " + std::string(expected));
  }
  if (!document.root.IsMap()) {
    document.fail(document.root.Mark(), "expected 'key: value' lines (a mapping) at the top level");
  }
  reject_duplicate_keys(document, document.root, "");
  return document;
}

double finite_value(const YamlDocument& document, const YAML::Node& node, const std::string& name) {
  if (!node.IsScalar()) document.fail(node.Mark(), "'" + name + "' must be a single value, not a list or nested block");
  const Parsed<double> number = parse_number_text(node.Scalar());
  if (!number.ok()) document.fail(node.Mark(), name + ": " + number.error);
  if (!std::isfinite(number.value)) {
    document.fail(node.Mark(), name + ": " + quoted_excerpt(node.Scalar()) + " is not finite");
  }
  return number.value;
}

std::string rigid_transform_problem(const Eigen::Matrix4d& T, std::string_view name) {
  const std::string named(name);
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) return named + " bottom row is not (0, 0, 0, 1); expected a rigid transform";
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double orthonormality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  static_assert(kRigidRotationTolerance == 1e-6, "the message below states the tolerance");
  if (!(orthonormality <= kRigidRotationTolerance) || !(R.determinant() > 0.0)) {
    return named + " rotation block is not a rotation (|R^T R - I| = " + format_double(orthonormality) +
           ", tolerance 1e-6, det must be +1)";
  }
  return {};
}

// The key node of `name` (for positions), or a null node.
YAML::Node key_node(const YAML::Node& map, std::string_view name) {
  for (const auto& entry : map) {
    if (entry.first.IsScalar() && entry.first.Scalar() == name) return entry.first;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

}  // namespace liespline::io::detail
