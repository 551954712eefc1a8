#pragma once
// Private to src/io: what every named-column CSV reader shares (csv_columns.hpp's rules): the
// header line resolved against the requested names, and the selected numbers of a data row under
// ReadOptions::non_finite.

#include <array>
#include <cstddef>
#include <istream>
#include <span>
#include <string>
#include <vector>

#include "liespline/io/read_options.hpp"
#include "liespline/io/text_parsing.hpp"
#include "timed_rows.hpp"

namespace liespline::io::detail {

/// What a value column measures, for its bracketed unit in the header ("x [mm]").
enum class Quantity { kFree, kLength, kAngularRate, kAcceleration, kDimensionless };

/// The header of a named-column CSV and where the requested columns are in it.
struct NamedColumns {
  std::vector<std::string> header;          ///< every header field, as written
  std::size_t time_index = 0;
  TimeUnit time_unit = TimeUnit::kNanoseconds;
  std::vector<std::size_t> value_indices;  ///< one per requested value column, in request order
  std::vector<double> value_scales;         ///< factor to SI of each value column's unit (1 if none)
  std::string layout;                       ///< "the columns named in the header on line N", for messages

  /// The row format for read_timed_rows; it refers to `layout`, so it lives no longer than this.
  RowFormat row_format() const { return {header.size(), layout, time_index, time_unit}; }
  /// The header text of requested value column k.
  const std::string& value_name(std::size_t k) const { return header[value_indices[k]]; }
};

/// Reads the header line (the first non-blank line; '#' optional) and resolves the names. A name
/// matches a field exactly or without its bracketed unit; a missing name, or one matching two
/// fields, is an error at the header line. A bracketed unit of the time column ("t [s]") must be
/// ns or s and overrides time_unit. With `quantities` (one per value column), each value column's
/// bracketed unit must be one of its quantity's (see csv_poses.hpp) and sets its scale; without a
/// bracket the value is SI. Leaves the reader on the first data line.
NamedColumns read_named_header(TextLineReader& reader, const std::string& time_column, TimeUnit time_unit,
                               std::span<const std::string> value_columns, std::span<const Quantity> quantities = {});

/// For readers of samples (poses, IMU): InvalidArgument unless `got` == `expected` value columns
/// (`layout` names them) and unless options.non_finite is error or skip (a sample cannot hold NaN).
void check_sample_request(std::size_t got, std::size_t expected, std::string_view what, std::string_view layout,
                          const ReadOptions& options);

/// Parses the requested value fields of the current row into `values` (one per value index),
/// multiplied by their unit scales.
/// A malformed number is an error at its field; a non-finite one follows options.non_finite
/// (kError: an error at its field; kSkipRow: the line goes into the report and false is returned;
/// kKeep: the line goes into the report and the row is kept).
bool read_named_values(const TextLineReader& reader, const NamedColumns& columns, const ReadOptions& options,
                       ReadReport& report, std::span<double> values);

/// A whole named-column sample reader: checks the request, reads the header with the value
/// columns' quantities, then per kept row calls make(reader, named, t_ns, values) for the sample
/// (values in request order, scaled to SI).
template <class Sample, std::size_t N, class MakeSample>
ReadResult<Sample> read_named_samples(std::istream& in, const std::string& source, std::string_view what,
                                      std::string_view layout, const std::string& time_column, TimeUnit time_unit,
                                      const std::vector<std::string>& value_columns,
                                      const std::array<Quantity, N>& quantities, const ReadOptions& options,
                                      MakeSample&& make) {
  check_sample_request(value_columns.size(), N, what, layout, options);
  TextLineReader reader(in, source, FieldSeparator::kComma);
  const NamedColumns named = read_named_header(reader, time_column, time_unit, value_columns, quantities);
  ReadResult<Sample> result;
  std::array<double, N> values;
  read_timed_rows(reader, named.row_format(), options, result.report, [&](TimeNs t_ns) {
    if (!read_named_values(reader, named, options, result.report, values)) return false;
    result.samples.push_back(make(reader, named, t_ns, values, result.report));
    return true;
  });
  return result;
}

}  // namespace liespline::io::detail
