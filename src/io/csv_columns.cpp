#include "liespline/io/csv_columns.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <utility>

#include "liespline/core/errors.hpp"
#include "named_columns.hpp"

namespace liespline::io {
namespace {

using detail::Quantity;

// "gyr_x [rad s^-1]" -> "gyr_x"; a name without a unit is returned as it is.
std::string_view without_unit(std::string_view header_field) {
  const std::size_t bracket = header_field.find('[');
  if (bracket == std::string_view::npos) return header_field;
  std::string_view name = header_field.substr(0, bracket);
  while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.remove_suffix(1);
  return name;
}

// "gyr_x [rad s^-1]" -> "rad s^-1"; no bracket -> nullopt.
std::optional<std::string_view> unit_of(std::string_view header_field) {
  const std::size_t open = header_field.find('[');
  const std::size_t close = header_field.rfind(']');
  if (open == std::string_view::npos || close == std::string_view::npos || close < open) return std::nullopt;
  std::string_view unit = header_field.substr(open + 1, close - open - 1);
  while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
  while (!unit.empty() && unit.back() == ' ') unit.remove_suffix(1);
  return unit;
}

struct UnitScale {
  std::string_view unit;
  double scale;  // to SI
};

// The accepted spellings per quantity: the slash form and the ASL/BROAD exponent form.
std::span<const UnitScale> units_of(Quantity quantity) {
  static constexpr double kDegree = std::numbers::pi / 180.0;
  static constexpr double kStandardGravity = 9.80665;  // m/s^2 per g (CGPM 1901)
  static constexpr UnitScale kLength[] = {{"m", 1.0}, {"mm", 1e-3}};
  static constexpr UnitScale kAngularRate[] = {
      {"rad/s", 1.0}, {"rad s^-1", 1.0}, {"deg/s", kDegree}, {"deg s^-1", kDegree}};
  static constexpr UnitScale kAcceleration[] = {{"m/s^2", 1.0}, {"m s^-2", 1.0}, {"g", kStandardGravity}};
  static constexpr UnitScale kDimensionless[] = {{"", 1.0}};
  switch (quantity) {
    case Quantity::kLength: return kLength;
    case Quantity::kAngularRate: return kAngularRate;
    case Quantity::kAcceleration: return kAcceleration;
    case Quantity::kDimensionless: return kDimensionless;
    case Quantity::kFree: break;
  }
  return {};
}

std::string unit_list(std::span<const UnitScale> units) {
  std::string list;
  for (const UnitScale& u : units) list += (list.empty() ? "[" : ", [") + std::string(u.unit) + "]";
  return list;
}

// The scale of a value column's unit; an unknown unit is an error at its header field.
double unit_scale(const TextLineReader& reader, const TextField& field, Quantity quantity) {
  const std::optional<std::string_view> unit = unit_of(field.text);
  if (!unit || quantity == Quantity::kFree) return 1.0;
  for (const UnitScale& u : units_of(quantity)) {
    if (u.unit == *unit) return u.scale;
  }
  reader.fail(field, "column " + quoted_excerpt(field.text) + " has the unit [" + escaped_text(*unit) +
                         "]; accepted: " + unit_list(units_of(quantity)) + " or no unit (SI)");
}

std::string header_list(const std::vector<std::string>& header) {
  std::string list;
  for (const std::string& name : header) list += (list.empty() ? "'" : ", '") + escaped_text(name) + "'";
  return list;
}

// Index of the header field that `name` denotes; errors at the header line otherwise.
std::size_t column_index(const TextLineReader& reader, const std::vector<std::string>& header,
                         const std::string& name) {
  std::size_t found = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] != name && without_unit(header[i]) != name) continue;
    if (found != header.size()) {
      reader.fail(reader.fields()[i], "column name '" + name + "' matches both column " + std::to_string(found + 1) +
                                          " '" + escaped_text(header[found]) + "' and column " + std::to_string(i + 1) +
                                          " '" + escaped_text(header[i]) + "'; request it by its full header text");
    }
    found = i;
  }
  if (found == header.size()) {
    reader.fail(1, "no column named '" + name + "'; the header has " + header_list(header));
  }
  return found;
}

}  // namespace

