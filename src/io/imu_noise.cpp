// sensor.yaml: a parser for the small YAML subset EuRoC/Kalibr/Kimera files use (see
// imu_noise.hpp), then the noise model and T_BS taken from it.

#include "liespline/io/imu_noise.hpp"

#include <cmath>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "liespline/io/text_parsing.hpp"
#include "timed_rows.hpp"

namespace liespline::io {
namespace {

// A piece of text and where it starts (1-based).
struct YamlText {
  std::string text;
  std::size_t line = 0;
  std::size_t column = 0;
};

// One "key: ..." of the subset: a scalar, a flow list of scalars, or one level of nested keys.
struct YamlEntry {
  enum class Kind { kScalar, kList, kMapping };
  YamlText key;
  Kind kind = Kind::kScalar;
  YamlText scalar;
  std::vector<YamlText> items;
  std::vector<YamlEntry> children;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

class YamlSubsetParser {
 public:
  explicit YamlSubsetParser(TextLineReader& reader) : reader_(reader) {}

  std::vector<YamlEntry> parse() {
    std::vector<YamlEntry> top;
    bool directive_allowed = true, content_started = false, ended = false;
    std::size_t open_block = kNone;  // index in `top` of the "key:" whose nested lines follow
    std::size_t block_indent = 0;
    while (reader_.next_line()) {
      if (reader_.is_comment()) continue;
      const std::string_view text = reader_.text();
      const std::size_t indent = text.find_first_not_of(' ');
      if (text[indent] == '\t') reader_.fail(indent + 1, "tab in indentation; YAML indents with spaces only");
      const std::string_view body = trim(without_comment(text.substr(indent)));
      if (ended) reader_.fail(indent + 1, "text after the document end '...'; only one document is supported");
      if (body.starts_with('%')) {
        if (!directive_allowed) reader_.fail(indent + 1, "directive " + quoted_excerpt(body) + " must come first");
        if (!body.starts_with("%YAML")) {
          reader_.fail(indent + 1, "unsupported directive " + quoted_excerpt(body) + "; only %YAML is accepted");
        }
        directive_allowed = false;
        continue;
      }
      directive_allowed = false;
      if (body == "---") {
        if (content_started) reader_.fail(indent + 1, "a second document ('---') is not supported");
        continue;
      }
      if (body == "...") {
        ended = true;
        continue;
      }
      content_started = true;
      if (body.starts_with('-')) {
        reader_.fail(indent + 1, "block lists ('- item') are not supported; write a flow list [a, b, ...]");
      }
      std::vector<YamlEntry>* target = &top;
      if (indent > 0) {
        if (open_block == kNone) {
          reader_.fail(indent + 1, "unexpected indentation; nested lines must follow a 'key:' line without value");
        }
        if (block_indent == 0) block_indent = indent;
        if (indent != block_indent) {
          reader_.fail(indent + 1, "indentation " + std::to_string(indent) + " differs from " +
                                       std::to_string(block_indent) +
                                       " of the lines above; only one level of nesting is supported");
        }
        target = &top[open_block].children;
      } else {
        open_block = kNone;
      }
      YamlEntry entry = parse_entry(body, indent, *target);
      const bool opens_block = entry.kind == YamlEntry::Kind::kMapping;
      if (opens_block && indent > 0) {
        reader_.fail(indent + 1, "key '" + entry.key.text + "' opens a block inside a block; only one level of "
                                 "nesting is supported");
      }
      target->push_back(std::move(entry));
      if (opens_block) {
        open_block = top.size() - 1;
        block_indent = 0;
      }
    }
    return top;
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  // The text before a comment: '#' at the start or after a blank, outside quotes.
  static std::string_view without_comment(std::string_view s) {
    char quote = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (quote) {
        if (s[i] == quote) quote = 0;
      } else if (s[i] == '"' || s[i] == '\'') {
        quote = s[i];
      } else if (s[i] == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) {
        return s.substr(0, i);
      }
    }
    return s;
  }

