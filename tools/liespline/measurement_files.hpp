#pragma once
// Reading the measurements `fit` takes: poses (TUM, EuRoC ground truth or mocap0, a named-column
// CSV), the IMU (EuRoC CSV or a named-column CSV) and its noise model (a sensor.yaml / imu.yaml,
// command-line values, or both), with the reader options of the command line and what each
// reader reported, for the fit report.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "liespline/io/csv_imu.hpp"
#include "liespline/io/csv_poses.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/read_options.hpp"
#include "liespline/measurements/samples.hpp"

namespace liespline::cli {

enum class PoseFormat { kTum, kEuroc, kCsv };
enum class ImuFormat { kEuroc, kCsv };

/// The reader and IMU-noise options of `fit` (registered by add_measurement_file_options).
struct MeasurementFileOptions {
  io::NonFinitePolicy non_finite = io::NonFinitePolicy::kError;
  ImuFormat imu_format = ImuFormat::kEuroc;
  io::ImuCsvColumns imu_csv;
  std::optional<std::string> imu_noise_path;
  /// Each replaces the file's value (or, without --imu-noise, all five are needed).
  std::optional<double> gyroscope_noise_density, gyroscope_random_walk, accelerometer_noise_density,
      accelerometer_random_walk, imu_rate_hz;

  bool any_noise_value() const;
};

/// The option that gives ImuNoise member `member` ("gyroscope_noise_density"), for messages; none
/// for a member without one.
std::optional<std::string> imu_noise_option_name(const std::string& member);

/// --non-finite (described by `non_finite_help`), --imu-format and --imu-csv-*: how read_imu reads.
void add_imu_reader_options(CLI::App* app, MeasurementFileOptions& options, const std::string& non_finite_help);

/// add_imu_reader_options, then --imu-noise and the five noise values.
void add_measurement_file_options(CLI::App* fit, MeasurementFileOptions& options);

/// Usage errors (exit 2): options that need --imu without it, --imu without a complete noise
/// model, --imu-csv-* without --imu-format csv.
void check_measurement_file_options(const MeasurementFileOptions& options, bool have_imu);

/// Throws io::FormatError (file:line:column) or io::FileError as the readers do (`columns` is
/// used for PoseFormat::kCsv only).
std::vector<PoseSample> read_poses(const std::string& path, PoseFormat format, const io::PoseCsvColumns& columns,
                                   const io::ReadOptions& options, io::ReadReport& report);

std::vector<ImuSample> read_imu(const std::string& path, const MeasurementFileOptions& files,
                                const io::ReadOptions& options, io::ReadReport& report);

/// The noise model: --imu-noise's file with each given value replacing its own, or the values alone.
io::ImuNoise read_imu_noise(const MeasurementFileOptions& files);

/// "--imu-noise FILE" and/or the noise values given, for the text report.
std::string imu_noise_source(const MeasurementFileOptions& files);

}  // namespace liespline::cli
