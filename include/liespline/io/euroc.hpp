#pragma once
// EuRoC MAV CSV files (ASL format): comma-separated, one '#' header line, timestamps in integer
// nanoseconds.
//
//   state_groundtruth_estimate0/data.csv: #timestamp [ns], p_RS_R_x,y,z [m], q_RS_w,x,y,z [],
//       v_RS_R_x,y,z [m s^-1], b_w_RS_S_x,y,z [rad s^-1], b_a_RS_S_x,y,z [m s^-2]
//   mocap0/data.csv (EuRoC Vicon, TUM-VI): #timestamp [ns], p_RS_R_x,y,z [m], q_RS_w,x,y,z []
//   imu0/data.csv: #timestamp [ns], w_RS_S_x,y,z [rad s^-1], a_RS_S_x,y,z [m s^-2]
//
// The quaternion is w first in the file and x, y, z, w in memory (SO3d). The header is optional
// on reading but, when present, must have the format's column count (so an IMU file passed as
// ground truth is named as such). Writers print the EuRoC header, integer ns and 17 significant
// digits, so read(write(samples)) is exact.

#include <filesystem>
#include <istream>
#include <ostream>
#include <span>
#include <string>

#include "liespline/io/read_options.hpp"
#include "liespline/io/trajectory_samples.hpp"

namespace liespline::io {

/// Errors as for read_tum_trajectory: TextFormatError with source:line:column for malformed or
/// non-finite numbers, a wrong column count, times not strictly increasing (both lines named;
/// equal times follow options.duplicates), a quaternion beyond the norm tolerance, no rows.
ReadResult<EurocGroundTruthSample> read_euroc_ground_truth(std::istream& in, const std::string& source,
                                                           const ReadOptions& options = {});
ReadResult<EurocGroundTruthSample> read_euroc_ground_truth(const std::filesystem::path& path,
                                                           const ReadOptions& options = {});

/// The poses of either EuRoC pose layout, told apart by the column count of the header (or,
/// without a header, of the first row): 8 is mocap0/data.csv, 17 the ground truth (its velocity
/// and biases are not read). Another count is an error naming both layouts; otherwise the errors
/// of read_euroc_ground_truth.
ReadResult<PoseSample> read_euroc_poses(std::istream& in, const std::string& source, const ReadOptions& options = {});
ReadResult<PoseSample> read_euroc_poses(const std::filesystem::path& path, const ReadOptions& options = {});

/// NonFinitePolicy::kSkipRow skips (and reports) rows with "nan"/"inf" in every EuRoC reader.
ReadResult<ImuSample> read_euroc_imu(std::istream& in, const std::string& source, const ReadOptions& options = {});
ReadResult<ImuSample> read_euroc_imu(const std::filesystem::path& path, const ReadOptions& options = {});

/// InvalidArgument (naming the sample) for times not strictly increasing or non-finite values;
/// FileError if the file cannot be written (no partial file is left).
void write_euroc_ground_truth(std::ostream& out, std::span<const EurocGroundTruthSample> samples);
void write_euroc_ground_truth(const std::filesystem::path& path, std::span<const EurocGroundTruthSample> samples);

void write_euroc_imu(std::ostream& out, std::span<const ImuSample> samples);
void write_euroc_imu(const std::filesystem::path& path, std::span<const ImuSample> samples);

}  // namespace liespline::io