  // Columns are counted from the start of the line; `offset` is where `body` starts in it.
  YamlEntry parse_entry(std::string_view body, std::size_t offset, const std::vector<YamlEntry>& siblings) {
    std::size_t colon = body.find(": ");
    if (colon == std::string_view::npos && body.ends_with(':')) colon = body.size() - 1;
    if (colon == std::string_view::npos || trim(body.substr(0, colon)).empty()) {
      reader_.fail(offset + 1, "expected 'key: value', got " + quoted_excerpt(body));
    }
    YamlEntry entry;
    entry.key = {std::string(trim(body.substr(0, colon))), reader_.line_number(), offset + 1};
    for (const YamlEntry& sibling : siblings) {
      if (sibling.key.text == entry.key.text) {
        reader_.fail(offset + 1, "duplicate key '" + entry.key.text + "'; it is already set on line " +
                                     std::to_string(sibling.key.line));
      }
    }
    std::string_view value = body.substr(colon + 1);
    std::size_t value_column = offset + colon + 2 + (value.size() - trim(value).size() > 0
                                                         ? value.find_first_not_of(" \t")
                                                         : 0);
    value = trim(value);
    if (value.starts_with("!!")) {  // a type tag such as OpenCV's "!!opencv-matrix" before a block
      const std::size_t tag_end = std::min(value.find(' '), value.size());
      if (!trim(value.substr(tag_end)).empty()) {
        reader_.fail(value_column, "a tag before a scalar (" + quoted_excerpt(value) + ") is not supported");
      }
      value = {};
    }
    if (value.empty()) {
      entry.kind = YamlEntry::Kind::kMapping;
    } else if (value.front() == '[') {
      entry.kind = YamlEntry::Kind::kList;
      entry.items = parse_flow_list(value.substr(1), value_column + 1);
    } else if (std::string_view("{&*|>!").find(value.front()) != std::string_view::npos) {
      reader_.fail(value_column, "value " + quoted_excerpt(value) +
                                     " uses YAML outside the supported subset (flow maps, anchors, aliases, "
                                     "block scalars, tags); expected a plain scalar or a flow list [a, b]");
    } else {
      entry.scalar = {unquoted(value, value_column), reader_.line_number(), value_column};
    }
    return entry;
  }

  std::string unquoted(std::string_view value, std::size_t column) const {
    if (value.front() != '"' && value.front() != '\'') return std::string(value);
    if (value.size() < 2 || value.back() != value.front()) {
      reader_.fail(column, "quoted value " + quoted_excerpt(value) + " has no closing quote on its line");
    }
    return std::string(value.substr(1, value.size() - 2));
  }

  // The items of "[a, b, ...]" after its '[', which may continue on the following lines.
  std::vector<YamlText> parse_flow_list(std::string_view rest, std::size_t column) {
    std::vector<YamlText> items;
    const std::size_t start_line = reader_.line_number();
    std::string item;
    YamlText pending;  // location of the item being read
    const auto finish_item = [&](bool closing) {
      const std::string_view text = trim(item);
      if (text.empty() && !(closing && items.empty() && pending.line == 0)) {
        if (closing && !items.empty() && pending.line == 0) return;  // "[a, b,]": a trailing comma
        reader_.fail(column, "empty item in a list; expected a value between commas");
      }
      if (!text.empty()) items.push_back({std::string(text), pending.line, pending.column});
      item.clear();
      pending = {};
    };
    for (;;) {
      for (std::size_t i = 0; i < rest.size(); ++i, ++column) {
        const char c = rest[i];
        if (c == ']') {
          finish_item(true);
          if (!trim(rest.substr(i + 1)).empty()) {
            reader_.fail(column + 1, "unexpected text " + quoted_excerpt(trim(rest.substr(i + 1))) + " after the list");
          }
          return items;
        }
        if (c == ',') {
          finish_item(false);
        } else if (c == '[' || c == '{') {
          reader_.fail(column, "nested lists and maps are not supported");
        } else {
          if (pending.line == 0 && c != ' ' && c != '\t') pending = {{}, reader_.line_number(), column};
          item += c;
        }
      }
      item += ' ';  // a line break separates like a blank
      do {
        if (!reader_.next_line()) {
          reader_.fail_at_end("list opened on line " + std::to_string(start_line) + " is not closed with ']'");
        }
      } while (reader_.is_comment());
      const std::string_view text = reader_.text();
      const std::size_t indent = text.find_first_not_of(" \t");
      rest = without_comment(text.substr(indent));
      column = indent + 1;
    }
  }

