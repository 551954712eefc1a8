// JSON reading and writing of spline descriptions; the only translation unit that uses
// nlohmann_json, so the header-only core stays free of it.

#include "liespline/io/spline_description.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "liespline/basis/blending_matrix.hpp"
#include "liespline/io/text_parsing.hpp"

namespace liespline::io {
namespace {

using Json = nlohmann::json;

constexpr std::array<GroupKind, 4> kGroups = {GroupKind::kSO3, GroupKind::kSE3, GroupKind::kR3xSO3,
                                              GroupKind::kRn};
constexpr std::array<std::string_view, 8> kKeys = {"format", "group", "dim",           "order",
                                                   "t0_ns",  "dt_ns", "control_points", "measurement_gaps"};
constexpr std::array<std::string_view, 3> kGapKeys = {"list", "begin_ns", "end_ns"};

template <std::size_t N>
std::string listed(const std::array<std::string_view, N>& names) {
  std::string text;
  for (std::string_view name : names) text += (text.empty() ? "" : ", ") + std::string(name);
  return text;
}

std::string layout(GroupKind group, int dim) {
  switch (group) {
    case GroupKind::kSO3: return "[qx,qy,qz,qw]";
    case GroupKind::kSE3:
    case GroupKind::kR3xSO3: return "[qx,qy,qz,qw,tx,ty,tz]";
    case GroupKind::kRn: return "[x1,...,x" + std::to_string(dim) + "]";
  }
  return {};
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw FormatError(source + ": " + what);
}

// The JSON text of a value, shortened so that a huge array does not flood the message.
std::string shown(const Json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

const Json& required(const Json& root, std::string_view key, const std::string& source) {
  const auto it = root.find(key);
  if (it == root.end()) fail(source, "missing field \"" + std::string(key) + "\"");
  return *it;
}

std::string required_string(const Json& root, std::string_view key, const std::string& source) {
  const Json& value = required(root, key, source);
  if (!value.is_string()) {
    fail(source, "field \"" + std::string(key) + "\" must be a string, got " + shown(value));
  }
  return value.get<std::string>();
}

std::int64_t required_int64(const Json& root, std::string_view key, const std::string& source) {
  const Json& value = required(root, key, source);
  const bool fits = value.is_number_integer() &&
                    (!value.is_number_unsigned() ||
                     value.get<std::uint64_t>() <= std::uint64_t(std::numeric_limits<std::int64_t>::max()));
  if (!fits) {
    fail(source, "field \"" + std::string(key) + "\" must be an integer in the int64 range [" +
                     std::to_string(std::numeric_limits<std::int64_t>::min()) + ", " +
                     std::to_string(std::numeric_limits<std::int64_t>::max()) + "], got " + shown(value));
  }
  return value.get<std::int64_t>();
}

int required_int(const Json& root, std::string_view key, const std::string& source) {
  const std::int64_t value = required_int64(root, key, source);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    fail(source, "field \"" + std::string(key) + "\" = " + std::to_string(value) + " is not a valid " +
                     std::string(key));
  }
  return static_cast<int>(value);
}

GroupKind parse_group(const std::string& name, const std::string& source) {
  for (GroupKind group : kGroups) {
    if (group_name(group) == name) return group;
  }
  fail(source, "unknown group \"" + escaped_text(name) + "\"; valid groups: \"SO3\", \"SE3\", \"R3xSO3\", \"Rn\"");
}

Eigen::VectorXd parse_control_point(const Json& point, std::size_t m, const SplineDescription& d) {
  const int expected = parameters_per_control_point(d.group, d.dim);
  const std::string where = "control point " + std::to_string(m);
  if (!point.is_array()) {
    fail(d.source, where + " must be an array " + layout(d.group, d.dim) + ", got " + shown(point));
  }
  if (point.size() != static_cast<std::size_t>(expected)) {
    fail(d.source, where + " has " + std::to_string(point.size()) + " values; group " +
                       std::string(group_name(d.group)) + " needs " + std::to_string(expected) + " " +
                       layout(d.group, d.dim));
  }
  Eigen::VectorXd values(expected);
  for (int c = 0; c < expected; ++c) {
    const Json& value = point[static_cast<std::size_t>(c)];
    if (!value.is_number()) {
      fail(d.source, where + ", value " + std::to_string(c) + " is " + shown(value) +
                         "; expected a finite number");
    }
    values(c) = value.get<double>();
  }
  return values;
}

void check_dim(const SplineDescription& d) {
  if (d.group == GroupKind::kRn ? d.dim < 1 : d.dim != 0) {
    fail(d.source, d.group == GroupKind::kRn
                       ? "dim = " + std::to_string(d.dim) + " is invalid for group Rn; it must be >= 1"
                       : "dim = " + std::to_string(d.dim) + " is only valid for group Rn");
  }
}

// The 1-based line of the second `"key":` in the text (the parser callback does not give positions).
std::size_t line_of_second_key(std::string_view text, const std::string& key) {
  const std::string quoted = "\"" + key + "\"";
  std::size_t seen = 0;
  for (std::size_t at = text.find(quoted); at != std::string_view::npos; at = text.find(quoted, at + 1)) {
    const std::size_t after = text.find_first_not_of(" \t\r\n", at + quoted.size());
    if (after == std::string_view::npos || text[after] != ':' || ++seen < 2) continue;
    return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  }
  return 1;
}

// Gaps lie inside the valid interval [t0, t0 + (N - K + 1) dt], sorted, with begin < end.
void check_gaps(const SplineDescription& d) {
  const __int128 t_max = static_cast<__int128>(d.t0_ns) +
                         static_cast<__int128>(d.control_points.size() - static_cast<std::size_t>(d.order) + 1) * d.dt_ns;
  for (std::size_t g = 0; g < d.measurement_gaps.size(); ++g) {
    const MeasurementGap& gap = d.measurement_gaps[g];
    const std::string where = "measurement_gaps[" + std::to_string(g) + "]";
    if (gap.list.empty()) fail(d.source, where + ": \"list\" is empty; it names the measurement list (poses, imu)");
    if (gap.begin_ns >= gap.end_ns) {
      fail(d.source, where + ": begin_ns " + std::to_string(gap.begin_ns) + " is not before end_ns " +
                         std::to_string(gap.end_ns));
    }
    if (gap.begin_ns < d.t0_ns || static_cast<__int128>(gap.end_ns) > t_max) {
      fail(d.source, where + ": [" + std::to_string(gap.begin_ns) + ", " + std::to_string(gap.end_ns) +
                         "] ns is outside the valid interval [" + std::to_string(d.t0_ns) + ", " +
                         std::to_string(static_cast<long long>(t_max)) + "] ns");
    }
    if (g > 0 && gap.begin_ns < d.measurement_gaps[g - 1].begin_ns) {
      fail(d.source, where + ": begin_ns " + std::to_string(gap.begin_ns) + " is before the previous gap's " +
                         std::to_string(d.measurement_gaps[g - 1].begin_ns) + "; gaps are sorted by begin_ns");
    }
  }
}

MeasurementGap parse_gap(const Json& entry, std::size_t index, const std::string& source) {
  const std::string where = "measurement_gaps[" + std::to_string(index) + "]";
  if (!entry.is_object()) fail(source, where + " must be an object {" + listed(kGapKeys) + "}, got " + shown(entry));
  for (const auto& item : entry.items()) {
    if (std::find(kGapKeys.begin(), kGapKeys.end(), item.key()) == kGapKeys.end()) {
      fail(source, where + ": unknown field \"" + escaped_text(item.key()) + "\"; valid fields: " + listed(kGapKeys));
    }
  }
  return {required_string(entry, "list", source + ": " + where), required_int64(entry, "begin_ns", source + ": " + where),
          required_int64(entry, "end_ns", source + ": " + where)};
}

// The spline is evaluated (cumulative form) through the increments between neighbouring control
// points: finite control points whose increment overflows (1e308 next to -1e308), or whose
// increment over dt overflows in a derivative up to the jerk (what `liespline eval` writes), would
// evaluate to inf/NaN. The derivative of the cumulative basis is bounded by K/dt per order.
void check_finite_evaluation(const SplineDescription& d) {
  const int first_translation = d.group == GroupKind::kRn ? 0 : 4;  // quaternions are unit, increments bounded
  const int count = parameters_per_control_point(d.group, d.dim);
  const double rate = d.order / (static_cast<double>(d.dt_ns) * 1e-9);
  constexpr const char* kDerivative[] = {"value", "velocity", "acceleration", "jerk"};
  for (std::size_t m = 1; m < d.control_points.size(); ++m) {
    for (int c = first_translation; c < count; ++c) {
      const double increment = d.control_points[m](c) - d.control_points[m - 1](c);
      double bound = std::abs(increment);
      for (int n = 0; n <= 3; ++n, bound *= rate) {
        if (std::isfinite(bound)) continue;
        fail(d.source, "control points " + std::to_string(m - 1) + " and " + std::to_string(m) + ", value " +
                           std::to_string(c) + " (" + format_double(d.control_points[m - 1](c)) + " then " +
                           format_double(d.control_points[m](c)) + "): the spline's " + kDerivative[n] +
                           " would not be finite at dt_ns = " + std::to_string(d.dt_ns) +
                           "; neighbouring control points must differ by at most " +
                           format_double(std::numeric_limits<double>::max() / std::pow(std::max(rate, 1.0), 3)));
      }
    }
  }
}

}  // namespace

std::string_view group_name(GroupKind group) {
  switch (group) {
    case GroupKind::kSO3: return "SO3";
    case GroupKind::kSE3: return "SE3";
    case GroupKind::kR3xSO3: return "R3xSO3";
    case GroupKind::kRn: return "Rn";
  }
  return "?";
}

void validate(const SplineDescription& d) {
  check_dim(d);
  if (d.order < kMinOrder || d.order > kMaxOrder) {
    fail(d.source, "order " + std::to_string(d.order) + " is outside the supported orders [" +
                       std::to_string(kMinOrder) + ", " + std::to_string(kMaxOrder) + "]");
  }
  if (d.dt_ns <= 0) {
    fail(d.source, "dt_ns = " + std::to_string(d.dt_ns) + " is invalid; the knot spacing must be > 0");
  }
  if (d.control_points.size() < static_cast<std::size_t>(d.order)) {
    fail(d.source, "a spline of order " + std::to_string(d.order) + " needs at least " +
                       std::to_string(d.order) + " control points, got " +
                       std::to_string(d.control_points.size()));
  }
  const int expected = parameters_per_control_point(d.group, d.dim);
  for (std::size_t m = 0; m < d.control_points.size(); ++m) {
    const Eigen::VectorXd& p = d.control_points[m];
    if (p.size() != expected) {
      fail(d.source, "control point " + std::to_string(m) + " has " + std::to_string(p.size()) +
                         " values; group " + std::string(group_name(d.group)) + " needs " +
                         std::to_string(expected) + " " + layout(d.group, d.dim));
    }
    for (int c = 0; c < expected; ++c) {
      if (!std::isfinite(p(c))) {
        std::ostringstream value;
        value << p(c);
        fail(d.source, "control point " + std::to_string(m) + ", value " + std::to_string(c) + " is " +
                           value.str() + "; expected a finite number");
      }
    }
  }
  check_finite_evaluation(d);
  check_gaps(d);
}

SplineDescription parse_spline_description(std::string_view json_text, std::string source) {
  json_text = without_byte_order_mark(json_text);
  Json root;
  // nlohmann keeps the last of repeated keys silently; a file with two "t0_ns" is ambiguous. The
  // keys of every open object are kept; objects below the top level are measurement_gaps entries.
  std::vector<std::set<std::string>> open_objects;
  std::size_t gap_objects = 0;
  std::string duplicate_key;
  std::optional<std::size_t> duplicate_in_gap;
  const auto note_duplicates = [&](int, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) {
      if (open_objects.size() == 1) ++gap_objects;
      open_objects.emplace_back();
    } else if (event == Json::parse_event_t::object_end) {
      open_objects.pop_back();
    } else if (event == Json::parse_event_t::key && duplicate_key.empty() && !open_objects.empty() &&
               !open_objects.back().insert(parsed.get<std::string>()).second) {
      duplicate_key = parsed.get<std::string>();
      if (open_objects.size() > 1) duplicate_in_gap = gap_objects - 1;
    }
    return true;
  };
  try {
    root = Json::parse(json_text.begin(), json_text.end(), note_duplicates);
  } catch (const Json::exception& e) {
    // nlohmann names the line, column and text it stopped at (NaN is not JSON), or the number
    // that overflows a double (1e999); its excerpt of the text may hold raw bytes.
    fail(source, "not valid JSON: " + escaped_text(e.what()));
  }
  if (duplicate_in_gap) {
    fail(source, "measurement_gaps[" + std::to_string(*duplicate_in_gap) + "]: duplicate field \"" +
                     escaped_text(duplicate_key) + "\"; each field may appear once");
  }
  if (!duplicate_key.empty()) {
    fail(source + ":" + std::to_string(line_of_second_key(json_text, duplicate_key)),
         "duplicate field \"" + escaped_text(duplicate_key) + "\"; each field may appear once");
  }
  if (!root.is_object()) fail(source, "the top level must be a JSON object, got " + shown(root));
  for (const auto& item : root.items()) {
    bool known = false;
    for (std::string_view key : kKeys) known = known || item.key() == key;
    if (!known) {
      fail(source, "unknown field \"" + escaped_text(item.key()) +
                       "\"; valid fields: " + listed(kKeys) + " (dim for Rn only)");
    }
  }

