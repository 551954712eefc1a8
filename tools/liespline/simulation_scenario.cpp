#include "simulation_scenario.hpp"

#include <memory>
#include <string>
#include <system_error>
#include <variant>

#include "liespline/io/euroc.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/io/spline_io.hpp"
#include "liespline/io/tum.hpp"
#include "loaded_spline.hpp"
#include "output_set.hpp"

namespace liespline::cli {
namespace {

simulation::ImuNoiseDensities densities(const io::ImuNoise& noise) {
  return {noise.gyroscope_noise_density, noise.gyroscope_random_walk, noise.accelerometer_noise_density,
          noise.accelerometer_random_walk};
}

template <class PoseSpline>
Scenario simulate_from(const PoseSpline& truth, const ScenarioSettings& settings) {
  Scenario scenario;
  scenario.truth = io::describe_spline(truth);
  scenario.imu_noise = settings.imu_noise;
  scenario.imu_noise.rate_hz = settings.imu_rate_hz;
  scenario.gravity = settings.gravity;
  simulation::ImuSimulationOptions imu;
  imu.rate_hz = settings.imu_rate_hz;
  imu.noise = densities(settings.imu_noise);
  imu.gravity = settings.gravity;
  imu.initial_gyroscope_bias = settings.initial_gyroscope_bias;
  imu.initial_accelerometer_bias = settings.initial_accelerometer_bias;
  if (settings.imu_noise.T_BS) imu.imu_to_body = SO3d::from_matrix(settings.imu_noise.T_BS->topLeftCorner<3, 3>());
  imu.seed = settings.seed;
  scenario.imu = simulation::simulate_imu(truth, imu);
  simulation::PoseSimulationOptions poses = settings.poses;
  poses.seed = settings.seed;
  scenario.poses = simulation::simulate_poses(truth, poses);
  scenario.true_poses.reserve(scenario.poses.size());
  for (const PoseSample& p : scenario.poses) {
    const PoseKinematics<double> k = pose_kinematics<kValue>(truth, p.t_ns);
    scenario.true_poses.push_back({p.t_ns, k.rotation, k.position});
  }
  scenario.imu_truth.reserve(scenario.imu.biases.size());
  for (const simulation::ImuBiasSample& b : scenario.imu.biases) {
    const PoseKinematics<double> k = pose_kinematics<kVelocity>(truth, b.t_ns);
    scenario.imu_truth.push_back({b.t_ns, k.rotation, k.position, k.world_linear_velocity, b.gyroscope, b.accelerometer});
  }
  return scenario;
}

}  // namespace

io::ImuNoise default_imu_noise() {
  io::ImuNoise noise;
  noise.gyroscope_noise_density = simulation::kAdis16448Noise.gyroscope_noise_density;
  noise.gyroscope_random_walk = simulation::kAdis16448Noise.gyroscope_random_walk;
  noise.accelerometer_noise_density = simulation::kAdis16448Noise.accelerometer_noise_density;
  noise.accelerometer_random_walk = simulation::kAdis16448Noise.accelerometer_random_walk;
  noise.rate_hz = simulation::kAdis16448RateHz;
  noise.T_BS = Eigen::Matrix4d::Identity();
  return noise;
}

Scenario simulate_scenario(const ScenarioSettings& settings) {
  if (!settings.spline_path) {
    simulation::ReferenceTrajectoryOptions reference = settings.reference;
    reference.seed = settings.seed;
    return simulate_from(simulation::reference_trajectory<4>(reference), settings);
  }
  const std::unique_ptr<const LoadedSpline> spline = load_spline(io::read_spline_description(*settings.spline_path));
  if (!spline->shape().is_pose_spline) {
    throw InvalidArgument(*settings.spline_path + ": simulating an IMU needs a pose spline (group SE3 or R3xSO3); "
                          "this one is " + std::string(io::group_name(spline->shape().group)));
  }
  return std::visit([&](const auto& truth) { return simulate_from(truth, settings); }, spline->pose_spline());
}

ScenarioFiles scenario_files(const std::filesystem::path& directory) {
  return {directory / "imu0" / "data.csv", directory / "imu0" / "sensor.yaml", directory / "poses_tum.txt",
          directory / "state_groundtruth_estimate0" / "data.csv", directory / "ground_truth.json"};
}

std::vector<OutputPath> scenario_output_paths(const std::string& option, const std::filesystem::path& directory) {
  const ScenarioFiles files = scenario_files(directory);
  std::vector<OutputPath> outputs = {{option, directory, OutputPath::Kind::kDirectory}};
  for (const auto& file : {files.imu, files.imu_noise, files.poses, files.ground_truth, files.spline}) {
    outputs.push_back({option, file, OutputPath::Kind::kFileInNewDirectories});
  }
  return outputs;
}

ScenarioFiles write_scenario(const Scenario& scenario, const std::filesystem::path& directory) {
  const ScenarioFiles files = scenario_files(directory);
  for (const auto& dir : {directory, files.imu.parent_path(), files.ground_truth.parent_path()}) {
    create_output_directory(dir);
  }
  OutputSet outputs;  // all five files or none
  io::write_euroc_imu(outputs.add(files.imu), scenario.imu.measurements);
  io::write_imu_noise(outputs.add(files.imu_noise), scenario.imu_noise);
  io::write_tum_trajectory(outputs.add(files.poses), scenario.poses);
  io::write_euroc_ground_truth(outputs.add(files.ground_truth), scenario.imu_truth);
  outputs.add(files.spline) << io::format_spline_description(scenario.truth);
  outputs.commit();
  return files;
}

}  // namespace liespline::cli
