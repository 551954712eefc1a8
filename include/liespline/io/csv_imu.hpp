#pragma once
// IMU samples from a comma-separated file with named columns (the header rules of csv_columns.hpp):
// a time column and six value columns giving, in this order, the gyroscope x, y, z and the
// accelerometer x, y, z, whatever the file calls them and in whatever order the file has them.
// A header field may carry its unit in brackets, which the reader applies:
//   time           [ns] or [s]                              (no bracket: ImuCsvColumns::time_unit)
//   gyroscope      [rad/s], [rad s^-1], [deg/s], [deg s^-1]  (no bracket: rad/s)
//   accelerometer  [m/s^2], [m s^-2], [g] (9.80665 m/s^2)    (no bracket: m/s^2)
// Any other unit is an error at the header naming the accepted ones. BROAD's file reads as
//
//   #t [s],gyr_x [rad s^-1],gyr_y [rad s^-1],gyr_z [rad s^-1],acc_x [m s^-2],...
//   (time "t", values gyr_x, gyr_y, gyr_z, acc_x, acc_y, acc_z)

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "liespline/io/read_options.hpp"
#include "liespline/io/text_parsing.hpp"
#include "liespline/io/trajectory_samples.hpp"

namespace liespline::io {

/// The time column and, exactly six, gyroscope x, y, z then accelerometer x, y, z value columns.
struct ImuCsvColumns {
  std::string time = "t_ns";
  TimeUnit time_unit = TimeUnit::kNanoseconds;  ///< unless the header gives [ns] or [s]
  std::vector<std::string> values = {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
};

/// Throws InvalidArgument unless columns.values has six names or if options.non_finite is kKeep;
/// otherwise the errors of read_csv_columns (TextFormatError at file:line:column) and a unit
/// outside the table above. NonFinitePolicy::kSkipRow skips rows with NaN/inf in the six columns.
ReadResult<ImuSample> read_csv_imu(std::istream& in, const std::string& source, const ImuCsvColumns& columns = {},
                                   const ReadOptions& options = {});
/// The file version; FileError if it cannot be opened or is a directory.
ReadResult<ImuSample> read_csv_imu(const std::filesystem::path& path, const ImuCsvColumns& columns = {},
                                   const ReadOptions& options = {});

}  // namespace liespline::io
