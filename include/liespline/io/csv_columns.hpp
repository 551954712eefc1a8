#pragma once
// A comma-separated file with a header line of column names, read by name: the caller says
// which column holds the time (and in which unit) and which hold the values. Other columns are
// only counted, never parsed, so a file may carry anything else (e.g. BROAD's magnetometer).
//
//   #t [s],gyr_x [rad s^-1],gyr_y [rad s^-1],...     <- the first non-blank line; '#' optional
//   29.9985,0.004260,0.003196,...
//
// A requested name matches a header field either exactly ("gyr_x [rad s^-1]") or without its
// bracketed unit ("gyr_x"). Times are parsed exactly (TimeUnit::kSeconds: up to 9 decimals); a
// bracketed unit of the time column, [ns] or [s], overrides CsvColumnSelection::time_unit (any
// other is an error). Value units are not interpreted here (csv_poses.hpp and csv_imu.hpp do).

#include <cstddef>
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liespline/io/read_options.hpp"
#include "liespline/io/text_parsing.hpp"

namespace liespline::io {

struct CsvColumnSelection {
  std::string time_column;
  TimeUnit time_unit = TimeUnit::kNanoseconds;
  std::vector<std::string> value_columns;
};

/// Time series read from named columns; values has one row per sample and one column per
/// requested value column, in the order requested.
struct CsvTimeSeries {
  std::vector<std::string> value_columns;  ///< the header text of each selected value column
  std::vector<TimeNs> t_ns;
  Eigen::MatrixXd values;
  ReadReport report;
};

/// Throws TextFormatError (source:line:column) for an empty input, a requested name missing from
/// the header (the message lists the header) or matching two columns, a row with another column
/// count than the header, a malformed number or time, times not strictly increasing (equal ones
/// follow options.duplicates) and "nan"/"inf" in a selected column (unless options.non_finite
/// says kKeep or kSkipRow; the report lists those rows). FileError if the file cannot be read.
CsvTimeSeries read_csv_columns(std::istream& in, const std::string& source, const CsvColumnSelection& selection,
                               const ReadOptions& options = {});
CsvTimeSeries read_csv_columns(const std::filesystem::path& path, const CsvColumnSelection& selection,
                               const ReadOptions& options = {});

}  // namespace liespline::io
