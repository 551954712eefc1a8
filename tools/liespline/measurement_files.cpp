#include "measurement_files.hpp"

#include "liespline/io/euroc.hpp"
#include "liespline/io/tum.hpp"

namespace liespline::cli {
namespace {

template <class Result>
auto take(Result&& result, io::ReadReport& report) {
  report = result.report;
  return std::move(result.samples);
}

}  // namespace

std::vector<PoseSample> read_poses(const std::string& path, PoseFormat format, const io::PoseCsvColumns& columns,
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
      return take(io::read_csv_poses(std::filesystem::path(path), columns, options), report);
  }
  return {};
}

std::vector<ImuSample> read_imu(const std::string& path, const io::ReadOptions& options, io::ReadReport& report) {
  return take(io::read_euroc_imu(std::filesystem::path(path), options), report);
}

}  // namespace liespline::cli
