#include "liespline/io/csv_columns.hpp"

#include <cmath>

#include "named_columns.hpp"

namespace liespline::io {
namespace {

// "gyr_x [rad s^-1]" -> "gyr_x"; a name without a unit is returned as it is.
std::string_view without_unit(std::string_view header_field) {
  const std::size_t bracket = header_field.find('[');
  if (bracket == std::string_view::npos) return header_field;
  std::string_view name = header_field.substr(0, bracket);
  while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.remove_suffix(1);
  return name;
}

std::string header_list(const std::vector<std::string>& header) {
  std::string list;
  for (const std::string& name : header) list += (list.empty() ? "'" : ", '") + name + "'";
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
                                          " '" + header[found] + "' and column " + std::to_string(i + 1) + " '" +
                                          header[i] + "'; request it by its full header text");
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
                               std::span<const std::string> value_columns) {
  if (!reader.next_line()) reader.fail_at_end("empty file; expected a header line of column names");
  NamedColumns columns;
  for (const TextField& field : reader.fields()) columns.header.emplace_back(field.text);
  const std::size_t header_line = reader.line_number();
  columns.time_index = column_index(reader, columns.header, time_column);
  columns.time_unit = time_unit;
  for (const std::string& name : value_columns) columns.value_indices.push_back(column_index(reader, columns.header, name));
  columns.layout = "the columns named in the header on line " + std::to_string(header_line);
  reader.next_data_line();
  return columns;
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
                             " is not finite; expected a finite number (NonFinitePolicy::kKeep or kSkipRow "
                             "accept such rows and report them)");
    }
    finite = finite && std::isfinite(number.value);
    values[k] = number.value;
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
  std::ifstream in = detail::open_text_file(path);
  return read_csv_columns(in, path.string(), selection, options);
}

}  // namespace liespline::io