namespace detail {

NamedColumns read_named_header(TextLineReader& reader, const std::string& time_column, TimeUnit time_unit,
                               std::span<const std::string> value_columns, std::span<const Quantity> quantities) {
  if (!reader.next_line()) reader.fail_at_end("empty file; expected a header line of column names");
  NamedColumns columns;
  for (const TextField& field : reader.fields()) columns.header.emplace_back(field.text);
  const std::size_t header_line = reader.line_number();
  columns.time_index = column_index(reader, columns.header, time_column);
  columns.time_unit = time_unit;
  const TextField& time_field = reader.fields()[columns.time_index];
  if (const std::optional<std::string_view> unit = unit_of(time_field.text)) {
    if (*unit != "ns" && *unit != "s") {
      reader.fail(time_field, "time column " + quoted_excerpt(time_field.text) + " has the unit [" +
                                  escaped_text(*unit) + "]; accepted: [ns], [s]");
    }
    columns.time_unit = *unit == "s" ? TimeUnit::kSeconds : TimeUnit::kNanoseconds;
  }
  for (std::size_t k = 0; k < value_columns.size(); ++k) {
    columns.value_indices.push_back(column_index(reader, columns.header, value_columns[k]));
    const Quantity quantity = k < quantities.size() ? quantities[k] : Quantity::kFree;
    columns.value_scales.push_back(unit_scale(reader, reader.fields()[columns.value_indices.back()], quantity));
  }
  columns.layout = "the columns named in the header on line " + std::to_string(header_line);
  reader.next_data_line();
  return columns;
}

void check_sample_request(std::size_t got, std::size_t expected, std::string_view what, std::string_view layout,
                          const ReadOptions& options) {
  if (got != expected) {
    throw InvalidArgument(std::string(what) + " needs " + std::to_string(expected) + " value columns (" +
                          std::string(layout) + " in that order), got " + std::to_string(got));
  }
  if (options.non_finite == NonFinitePolicy::kKeep) {
    throw InvalidArgument("the non-finite policy 'keep' cannot apply to " + std::string(what) +
                          " (a sample cannot hold NaN or inf); use 'error' or 'skip'");
  }
}

bool read_named_values(const TextLineReader& reader, const NamedColumns& columns, const ReadOptions& options,
                       ReadReport& report, std::span<double> values) {
  bool finite = true;
  for (std::size_t k = 0; k < columns.value_indices.size(); ++k) {
    const TextField& field = reader.fields()[columns.value_indices[k]];
    const Parsed<double> number = parse_number_text(field.text);
    if (!number.ok()) reader.fail(field, "column '" + columns.value_name(k) + "': " + number.error);
    if (!std::isfinite(number.value) && options.non_finite == NonFinitePolicy::kError) {
      reader.fail(field, "column '" + columns.value_name(k) + "': " + quoted_excerpt(field.text) +
                             " is not finite; expected a finite number" + std::string(kNonFiniteHint));
    }
    finite = finite && std::isfinite(number.value);
    values[k] = number.value * columns.value_scales[k];
  }
  if (finite) return true;
  if (options.non_finite == NonFinitePolicy::kSkipRow) {
    report.skipped_non_finite_lines.push_back(reader.line_number());
    return false;
  }
  report.kept_non_finite_lines.push_back(reader.line_number());
  return true;
}

}  // namespace detail

CsvTimeSeries read_csv_columns(std::istream& in, const std::string& source, const CsvColumnSelection& selection,
                               const ReadOptions& options) {
  TextLineReader reader(in, source, FieldSeparator::kComma);
  const detail::NamedColumns columns =
      detail::read_named_header(reader, selection.time_column, selection.time_unit, selection.value_columns);
  CsvTimeSeries series;
  for (std::size_t k = 0; k < columns.value_indices.size(); ++k) series.value_columns.push_back(columns.value_name(k));

  std::vector<double> values;  // row-major while reading; copied into the matrix at the end
  std::vector<double> row(columns.value_indices.size());
  detail::read_timed_rows(reader, columns.row_format(), options, series.report, [&](TimeNs t_ns) {
    if (!detail::read_named_values(reader, columns, options, series.report, row)) return false;
    series.t_ns.push_back(t_ns);
    values.insert(values.end(), row.begin(), row.end());
    return true;
  });
  const auto rows = static_cast<Eigen::Index>(series.t_ns.size());
  const auto cols = static_cast<Eigen::Index>(columns.value_indices.size());
  series.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), rows, cols);
  return series;
}

CsvTimeSeries read_csv_columns(const std::filesystem::path& path, const CsvColumnSelection& selection,
                               const ReadOptions& options) {
  std::ifstream in = open_text_file(path);
  return read_csv_columns(in, path.string(), selection, options);
}

}  // namespace liespline::io
