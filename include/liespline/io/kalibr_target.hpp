#pragma once
// Kalibr's calibration-target yaml (aprilgrid.yaml, checkerboard.yaml):
//
//   target_type: 'aprilgrid'          target_type: 'checkerboard'
//   tagCols: 6                        targetCols: 6            # inner corners along x
//   tagRows: 6                        targetRows: 7            # inner corners along y
//   tagSize: 0.088        # [m]       rowSpacingMeters: 0.06   # [m], along y
//   tagSpacing: 0.3       # gap/size  colSpacingMeters: 0.06   # [m], along x
//
// Read with yaml-cpp (kept private to the io library). Every key of the chosen target_type is
// required; counts are integers in [1, 10000] (AprilGrid) or [2, 10000] (checkerboard), sizes
// finite > 0, tagSpacing finite >= 0. A key of the other target type (tagSize in a checkerboard
// file) is an error, as it means the target_type is wrong; other keys are ignored, as in
// Kalibr. A key repeated in any mapping is an error at its second occurrence.

#include <filesystem>
#include <istream>
#include <ostream>
#include <string>

#include "liespline/calibration/calibration_target.hpp"

namespace liespline::io {

/// Throws TextFormatError (source:line:column, naming the key and its valid values) for invalid
/// YAML, a duplicate key, a missing target_type or key, an unknown target_type (listing the valid
/// ones), a value that is not a number (an integer for the counts) or outside its range;
/// FileError if the file cannot be read.
calibration::CalibrationTarget read_kalibr_target(std::istream& in, const std::string& source);
calibration::CalibrationTarget read_kalibr_target(const std::filesystem::path& path);

/// Writes the yaml above with 17 significant digits, so read_kalibr_target(write(t)) == t.
void write_kalibr_target(std::ostream& out, const calibration::CalibrationTarget& target);
/// The file version, written to a temporary and renamed (FileError on failure).
void write_kalibr_target(const std::filesystem::path& path, const calibration::CalibrationTarget& target);

}  // namespace liespline::io
