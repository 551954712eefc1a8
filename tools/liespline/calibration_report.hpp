#pragma once
// The calibration's report (calibrate --report-json, demo --calibration --json) and its figures
// (calibrate --plot, demo --calibration --plot: tools/plots/liespline_calibration_plots.py), one
// writer for both commands.

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "liespline/optimisation/camera_imu_calibration.hpp"
#include "output_paths.hpp"

namespace liespline::cli {

/// The result as JSON, keyed by CameraImuCalibrationResult's field names; transforms as
/// translation, quaternion (x, y, z, w) and 4x4 matrix.
nlohmann::ordered_json calibration_result_json(const CameraImuCalibrationResult& result);

/// The options the calibration ran with, keyed by CameraImuCalibrationOptions' field names.
nlohmann::ordered_json calibration_options_json(const CameraImuCalibrationOptions& options);

/// `option` DIR and the files write_calibration_plots puts into it, for check_output_paths.
std::vector<OutputPath> calibration_plot_output_paths(const std::string& option, const std::filesystem::path& directory);

/// Writes calibration_corners.csv (every corner's error: the result must keep_corner_errors) and
/// calibration_report.json (`report`, whose "result" is calibration_result_json(result), with
/// each camera's resolution and pixel sigma added for the figures) into `directory` (created),
/// then draws the figures. Throws what run_plot_script throws when the figures fail.
void write_calibration_plots(const std::filesystem::path& directory, nlohmann::ordered_json report,
                             const CameraImuCalibrationResult& result, double pixel_sigma_px);

}  // namespace liespline::cli