  const std::string format = required_string(root, "format", source);
  if (format != kSplineFormat) {
    fail(source, "unknown format \"" + escaped_text(format) + "\"; this version reads \"" + std::string(kSplineFormat) + "\"");
  }
  SplineDescription d;
  d.source = std::move(source);
  d.group = parse_group(required_string(root, "group", d.source), d.source);
  if (d.group == GroupKind::kRn) {
    d.dim = required_int(root, "dim", d.source);
  } else if (root.contains("dim")) {
    fail(d.source, "field \"dim\" = " + shown(root["dim"]) + " is only valid for group Rn");
  }
  d.order = required_int(root, "order", d.source);
  d.t0_ns = required_int64(root, "t0_ns", d.source);
  d.dt_ns = required_int64(root, "dt_ns", d.source);
  check_dim(d);  // before the control points are sized by it

  const Json& points = required(root, "control_points", d.source);
  if (!points.is_array()) {
    fail(d.source, "field \"control_points\" must be an array of " + layout(d.group, d.dim) +
                       " arrays, got " + shown(points));
  }
  d.control_points.reserve(points.size());
  for (std::size_t m = 0; m < points.size(); ++m) {
    d.control_points.push_back(parse_control_point(points[m], m, d));
  }
  if (const auto gaps = root.find("measurement_gaps"); gaps != root.end()) {
    if (!gaps->is_array()) fail(d.source, "field \"measurement_gaps\" must be an array, got " + shown(*gaps));
    for (std::size_t g = 0; g < gaps->size(); ++g) d.measurement_gaps.push_back(parse_gap((*gaps)[g], g, d.source));
  }
  validate(d);
  return d;
}

