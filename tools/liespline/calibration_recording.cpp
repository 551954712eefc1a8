#include "calibration_recording.hpp"

#include <ostream>
#include <utility>
#include <system_error>

#include <nlohmann/json.hpp>

#include "liespline/io/corner_observations.hpp"
#include "liespline/io/euroc.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/io/kalibr_target.hpp"
#include "liespline/io/spline_io.hpp"
#include "json_values.hpp"
#include "number_checks.hpp"
#include "output_set.hpp"
#include "usage_error.hpp"

namespace liespline::cli {
namespace {

nlohmann::json truth_json(const CalibrationRecording& recording, const std::string& trajectory_file) {
  const auto& simulated = recording.simulated;
  nlohmann::json cameras = nlohmann::json::array();
  for (std::size_t c = 0; c < simulated.cameras.size(); ++c) {
    const simulation::SimulatedCamera& camera = simulated.cameras[c];
    cameras.push_back({{"camera", "cam" + std::to_string(c)},
                       {"T_c_i", matrix_json<nlohmann::json>(camera.T_c_i.matrix())},
                       {"timeshift_cam_imu_ns", camera.time_offset_ns},
                       {"line_delay_s", camera.line_delay_s}});
  }
  const simulation::ImuBiasSample& first = simulated.imu.biases.front();
  const simulation::ImuBiasSample& last = simulated.imu.biases.back();
  return {{"format", "liespline-calibration-truth/1"},
          {"gravity_w", vector_json<nlohmann::json>(simulated.gravity)},
          {"biases",
           {{"first", {{"t_ns", first.t_ns}, {"gyroscope", vector_json<nlohmann::json>(first.gyroscope)},
                       {"accelerometer", vector_json<nlohmann::json>(first.accelerometer)}}},
            {"last", {{"t_ns", last.t_ns}, {"gyroscope", vector_json<nlohmann::json>(last.gyroscope)},
                      {"accelerometer", vector_json<nlohmann::json>(last.accelerometer)}}}}},
          {"cameras", cameras},
          {"imu_trajectory", trajectory_file},
          {"camera_rate_hz", recording.options.camera_rate_hz},
          {"imu_rate_hz", recording.options.imu.rate_hz},
          {"pixel_sigma_px", recording.options.pixel_sigma_px},
          {"seed", recording.options.seed},
          {"frames", simulated.frames.size()},
          {"exposures", simulated.exposure_times_ns.size()}};
}

}  // namespace

void check_recording_duration(double duration_s, const std::string& option, const std::string& mode) {
  const double margin_s = ns_to_seconds(simulation::CalibrationSimulationOptions{}.frame_margin_ns);
  if (duration_s < 2.0 * margin_s) {
    throw_usage_error(option + ": " + shortest(duration_s) + " is invalid with " + mode + "; it must be at least " +
                      shortest(2.0 * margin_s) + " s (no exposures in the first and last " + shortest(margin_s) +
                      " s)");
  }
}

std::vector<simulation::SimulatedCamera> recording_cameras(const io::KalibrCamchain& chain,
                                                           const std::string& source) {
  const std::vector<simulation::SimulatedCamera> rig = simulation::tum_vi_like_rig();
  std::vector<simulation::SimulatedCamera> cameras;
  for (std::size_t c = 0; c < chain.cameras.size(); ++c) {
    const io::KalibrCamera& in = chain.cameras[c];
    if (!in.T_cam_imu && c >= rig.size()) {
      throw InvalidArgument(source + ": cam" + std::to_string(c) +
                            " has no T_cam_imu; the default rig gives one for cam0 and cam1 only, so a later "
                            "camera needs its T_cam_imu in the file");
    }
    simulation::SimulatedCamera camera;
    camera.intrinsics = in.intrinsics;
    camera.T_c_i = in.T_cam_imu ? in.T_cam_imu->pose : rig[c].T_c_i;
    camera.time_offset_ns = in.timeshift_cam_imu_ns ? *in.timeshift_cam_imu_ns
                                                    : (c < rig.size() ? rig[c].time_offset_ns : TimeNs(0));
    cameras.push_back(camera);
  }
  return cameras;
}

calibration::CalibrationTarget recording_target(const std::optional<std::string>& target_path) {
  if (target_path) return io::read_kalibr_target(std::filesystem::path(*target_path));
  return simulation::CalibrationSimulationOptions{}.target;
}

CalibrationRecording simulate_calibration_recording(const CalibrationRecordingSettings& settings,
                                                    const calibration::CalibrationTarget& target) {
  io::KalibrCamchain camchain;
  simulation::CalibrationSimulationOptions options;
  if (settings.camchain_path) {
    const io::KalibrCamchain chain = io::read_kalibr_camchain(std::filesystem::path(*settings.camchain_path));
    options.cameras = recording_cameras(chain, *settings.camchain_path);
    for (const io::KalibrCamera& camera : chain.cameras) {  // intrinsics, topics and overlaps; no extrinsics
      io::KalibrCamera out;
      out.intrinsics = camera.intrinsics;
      out.rostopic = camera.rostopic;
      out.cam_overlaps = camera.cam_overlaps;
      camchain.cameras.push_back(out);
    }
  } else {
    options.cameras = simulation::tum_vi_like_rig();
    for (const simulation::SimulatedCamera& camera : options.cameras) {
      io::KalibrCamera out;
      out.intrinsics = camera.intrinsics;
      camchain.cameras.push_back(out);
    }
  }
  for (simulation::SimulatedCamera& camera : options.cameras) camera.line_delay_s = settings.line_delay_s;
  options.camera_rate_hz = settings.camera_rate_hz;
  options.target = target;
  options.motion.board_centre_w = target.centre();
  options.motion.duration_s = settings.duration_s;
  options.motion.t0_ns = settings.start_ns;
  options.motion.seed = settings.seed;
  options.imu.rate_hz = settings.imu_rate_hz;
  options.imu.noise = {settings.imu_noise.gyroscope_noise_density, settings.imu_noise.gyroscope_random_walk,
                       settings.imu_noise.accelerometer_noise_density, settings.imu_noise.accelerometer_random_walk};
  options.imu.initial_gyroscope_bias = settings.initial_gyroscope_bias;
  options.imu.initial_accelerometer_bias = settings.initial_accelerometer_bias;
  options.imu.seed = settings.seed;
  options.pixel_sigma_px = settings.pixel_sigma_px;
  options.seed = settings.seed;
  io::ImuNoise imu_noise = settings.imu_noise;
  imu_noise.rate_hz = settings.imu_rate_hz;
  imu_noise.T_BS.reset();  // the IMU frame is the trajectory's body frame
  auto simulated = simulation::simulate_calibration<4>(options);
  return {std::move(camchain), std::move(options), imu_noise, std::move(simulated)};
}

std::vector<std::filesystem::path> CalibrationRecordingFiles::all() const {
  return {corners, imu, imu_noise, camchain, target, truth_camchain, truth, trajectory};
}

CalibrationRecordingFiles calibration_recording_files(const std::filesystem::path& directory,
                                                      calibration::TargetType target_type) {
  return {directory / "corners.csv",
          directory / "imu0.csv",
          directory / "imu.yaml",
          directory / "camchain.yaml",
          directory / (target_type == calibration::TargetType::kAprilGrid ? "aprilgrid.yaml" : "checkerboard.yaml"),
          directory / "truth-camchain-imucam.yaml",
          directory / "truth.json",
          directory / "truth-trajectory.json"};
}

std::vector<OutputPath> calibration_recording_output_paths(const std::string& option,
                                                           const std::filesystem::path& directory,
                                                           calibration::TargetType target_type) {
  std::vector<OutputPath> outputs = {{option, directory, OutputPath::Kind::kDirectory}};
  for (const auto& file : calibration_recording_files(directory, target_type).all()) {
    outputs.push_back({option, file, OutputPath::Kind::kFileInNewDirectories});
  }
  return outputs;
}

CalibrationRecordingFiles write_calibration_recording(const CalibrationRecording& recording,
                                                      const std::filesystem::path& directory) {
  const CalibrationRecordingFiles files = calibration_recording_files(directory, recording.options.target.type());
  create_output_directory(directory);
  const auto& simulated = recording.simulated;
  OutputSet outputs;  // all of the files or none
  io::write_corner_observations(outputs.add(files.corners), simulated.frames);
  io::write_euroc_imu(outputs.add(files.imu), simulated.imu.measurements);
  io::write_kalibr_imu_noise(outputs.add(files.imu_noise), recording.imu_noise);
  io::write_kalibr_camchain(outputs.add(files.camchain), recording.camchain);
  io::write_kalibr_target(outputs.add(files.target), recording.options.target);
  io::write_kalibr_camchain_imucam(outputs.add(files.truth_camchain), recording.camchain,
                                   simulated.camera_imu_calibrations());
  outputs.add(files.truth) << truth_json(recording, files.trajectory.filename().string()).dump(2) << "\n";
  outputs.add(files.trajectory) << io::format_spline_description(io::describe_spline(simulated.trajectory));
  outputs.commit();
  return files;
}

}  // namespace liespline::cli