  TextLineReader& reader_;
};

[[noreturn]] void fail_at(const std::string& source, const YamlText& where, const std::string& what) {
  throw TextFormatError(source, where.line, where.column, what);
}

double finite_value(const std::string& source, const YamlText& value, const std::string& name) {
  const Parsed<double> number = parse_number_text(value.text);
  if (!number.ok()) fail_at(source, value, name + ": " + number.error);
  if (!std::isfinite(number.value)) fail_at(source, value, name + ": " + quoted_excerpt(value.text) + " is not finite");
  return number.value;
}

const YamlEntry* find(const std::vector<YamlEntry>& entries, std::string_view key) {
  for (const YamlEntry& entry : entries) {
    if (entry.key.text == key) return &entry;
  }
  return nullptr;
}

const YamlText& scalar_of(const std::string& source, const YamlEntry& entry) {
  if (entry.kind != YamlEntry::Kind::kScalar) {
    fail_at(source, entry.key, "'" + entry.key.text + "' must be a single value, not a list or nested block");
  }
  return entry.scalar;
}

double positive_value(const std::string& source, const YamlEntry& entry) {
  const YamlText& value = scalar_of(source, entry);
  const double x = finite_value(source, value, entry.key.text);
  if (!(x > 0.0)) fail_at(source, value, entry.key.text + " = " + value.text + " must be > 0");
  return x;
}

// Why T is not a rigid transform (bottom row, rotation block), or empty if it is one.
std::string rigid_transform_problem(const Eigen::Matrix4d& T) {
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) return "T_BS bottom row is not (0, 0, 0, 1); expected a rigid transform";
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double orthonormality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthonormality <= 1e-6) || !(R.determinant() > 0.0)) {
    return "T_BS rotation block is not a rotation (|R^T R - I| = " + format_double(orthonormality) +
           ", tolerance 1e-6, det must be +1)";
  }
  return {};
}

Eigen::Matrix4d transform(const std::string& source, const YamlEntry& t_bs) {
  if (t_bs.kind != YamlEntry::Kind::kMapping) {
    fail_at(source, t_bs.key, "T_BS must be a block with 'rows: 4', 'cols: 4' and 'data: [16 values]'");
  }
  for (const char* size : {"rows", "cols"}) {
    const YamlEntry* entry = find(t_bs.children, size);
    if (!entry) fail_at(source, t_bs.key, std::string("T_BS has no '") + size + ": 4'");
    const YamlText& value = scalar_of(source, *entry);
    if (finite_value(source, value, std::string("T_BS ") + size) != 4.0) {
      fail_at(source, value, std::string("T_BS ") + size + " = " + value.text + "; expected 4 (a 4x4 transform)");
    }
  }
  const YamlEntry* data = find(t_bs.children, "data");
  if (!data || data->kind != YamlEntry::Kind::kList) {
    fail_at(source, data ? data->key : t_bs.key, "T_BS needs 'data: [16 values]' (row-major 4x4)");
  }
  if (data->items.size() != 16) {
    fail_at(source, data->key, "T_BS data has " + std::to_string(data->items.size()) +
                                   " values; expected 16 (row-major 4x4)");
  }
  Eigen::Matrix4d T;
  for (int k = 0; k < 16; ++k) {
    T(k / 4, k % 4) = finite_value(source, data->items[std::size_t(k)], "T_BS data[" + std::to_string(k) + "]");
  }
  if (const std::string problem = rigid_transform_problem(T); !problem.empty()) {
    // Point at the bottom row or at the rotation block.
    fail_at(source, data->items[T.row(3) != Eigen::RowVector4d(0, 0, 0, 1) ? 12 : 0], problem);
  }
  return T;
}

}  // namespace

