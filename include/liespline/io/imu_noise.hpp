#pragma once
// The IMU noise model of a EuRoC / Kalibr sensor.yaml (continuous-time densities, as Kalibr and
// EuRoC define them) and the sensor's extrinsics T_BS.
//
// Read with yaml-cpp. Accepted: EuRoC's sensor.yaml (an OpenCV "%YAML:1.0" first line, which is
// not a YAML directive, is skipped; T_BS as "rows: 4, cols: 4, data: [16 values]", an OpenCV tag
// "!!opencv-matrix" allowed) and Kalibr's imu.yaml (update_rate, no T_BS). Keys:
//
//   gyroscope_noise_density, gyroscope_random_walk, accelerometer_noise_density,
//   accelerometer_random_walk   (all required, finite, > 0; Kalibr's and EuRoC's units)
//   rate_hz (EuRoC) or update_rate (Kalibr)   (required, > 0)
//   T_BS   (optional, sensor to body)
//
// Unknown keys (sensor_type, comment, rostopic, ...) are ignored; a key repeated in any mapping is
// an error at its second occurrence (YAML would silently keep one of them).

#include <filesystem>
#include <istream>
#include <optional>
#include <ostream>
#include <string>

#include <Eigen/Core>

#include "liespline/measurements/imu_noise.hpp"

namespace liespline::io {

// The noise struct is a core type, shared with the residual weights and the fitter.
using liespline::ImuNoise;

/// Throws TextFormatError (source:line:column, the text, what was expected) for invalid YAML,
/// duplicate keys, a missing noise key or rate, a value that is not a finite
/// positive number, or a T_BS that is not 4×4 with 16 finite values, bottom row (0, 0, 0, 1) and
/// an orthonormal rotation block (1e-6). FileError if the file cannot be read.
ImuNoise read_imu_noise(std::istream& in, const std::string& source);
ImuNoise read_imu_noise(const std::filesystem::path& path);

/// Writes the EuRoC layout ("%YAML:1.0" first, T_BS block if present, then rate_hz and the four
/// densities) with 17 significant digits, so read_imu_noise(write_imu_noise(n)) == n. Throws
/// InvalidArgument for a value read_imu_noise would reject; FileError if the file cannot be written.
void write_imu_noise(std::ostream& out, const ImuNoise& noise);
void write_imu_noise(const std::filesystem::path& path, const ImuNoise& noise);

/// Writes Kalibr's imu.yaml layout (the four densities, `rostopic: /imu0`, `update_rate`; T_BS is
/// not part of it) with the shortest round-trip numbers, which read_imu_noise reads back. Throws
/// InvalidArgument for a value read_imu_noise would reject.
void write_kalibr_imu_noise(std::ostream& out, const ImuNoise& noise);

}  // namespace liespline::io
