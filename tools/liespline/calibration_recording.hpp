#pragma once
// What `simulate --calibration` writes: a camera–IMU calibration recording as a user would record
// one for Kalibr (corners, IMU CSV, imu.yaml, camchain.yaml, target yaml) and its truth
// (camchain-imucam with the true extrinsics and time shifts, truth.json, the IMU trajectory).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liespline/io/imu_noise.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/simulation/calibration_simulator.hpp"
#include "output_paths.hpp"

namespace liespline::cli {

struct CalibrationRecordingSettings {
  std::optional<std::string> camchain_path;  ///< --cams; none: tum_vi_like_rig()
  double duration_s = 60.0;
  TimeNs start_ns = 1'700'000'000'000'000'000;
  double camera_rate_hz = 20.0;
  double pixel_sigma_px = 0.5;
  /// Every camera's line delay δ [s/row] (0: global shutter): the simulator sees each corner at
  /// its row's time, and --render draws rolling-shutter images with it.
  double line_delay_s = 0.0;
  io::ImuNoise imu_noise;      ///< densities; rate_hz is replaced by imu_rate_hz
  double imu_rate_hz = 200.0;
  Eigen::Vector3d initial_gyroscope_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_accelerometer_bias = Eigen::Vector3d::Zero();
  std::uint64_t seed = 1;  ///< pixel noise, IMU noise and the motion's phases
};

/// The input chain (intrinsics only, as a user gives `calibrate`), the simulator's options built
/// from it and the settings, and the simulated recording.
struct CalibrationRecording {
  io::KalibrCamchain camchain;  ///< intrinsics, rostopic and cam_overlaps; no extrinsics
  simulation::CalibrationSimulationOptions options;
  io::ImuNoise imu_noise;       ///< with rate_hz = the simulated rate
  simulation::SimulatedCalibration<SplitSpline<4>> simulated;
};

/// A usage error (exit status 2) naming `option` when `duration_s` leaves no exposures: "--duration:
/// 0.1 is invalid with <mode>; it must be at least 0.2 s (no exposures in the first and last 0.1 s)".
void check_recording_duration(double duration_s, const std::string& option, const std::string& mode);

/// The cameras of the recording: each camera's intrinsics from the chain; T_cam_imu and
/// timeshift_cam_imu from the chain where given, else those of tum_vi_like_rig()'s camera of the
/// same index (cameras 0 and 1); a later camera needs its T_cam_imu in the file (InvalidArgument
/// otherwise), and its timeshift defaults to 0.
std::vector<simulation::SimulatedCamera> recording_cameras(const io::KalibrCamchain& chain,
                                                           const std::string& source);

/// The target of --target, or the simulator's default AprilGrid (io errors for a bad file).
calibration::CalibrationTarget recording_target(const std::optional<std::string>& target_path);

/// Reads --cams and simulates with `target`. Throws io errors (unreadable or invalid yaml) and
/// InvalidArgument (what the simulator refuses).
CalibrationRecording simulate_calibration_recording(const CalibrationRecordingSettings& settings,
                                                    const calibration::CalibrationTarget& target);

/// The files written into the output directory.
struct CalibrationRecordingFiles {
  std::filesystem::path corners;          ///< corners.csv
  std::filesystem::path imu;              ///< imu0.csv                    EuRoC IMU CSV
  std::filesystem::path imu_noise;        ///< imu.yaml                    Kalibr IMU yaml
  std::filesystem::path camchain;         ///< camchain.yaml               intrinsics only
  std::filesystem::path target;           ///< aprilgrid.yaml (checkerboard.yaml for one)  Kalibr target yaml
  std::filesystem::path truth_camchain;   ///< truth-camchain-imucam.yaml  true T_cam_imu, timeshift, T_cn_cnm1
  std::filesystem::path truth;            ///< truth.json
  std::filesystem::path trajectory;       ///< truth-trajectory.json       T_w_i, liespline-spline/1
  std::vector<std::filesystem::path> all() const;
};
CalibrationRecordingFiles calibration_recording_files(const std::filesystem::path& directory,
                                                      calibration::TargetType target_type);
/// The directory and its files, for check_output_paths before the simulation runs.
std::vector<OutputPath> calibration_recording_output_paths(const std::string& option,
                                                           const std::filesystem::path& directory,
                                                           calibration::TargetType target_type);

/// Writes all of the files or none (OutputSet); creates the directory if needed.
CalibrationRecordingFiles write_calibration_recording(const CalibrationRecording& recording,
                                                      const std::filesystem::path& directory);

}  // namespace liespline::cli