ImuNoise read_imu_noise(std::istream& in, const std::string& source) {
  TextLineReader reader(in, source, FieldSeparator::kWhitespace);
  const std::vector<YamlEntry> top = YamlSubsetParser(reader).parse();
  if (top.empty()) reader.fail_at_end("no keys; expected an IMU sensor.yaml with gyroscope_noise_density etc.");
  const auto required = [&](std::string_view key) -> const YamlEntry& {
    const YamlEntry* entry = find(top, key);
    if (!entry) reader.fail_at_end("missing key '" + std::string(key) + "' (an IMU sensor.yaml needs it)");
    return *entry;
  };
  ImuNoise noise;
  noise.gyroscope_noise_density = positive_value(source, required("gyroscope_noise_density"));
  noise.gyroscope_random_walk = positive_value(source, required("gyroscope_random_walk"));
  noise.accelerometer_noise_density = positive_value(source, required("accelerometer_noise_density"));
  noise.accelerometer_random_walk = positive_value(source, required("accelerometer_random_walk"));
  const YamlEntry* rate = find(top, "rate_hz");
  if (!rate) rate = find(top, "update_rate");
  if (!rate) reader.fail_at_end("missing key 'rate_hz' (EuRoC) or 'update_rate' (Kalibr)");
  noise.rate_hz = positive_value(source, *rate);
  if (const YamlEntry* t_bs = find(top, "T_BS")) noise.T_BS = transform(source, *t_bs);
  return noise;
}

ImuNoise read_imu_noise(const std::filesystem::path& path) {
  std::ifstream in = detail::open_text_file(path);
  return read_imu_noise(in, path.string());
}

void write_imu_noise(std::ostream& out, const ImuNoise& noise) {
  const std::pair<const char*, double> values[] = {
      {"rate_hz", noise.rate_hz},
      {"gyroscope_noise_density", noise.gyroscope_noise_density},
      {"gyroscope_random_walk", noise.gyroscope_random_walk},
      {"accelerometer_noise_density", noise.accelerometer_noise_density},
      {"accelerometer_random_walk", noise.accelerometer_random_walk},
  };
  for (const auto& [key, value] : values) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw InvalidArgument(std::string("IMU noise ") + key + " = " + format_double(value) +
                            " cannot be written; it must be a finite number > 0");
    }
  }
  std::string text = "%YAML:1.0\nsensor_type: imu\n";
  if (noise.T_BS) {
    if (!noise.T_BS->allFinite()) throw InvalidArgument("T_BS has a non-finite entry and cannot be written");
    if (const std::string problem = rigid_transform_problem(*noise.T_BS); !problem.empty()) {
      throw InvalidArgument(problem + "; it cannot be written");
    }
    text += "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
    for (int k = 0; k < 16; ++k) {
      text += format_double((*noise.T_BS)(k / 4, k % 4));
      text += k == 15 ? "]\n" : k % 4 == 3 ? ",\n         " : ", ";
    }
  }
  for (const auto& [key, value] : values) text += std::string(key) + ": " + format_double(value) + "\n";
  out << text;
}

void write_imu_noise(const std::filesystem::path& path, const ImuNoise& noise) {
  detail::write_text_file(path, [&](std::ostream& out) { write_imu_noise(out, noise); });
}

}  // namespace liespline::io
