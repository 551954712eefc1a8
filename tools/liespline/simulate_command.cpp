// `liespline simulate`: IMU and pose measurements of a ground-truth trajectory (a spline file or a
// built-in motion), written in dataset formats, seeded and reproducible; with --calibration a
// camera–IMU calibration recording (calibration_recording.hpp) instead.

#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include "calibration_recording.hpp"
#include "liespline/io/text_parsing.hpp"
#include "number_checks.hpp"
#include "rendered_recording.hpp"
#include "simulation_scenario.hpp"
#include "subcommands.hpp"
#include "usage_error.hpp"
#include "vector_option.hpp"

namespace liespline::cli {
namespace {

// The scenario's defaults are the options' defaults (one source for them); built on first use,
// not at the start of every subcommand.
const ScenarioSettings& scenario_defaults() {
  static const ScenarioSettings defaults;
  return defaults;
}

struct SimulateOptions {
  std::string out_dir;
  std::optional<std::string> spline_path;
  std::string trajectory = "handheld";
  double duration_s = scenario_defaults().reference.duration_s;
  double truth_knot_spacing_s = double(scenario_defaults().reference.knot_spacing_ns) / 1e9;
  std::int64_t start_ns = scenario_defaults().reference.t0_ns;
  std::uint64_t seed = scenario_defaults().seed;
  std::optional<std::string> imu_noise_path;
  std::optional<double> imu_rate_hz;
  std::vector<double> gravity = vector3_default(scenario_defaults().gravity);
  std::vector<double> gyro_bias = vector3_default(scenario_defaults().initial_gyroscope_bias);
  std::vector<double> accel_bias = vector3_default(scenario_defaults().initial_accelerometer_bias);
  double pose_rate_hz = scenario_defaults().poses.rate_hz;
  double position_sigma_m = scenario_defaults().poses.position_sigma_m;
  double rotation_sigma_rad = scenario_defaults().poses.rotation_sigma_rad;
  bool quiet = false;
  // --calibration
  bool calibration = false;
  std::optional<std::string> camchain_path;
  std::optional<std::string> target_path;
  double camera_rate_hz = 20.0;
  double pixel_sigma_px = 0.5;
  double line_delay_s = 0.0;
  bool render = false;
  RenderSettings render_settings;
};

void run_simulate_calibration(const SimulateOptions& options) {
  // The simulator leaves the first and last frame margin of the trajectory without exposures.
  check_recording_duration(options.duration_s, "--duration", "--calibration");
  const calibration::CalibrationTarget target = recording_target(options.target_path);
  check_output_paths(calibration_recording_output_paths("--out-dir", options.out_dir, target.type()));
  if (options.render) {
    if (target.type() != calibration::TargetType::kAprilGrid) {
      throw_usage_error("--render: the renderer draws AprilGrids only; --target is a checkerboard");
    }
    check_rendered_folder(options.out_dir);
  }
  CalibrationRecordingSettings settings;
  settings.camchain_path = options.camchain_path;
  settings.duration_s = options.duration_s;
  settings.start_ns = options.start_ns;
  settings.camera_rate_hz = options.camera_rate_hz;
  settings.pixel_sigma_px = options.pixel_sigma_px;
  settings.line_delay_s = options.line_delay_s;
  settings.imu_noise = options.imu_noise_path ? io::read_imu_noise(*options.imu_noise_path) : default_imu_noise();
  settings.imu_rate_hz = options.imu_rate_hz.value_or(settings.imu_noise.rate_hz);
  settings.initial_gyroscope_bias = vector3_option(options.gyro_bias);
  settings.initial_accelerometer_bias = vector3_option(options.accel_bias);
  settings.seed = options.seed;

  const CalibrationRecording recording = simulate_calibration_recording(settings, target);
  // The images first, staged: the recording's files and its images are written all or none.
  std::optional<StagedImageFolder> images;
  if (options.render) {
    // A progress bar on a terminal: thousands of images take a while.
    images.emplace(render_recording_images(recording, options.out_dir, options.render_settings,
                                           !options.quiet && ::isatty(STDERR_FILENO) == 1));
  }
  const CalibrationRecordingFiles files = write_calibration_recording(recording, options.out_dir);
  if (images) images->commit();
  if (options.quiet) return;
  const auto& simulated = recording.simulated;
  std::size_t corners = 0;
  for (const io::CornerFrame& frame : simulated.frames) corners += frame.corners.size();
  std::cout << "simulated a calibration recording, " << recording.options.cameras.size() << " camera(s), "
            << simulated.exposure_times_ns.size() << " exposures at " << options.camera_rate_hz << " Hz, seed "
            << options.seed << "\n"
            << "  " << files.corners.string() << "  " << simulated.frames.size() << " frames, " << corners
            << " corners (sigma " << options.pixel_sigma_px << " px)\n"
            << "  " << files.imu.string() << "  " << simulated.imu.measurements.size() << " IMU samples at "
            << settings.imu_rate_hz << " Hz (EuRoC imu0 CSV)\n"
            << "  " << files.imu_noise.string() << "  the IMU noise model (Kalibr imu.yaml)\n"
            << "  " << files.camchain.string() << "  the cameras' intrinsics (Kalibr camchain.yaml)\n"
            << "  " << files.target.string() << "  the target (Kalibr target yaml)\n"
            << "  " << files.truth_camchain.string() << "  the true T_cam_imu, timeshift_cam_imu, T_cn_cnm1\n"
            << "  " << files.truth.string() << "  gravity, biases, T_c_i, tau_c and line delay per camera\n"
            << "  " << files.trajectory.string() << "  the true IMU trajectory T_w_i (world = target frame)\n";
  if (images) {
    std::cout << "  " << images->target().string() << "  " << images->images()
              << " rendered images (ASL folders camN/data.csv, camN/data/<t>.png; imu0/data.csv), noise sigma "
              << options.render_settings.noise_sigma << " grey levels, exposure "
              << options.render_settings.exposure_time_s << " s, vignetting " << options.render_settings.vignetting
              << ", line delay " << options.line_delay_s << " s/row\n";
  }
}

void run_simulate(const SimulateOptions& options) {
  if (options.calibration) return run_simulate_calibration(options);
  check_output_paths(scenario_output_paths("--out-dir", options.out_dir));
  ScenarioSettings settings;
  settings.spline_path = options.spline_path;
  settings.reference.motion =
      options.trajectory == "drone" ? simulation::ReferenceMotion::kDrone : simulation::ReferenceMotion::kHandheld;
  settings.reference.duration_s = options.duration_s;
  settings.reference.knot_spacing_ns = seconds_option_to_ns(options.truth_knot_spacing_s, "--truth-knot-spacing");
  settings.reference.t0_ns = options.start_ns;
  if (options.imu_noise_path) settings.imu_noise = io::read_imu_noise(*options.imu_noise_path);
  settings.imu_rate_hz = options.imu_rate_hz.value_or(settings.imu_noise.rate_hz);
  settings.gravity = vector3_option(options.gravity);
  settings.initial_gyroscope_bias = vector3_option(options.gyro_bias);
  settings.initial_accelerometer_bias = vector3_option(options.accel_bias);
  settings.poses.rate_hz = options.pose_rate_hz;
  settings.poses.position_sigma_m = options.position_sigma_m;
  settings.poses.rotation_sigma_rad = options.rotation_sigma_rad;
  settings.seed = options.seed;

  const Scenario scenario = simulate_scenario(settings);
  const ScenarioFiles files = write_scenario(scenario, options.out_dir);
  if (options.quiet) return;
  const auto interval = [](TimeNs a, TimeNs b) {
    return io::format_time(a, io::TimeUnit::kSeconds) + " .. " + io::format_time(b, io::TimeUnit::kSeconds) + " s";
  };
  std::cout << "simulated " << (options.spline_path ? *options.spline_path : options.trajectory + " motion") << ", "
            << interval(scenario.imu.measurements.front().t_ns, scenario.imu.measurements.back().t_ns)
            << ", seed " << options.seed << "\n"
            << "  " << files.imu.string() << "  " << scenario.imu.measurements.size() << " IMU samples at "
            << settings.imu_rate_hz << " Hz (EuRoC imu0 CSV)\n"
            << "  " << files.imu_noise.string() << "  the IMU noise model used (EuRoC sensor.yaml)\n"
            << "  " << files.poses.string() << "  " << scenario.poses.size() << " noisy poses at "
            << options.pose_rate_hz << " Hz (TUM)\n"
            << "  " << files.ground_truth.string() << "  true pose, velocity and biases at the IMU times (EuRoC ground truth CSV)\n"
            << "  " << files.spline.string() << "  the ground-truth spline\n";
}

constexpr const char* kFooter =
    "Model (per IMU sample k, IMU frame = body frame unless sensor.yaml's T_BS rotates it):\n"
    "  gyro_k  = w_body(t_k) + bg_k + n_g,        n_g ~ N(0, (gyroscope_noise_density * sqrt(rate))^2)\n"
    "  accel_k = R(t_k)^T (pddot(t_k) - g) + ba_k + n_a,  n_a ~ N(0, (accelerometer_noise_density * sqrt(rate))^2)\n"
    "  b_{k+1} = b_k + N(0, random_walk^2 * (t_{k+1} - t_k))   (gyroscope_random_walk, accelerometer_random_walk)\n"
    "Poses at --pose-rate: R = R(t) Exp(n_R), n_R ~ N(0, rotation_sigma^2 I) (body frame); p = p(t) + N(0, position_sigma^2 I).\n"
    "Sample times: t_k = t_min + k * round(1e9 / rate) ns up to t_max of the ground truth.\n"
    "The same --seed gives byte-identical files; each noise source has its own random stream.\n"
    "Default IMU: the EuRoC ADIS16448 sensor.yaml (200 Hz, gyro 1.6968e-4 rad/s/sqrt(Hz), random walk\n"
    "1.9393e-5 rad/s^2/sqrt(Hz), accel 2.0e-3 m/s^2/sqrt(Hz), random walk 3.0e-3 m/s^3/sqrt(Hz)).\n"
    "Output files in --out-dir (EuRoC-like layout):\n"
    "  imu0/data.csv                         IMU measurements (EuRoC: ns, gyro [rad/s], accel [m/s^2])\n"
    "  imu0/sensor.yaml                      the noise model used (rate_hz = the simulated rate)\n"
    "  poses_tum.txt                         noisy poses (TUM: s, position [m], quaternion x y z w)\n"
    "  state_groundtruth_estimate0/data.csv  ground truth at the IMU times: pose (quaternion w first),\n"
    "                                        world velocity, gyro and accel biases (EuRoC ground truth)\n"
    "  ground_truth.json                     the ground-truth spline (liespline-spline/1)\n"
    "With --calibration: a camera-IMU calibration recording (the rig waved over the target lying face up;\n"
    "world = target frame, gravity (0, 0, -9.81)); default rig: TUM-VI-like stereo double-sphere 512x512;\n"
    "with --cams its intrinsics, and T_cam_imu / timeshift_cam_imu from the file where given, else the\n"
    "default rig's for cam0 and cam1 (later cameras need T_cam_imu in the file; their timeshift defaults to 0).\n"
    "The IMU frame is the trajectory's: a T_BS in --imu-noise is not used.\n"
    "Output files in --out-dir:\n"
    "  corners.csv                 detected corners (timestamp_ns,camera,corner_id,u,v; camera clock)\n"
    "  imu0.csv                    IMU measurements (EuRoC CSV, what fit --imu reads)\n"
    "  imu.yaml                    the IMU noise model (Kalibr imu.yaml, update_rate = the simulated rate)\n"
    "  camchain.yaml               the cameras' intrinsics only (Kalibr camchain.yaml, the input of a calibration)\n"
    "  aprilgrid.yaml              the target (Kalibr; checkerboard.yaml for a checkerboard --target)\n"
    "  truth-camchain-imucam.yaml  the chain with the true T_cam_imu, timeshift_cam_imu and T_cn_cnm1\n"
    "  truth.json                  gravity, biases at the first and last IMU sample, T_c_i (4x4),\n"
    "                              timeshift_cam_imu_ns and line_delay_s per camera, the trajectory's file name\n"
    "  truth-trajectory.json       the true IMU trajectory T_w_i (liespline-spline/1, R3xSO3)\n"
    "With --render also mav0/ (an ASL folder, as EuRoC and TUM-VI ship calibration sequences): camN/data.csv\n"
    "(#timestamp [ns],filename; camera N's clock), camN/data/<timestamp>.png (8-bit grayscale, the AprilGrid\n"
    "rendered at every exposure) and imu0/data.csv (the IMU, as imu0.csv). An image's timestamp is the middle of\n"
    "its first row's exposure: row r is exposed over t + r * line_delay +- exposure/2 (--line-delay: rolling\n"
    "shutter; --render-exposure: motion blur, in --render-sub-exposures steps); then the vignetting\n"
    "(level * (1 - vignetting * rho^2), rho = distance from the image centre / its corner's) and --render-noise.";

/// The options that only --calibration takes.
std::vector<CLI::Option*> add_calibration_options(CLI::App* sim, SimulateOptions& options) {
  return {
      sim->add_option("--cams", options.camchain_path,
                      "--calibration: the cameras, a Kalibr camchain.yaml (default: a TUM-VI-like stereo rig)")
          ->type_name("camchain.yaml"),
      sim->add_option("--target", options.target_path,
                      "--calibration: the target, a Kalibr target yaml (default: AprilGrid 6x6, 0.088 m tags, "
                      "spacing 0.3)")
          ->type_name("aprilgrid.yaml"),
      sim->add_option("--camera-rate", options.camera_rate_hz, "--calibration: every camera's frame rate [Hz]")
          ->check(positive_number(simulation::kMaxSampleRateHz))
          ->capture_default_str(),
      sim->add_option("--pixel-sigma", options.pixel_sigma_px, "--calibration: corner noise per pixel axis [px]")
          ->check(non_negative_number())
          ->capture_default_str(),
      sim->add_option("--line-delay", options.line_delay_s,
                      "--calibration: every camera's rolling-shutter line delay [s/row] (0: global shutter); row v "
                      "is seen at t + v * delay, in corners.csv and in the --render images; the rows must be read "
                      "out within a frame period")
          ->check(non_negative_number())
          ->capture_default_str(),
      sim->add_flag("--render", options.render,
                    "--calibration: also render every exposure of every camera (AprilGrid only) into the ASL "
                    "folder mav0/ in --out-dir (camN/data.csv, camN/data/<timestamp>.png, imu0/data.csv), as a "
                    "EuRoC or TUM-VI calibration sequence ships; mav0 must not exist yet"),
      sim->add_option("--render-noise", options.render_settings.noise_sigma,
                      "--render: Gaussian pixel noise of the images [grey levels]")
          ->check(non_negative_number())
          ->capture_default_str(),
      sim->add_option("--render-exposure", options.render_settings.exposure_time_s,
                      "--render: exposure time [s] (0: sharp), centred on each row's time: motion blur; at most "
                      "the frame period and " +
                          shortest(2.0 * ns_to_seconds(simulation::CalibrationSimulationOptions{}.frame_margin_ns)) +
                          " s (twice the trajectory's margin)")
          ->check(non_negative_number())
          ->capture_default_str(),
      sim->add_option("--render-sub-exposures", options.render_settings.sub_exposures,
                      "--render: sharp images averaged over an exposure (more: smoother blur, slower)")
          ->check(CLI::Range(1, 256))
          ->capture_default_str(),
      sim->add_option("--render-vignetting", options.render_settings.vignetting,
                      "--render: brightness lost at the image's corners, level * (1 - V * rho^2) (0: none)")
          ->check(non_negative_number())
          ->check(CLI::Range(0.0, 1.0))
          ->capture_default_str(),
      sim->add_option("--render-threads", options.render_settings.threads, "--render: images rendered at once")
          ->check(CLI::Range(1, 256))
          ->capture_default_str()};
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sim = app.add_subcommand(
      "simulate",
      "Simulate IMU (EuRoC CSV) and noisy pose (TUM) measurements of a spline file or a built-in motion, or "
      "(--calibration) a camera-IMU calibration recording");
  sim->add_option("--out-dir", options->out_dir,
                  "directory to write the files to (created if needed); all of the files are written or none, "
                  "each like eval --out")
      ->type_name("DIR")
      ->required();
  CLI::Option* spline = sim->add_option("--spline", options->spline_path,
                                        "ground truth from a spline file (SE3 or R3xSO3); simulates its whole interval");
  CLI::Option* trajectory =
      sim->add_option("--trajectory", options->trajectory,
                      "built-in ground truth: handheld (walking a loop in a motion-capture room, ~0.75 m/s) or "
                      "drone (figure of eight, up to ~1.3 m/s, attitude following the thrust)")
          ->check(CLI::IsMember({"handheld", "drone"}))
          ->capture_default_str();
  CLI::Option* duration = sim->add_option("--duration", options->duration_s,
                                          "built-in motion or --calibration: length [s], rounded up to whole "
                                          "truth knot intervals (--calibration: 0.02 s)")
                              ->check(positive_number(simulation::kMaxReferenceDurationS))
                              ->capture_default_str();
  CLI::Option* knots = sim->add_option("--truth-knot-spacing", options->truth_knot_spacing_s,
                                       "built-in motion: knot spacing of the ground-truth spline (order 4) [s]")
                           ->check(seconds_duration())
                           ->capture_default_str();
  CLI::Option* start = sim->add_option("--start-ns", options->start_ns,
                                       "built-in motion or --calibration: start time, int64 ns (default a "
                                       "Unix-epoch time)")
                           ->capture_default_str();
  for (CLI::Option* built_in : {trajectory, duration, knots, start}) spline->excludes(built_in);
  sim->add_option("--seed", options->seed, "seed of every noise stream and of the built-in motion's phases")
      ->check(integer_in(0, std::numeric_limits<long long>::max()))
      ->capture_default_str();
  sim->add_option("--imu-noise", options->imu_noise_path,
                  "IMU noise model, EuRoC/Kalibr sensor.yaml (densities, random walks, rate_hz, optional T_BS); "
                  "default: EuRoC's ADIS16448");
  sim->add_option("--imu-rate", options->imu_rate_hz, "IMU rate [Hz] (default: rate_hz of the noise model, 200)")
      ->check(positive_number(simulation::kMaxSampleRateHz));
  CLI::Option* gravity = add_vector3_option(sim, "--gravity", options->gravity, "world gravity vector [m/s^2]");
  add_vector3_option(sim, "--gyro-bias", options->gyro_bias, "initial gyroscope bias [rad/s] (IMU frame)");
  add_vector3_option(sim, "--accel-bias", options->accel_bias, "initial accelerometer bias [m/s^2] (IMU frame)");
  CLI::Option* pose_rate = sim->add_option("--pose-rate", options->pose_rate_hz, "pose (motion-capture) rate [Hz]")
      ->check(positive_number(simulation::kMaxSampleRateHz))
      ->capture_default_str();
  CLI::Option* position_sigma =
      sim->add_option("--position-sigma", options->position_sigma_m, "pose position noise per axis [m]")
      ->check(non_negative_number())
      ->capture_default_str();
  CLI::Option* rotation_sigma =
      sim->add_option("--rotation-sigma", options->rotation_sigma_rad, "pose rotation noise per axis, body frame [rad]")
      ->check(non_negative_number())
      ->capture_default_str();
  sim->add_flag("--quiet", options->quiet, "print nothing on success");
  CLI::Option* calibration = sim->add_flag(
      "--calibration", options->calibration,
      "simulate a camera-IMU calibration recording (corners, IMU, Kalibr yaml files and the truth; see below)");
  for (CLI::Option* calibration_only : add_calibration_options(sim, *options)) calibration_only->needs(calibration);
  for (CLI::Option* poses_only : {spline, trajectory, knots, pose_rate, position_sigma, rotation_sigma, gravity}) {
    calibration->excludes(poses_only);
  }
  sim->footer(kFooter);
  sim->callback([options] { run_simulate(*options); });
}

}  // namespace liespline::cli
