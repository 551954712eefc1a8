#include "yaml_document.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <vector>

#include "liespline/io/io_errors.hpp"
#include "liespline/io/text_parsing.hpp"

namespace liespline::io::detail {
namespace {

// YAML lets a later key silently replace an earlier one; for calibration values that hides a
// mistake, so every mapping must have distinct keys.
void reject_duplicate_keys(const YamlDocument& document, const YAML::Node& node) {
  if (node.IsSequence()) {
    for (const YAML::Node& item : node) reject_duplicate_keys(document, item);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string("<not a scalar>");
    const auto [it, inserted] = first_line.emplace(key, entry.first.Mark().line + 1);
    if (!inserted) {
      document.fail(entry.first.Mark(), "duplicate key '" + escaped_text(key) + "' (already set on line " +
                                            std::to_string(it->second) + "); each key may appear once");
    }
    reject_duplicate_keys(document, entry.second);
  }
}

}  // namespace

void YamlDocument::fail(const YAML::Mark& mark, const std::string& what) const {
  if (mark.is_null()) fail_at_end(what);
  throw TextFormatError(source, std::size_t(mark.line) + 1, std::size_t(mark.column) + 1, what);
}

void YamlDocument::fail_at_end(const std::string& what) const { throw TextFormatError(source, line_count + 1, 1, what); }

YamlDocument load_yaml_mapping(std::istream& in, const std::string& source, std::string_view expected) {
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
  if (!document.root.IsDefined() || document.root.IsNull()) document.fail_at_end("no keys; expected " + std::string(expected));
  if (!document.root.IsMap()) {
    document.fail(document.root.Mark(), "expected 'key: value' lines (a mapping) at the top level");
  }
  reject_duplicate_keys(document, document.root);
  return document;
}

double finite_yaml_value(const YamlDocument& document, const YAML::Node& node, const std::string& name) {
  if (!node.IsScalar()) document.fail(node.Mark(), "'" + name + "' must be a single value, not a list or nested block");
  const Parsed<double> number = parse_number_text(node.Scalar());
  if (!number.ok()) document.fail(node.Mark(), name + ": " + number.error);
  if (!std::isfinite(number.value)) {
    document.fail(node.Mark(), name + ": " + quoted_excerpt(node.Scalar()) + " is not finite");
  }
  return number.value;
}

YAML::Node yaml_key_node(const YAML::Node& map, std::string_view name) {
  for (const auto& entry : map) {
    if (entry.first.IsScalar() && entry.first.Scalar() == name) return entry.first;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

}  // namespace liespline::io::detail
