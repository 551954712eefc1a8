#pragma once
// Private to src/io: what every named-column CSV reader shares (csv_columns.hpp's rules): the
// header line resolved against the requested names, and the selected numbers of a data row under
// ReadOptions::non_finite.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "liespline/io/read_options.hpp"
#include "liespline/io/text_parsing.hpp"
#include "timed_rows.hpp"

namespace liespline::io::detail {

/// The header of a named-column CSV and where the requested columns are in it.
struct NamedColumns {
  std::vector<std::string> header;          ///< every header field, as written
  std::size_t time_index = 0;
  TimeUnit time_unit = TimeUnit::kNanoseconds;
  std::vector<std::size_t> value_indices;  ///< one per requested value column, in request order
  std::string layout;                       ///< "the columns named in the header on line N", for messages

  /// The row format for read_timed_rows; it refers to `layout`, so it lives no longer than this.
  RowFormat row_format() const { return {header.size(), layout, time_index, time_unit}; }
  /// The header text of requested value column k.
  const std::string& value_name(std::size_t k) const { return header[value_indices[k]]; }
};

/// Reads the header line (the first non-blank line; '#' optional) and resolves the names. A name
/// matches a field exactly or without its bracketed unit; a missing name, or one matching two
/// fields, is an error at the header line. Leaves the reader on the first data line.
NamedColumns read_named_header(TextLineReader& reader, const std::string& time_column, TimeUnit time_unit,
                               std::span<const std::string> value_columns);

/// Parses the requested value fields of the current row into `values` (one per value index).
/// A malformed number is an error at its field; a non-finite one follows options.non_finite
/// (kError: an error at its field; kSkipRow: the line goes into the report and false is returned;
/// kKeep: the line goes into the report and the row is kept).
bool read_named_values(const TextLineReader& reader, const NamedColumns& columns, const ReadOptions& options,
                       ReadReport& report, std::span<double> values);

}  // namespace liespline::io::detail