std::string format_spline_description(const SplineDescription& d) {
  validate(d);
  std::string out = "{\n";
  out += "  \"format\": " + Json(kSplineFormat).dump() + ",\n";
  out += "  \"group\": " + Json(group_name(d.group)).dump() + ",\n";
  if (d.group == GroupKind::kRn) out += "  \"dim\": " + std::to_string(d.dim) + ",\n";
  out += "  \"order\": " + std::to_string(d.order) + ",\n";
  out += "  \"t0_ns\": " + std::to_string(d.t0_ns) + ",\n";
  out += "  \"dt_ns\": " + std::to_string(d.dt_ns) + ",\n";
  out += "  \"control_points\": [\n";
  for (std::size_t m = 0; m < d.control_points.size(); ++m) {
    out += "    [";
    for (Eigen::Index c = 0; c < d.control_points[m].size(); ++c) {
      if (c > 0) out += ", ";
      out += Json(d.control_points[m](c)).dump();  // shortest round-trip representation
    }
    out += m + 1 < d.control_points.size() ? "],\n" : "]\n";
  }
  out += d.measurement_gaps.empty() ? "  ]\n" : "  ],\n  \"measurement_gaps\": [\n";
  for (std::size_t g = 0; g < d.measurement_gaps.size(); ++g) {
    const MeasurementGap& gap = d.measurement_gaps[g];
    out += "    {\"list\": " + Json(gap.list).dump() + ", \"begin_ns\": " + std::to_string(gap.begin_ns) +
           ", \"end_ns\": " + std::to_string(gap.end_ns) + (g + 1 < d.measurement_gaps.size() ? "},\n" : "}\n");
  }
  if (!d.measurement_gaps.empty()) out += "  ]\n";
  out += "}\n";
  return out;
}

SplineDescription read_spline_description(const std::filesystem::path& path) {
  std::ifstream in = open_text_file(path, "spline file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError("cannot read spline file '" + path.string() + "'");
  return parse_spline_description(text.str(), path.string());
}

void write_spline_description(const SplineDescription& d, const std::filesystem::path& path) {
  const std::string text = format_spline_description(d);
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw FileError("cannot create '" + temporary.string() + "': " + std::strerror(errno));
    }
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw FileError("cannot write '" + temporary.string() + "'");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw FileError("cannot rename '" + temporary.string() + "' to '" + path.string() + "': " + error.message());
  }
}

}  // namespace liespline::io
