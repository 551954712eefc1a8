#pragma once
// What `simulate` and `demo` share: a ground-truth pose trajectory (a built-in motion or a spline
// file), the IMU and pose measurements simulated from it, and writing them in dataset formats.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liespline/measurements/samples.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/trajectory_samples.hpp"
#include "liespline/io/spline_description.hpp"
#include "liespline/simulation/imu_simulator.hpp"
#include "liespline/simulation/pose_simulator.hpp"
#include "liespline/simulation/reference_trajectories.hpp"
#include "output_paths.hpp"

namespace liespline::cli {

/// The built-in sensor model: the EuRoC ADIS16448 noise (its sensor.yaml) at 200 Hz, T_BS = identity.
io::ImuNoise default_imu_noise();

struct ScenarioSettings {
  // Ground truth: a spline file (SE3 or R3xSO3), or a built-in motion.
  std::optional<std::string> spline_path;
  simulation::ReferenceTrajectoryOptions reference;
  // Sensors.
  io::ImuNoise imu_noise = default_imu_noise();
  double imu_rate_hz = 200.0;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  Eigen::Vector3d initial_gyroscope_bias{-0.0022, 0.0207, 0.0758};   // ~EuRoC V1_02's ADIS16448
  Eigen::Vector3d initial_accelerometer_bias{-0.014, 0.104, 0.093};
  simulation::PoseSimulationOptions poses;
  std::uint64_t seed = 1;  ///< noise streams (and the built-in motion's phases)
};

struct Scenario {
  io::SplineDescription truth;                 ///< SE3 or R3xSO3
  io::ImuNoise imu_noise;                      ///< with rate_hz = the simulated rate
  Eigen::Vector3d gravity;
  simulation::SimulatedImu imu;                ///< measurements, ideal readings, true biases
  std::vector<PoseSample> poses;               ///< noisy pose measurements
  std::vector<PoseSample> true_poses;          ///< the truth at the same times
  std::vector<io::EurocGroundTruthSample> imu_truth;  ///< pose, world velocity, biases at the IMU times
};

/// Throws InvalidArgument / io errors for bad settings or an unusable spline file.
Scenario simulate_scenario(const ScenarioSettings& settings);

/// The files `simulate` writes under `directory` (created if needed), EuRoC-like:
struct ScenarioFiles {
  std::filesystem::path imu;           ///< imu0/data.csv                            EuRoC IMU
  std::filesystem::path imu_noise;     ///< imu0/sensor.yaml                         EuRoC sensor.yaml
  std::filesystem::path poses;         ///< poses_tum.txt                            TUM, noisy
  std::filesystem::path ground_truth;  ///< state_groundtruth_estimate0/data.csv     EuRoC GT: pose, velocity, biases at the IMU times
  std::filesystem::path spline;        ///< ground_truth.json                        the truth spline
};
ScenarioFiles scenario_files(const std::filesystem::path& directory);
/// The directory and its files, for check_output_paths before the simulation runs.
std::vector<OutputPath> scenario_output_paths(const std::string& option, const std::filesystem::path& directory);
/// Writes all of the files or none (OutputSet).
ScenarioFiles write_scenario(const Scenario& scenario, const std::filesystem::path& directory);

}  // namespace liespline::cli
