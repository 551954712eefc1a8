#pragma once
// Reading the measurements `fit` takes: poses (TUM, EuRoC ground truth or a named-column CSV) and
// an EuRoC IMU CSV, with what each reader reported, for the fit report.

#include <cstddef>
#include <string>
#include <vector>

#include "liespline/core/samples.hpp"
#include "liespline/io/read_options.hpp"

namespace liespline::cli {

enum class PoseFormat { kTum, kEuroc, kCsv };

/// Columns of a named-column pose CSV (the defaults are `eval`'s column names).
struct PoseCsvColumns {
  std::string time = "t_ns";
  std::string time_unit = "ns";  ///< "ns" or "s"
  std::vector<std::string> values = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};
};

/// Throws io::FormatError (file:line:column) or io::FileError as the readers do; for CSV poses a
/// quaternion beyond `options.quaternion_norm_tolerance` is a FormatError naming the row's time.
std::vector<PoseSample> read_poses(const std::string& path, PoseFormat format, const PoseCsvColumns& columns,
                                   const io::ReadOptions& options, io::ReadReport& report);

std::vector<ImuSample> read_imu(const std::string& path, const io::ReadOptions& options, io::ReadReport& report);

}  // namespace liespline::cli
