#include "measurement_files.hpp"

#include <cmath>

#include "liespline/io/csv_columns.hpp"
#include "liespline/io/euroc.hpp"
#include "liespline/io/text_parsing.hpp"
#include "liespline/io/tum.hpp"

namespace liespline::cli {
namespace {

template <class Result>
auto take(Result&& result, io::ReadReport& report) {
  report = result.report;
  return std::move(result.samples);
}

std::vector<PoseSample> read_csv_poses(const std::string& path, const PoseCsvColumns& columns,
                                       const io::ReadOptions& options, io::ReadReport& report) {
  if (columns.values.size() != 7) {
    throw InvalidArgument("--csv-columns needs 7 names (tx,ty,tz,qx,qy,qz,qw order), got " +
                          std::to_string(columns.values.size()));
  }
  io::CsvColumnSelection selection;
  selection.time_column = columns.time;
  selection.time_unit = columns.time_unit == "s" ? io::TimeUnit::kSeconds : io::TimeUnit::kNanoseconds;
  selection.value_columns = columns.values;
  io::CsvTimeSeries series = io::read_csv_columns(std::filesystem::path(path), selection, options);
  report = series.report;
  std::vector<PoseSample> poses;
  poses.reserve(series.t_ns.size());
  for (std::size_t i = 0; i < series.t_ns.size(); ++i) {
    const Eigen::Vector4d q = series.values.row(static_cast<Eigen::Index>(i)).segment<4>(3).transpose();
    const double deviation = std::abs(q.norm() - 1.0);
    if (!(deviation <= options.quaternion_norm_tolerance)) {
      throw io::FormatError(path + ": pose at t = " + io::format_time(series.t_ns[i], selection.time_unit) + " " +
                            std::string(io::time_unit_name(selection.time_unit)) + " (data row " +
                            std::to_string(i + 1) + "): quaternion (" + columns.values[3] + ", " + columns.values[4] +
                            ", " + columns.values[5] + ", " + columns.values[6] + ") has norm " +
                            io::format_double(q.norm()) + "; expected |norm - 1| <= " +
                            io::format_double(options.quaternion_norm_tolerance));
    }
    report.max_quaternion_norm_error = std::max(report.max_quaternion_norm_error, deviation);
    // The TUM and EuRoC readers' rule: within the group's tolerance from_parameters keeps the
    // file's quaternion bit for bit, so equal values in any format give bit-identical fits.
    poses.push_back({series.t_ns[i], SO3d::from_parameters(deviation <= SO3d::kUnitNormTolerance ? q : Eigen::Vector4d(q / q.norm())),
                     series.values.row(static_cast<Eigen::Index>(i)).head<3>().transpose()});
  }
  return poses;
}

}  // namespace

std::vector<PoseSample> read_poses(const std::string& path, PoseFormat format, const PoseCsvColumns& columns,
                                   const io::ReadOptions& options, io::ReadReport& report) {
  switch (format) {
    case PoseFormat::kTum:
      return take(io::read_tum_trajectory(std::filesystem::path(path), options), report);
    case PoseFormat::kEuroc: {
      std::vector<PoseSample> poses;
      for (const io::EurocGroundTruthSample& s :
           take(io::read_euroc_ground_truth(std::filesystem::path(path), options), report)) {
        poses.push_back(s.pose());
      }
      return poses;
    }
    case PoseFormat::kCsv:
      return read_csv_poses(path, columns, options, report);
  }
  return {};
}

std::vector<ImuSample> read_imu(const std::string& path, const io::ReadOptions& options, io::ReadReport& report) {
  return take(io::read_euroc_imu(std::filesystem::path(path), options), report);
}

}  // namespace liespline::cli
