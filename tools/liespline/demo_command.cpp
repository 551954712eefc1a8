// `liespline demo`: the main job on an embedded default, no input files. Simulates a realistic
// motion with an IMU and motion capture, fits it twice — analytic Jacobians (one residual block per
// sensor and knot interval) and ceres::Jet autodiff (one block per measurement) — and reports accuracy against the simulated truth, the
// estimated biases, and the solve times with their ratio. --plot DIR draws figures. With
// --calibration the camera–IMU calibration instead (calibration_demo.hpp).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "liespline/io/io_errors.hpp"
#include "liespline/io/spline_io.hpp"
#include "liespline/io/text_parsing.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "calibration_demo.hpp"
#include "demo_stages.hpp"
#include "output_paths.hpp"
#include "output_set.hpp"
#include "plot_script.hpp"
#include "sample_csv.hpp"
#include "simulation_scenario.hpp"
#include "number_checks.hpp"
#include "subcommands.hpp"
#include "vector_option.hpp"
#include "vector_text.hpp"

namespace liespline::cli {
namespace {

constexpr int kDemoOrder = 4;  // the fitted model: split R3xSO3, cubic
using FittedSpline = SplitSpline<kDemoOrder>;

constexpr double kFitDemoDurationS = 60.0;

struct DemoOptions {
  bool calibration = false;  ///< demo --calibration (calibration_demo.hpp) instead of the fit
  std::string trajectory = "handheld";
  std::optional<double> duration_s;  ///< default kFitDemoDurationS, with --calibration kCalibrationDemoDurationS
  std::uint64_t seed = 1;
  double knot_spacing_s = 0.1;
  std::optional<double> truth_knot_spacing_s;  ///< default: knot_spacing_s
  double pose_rate_hz = 100.0;
  double position_sigma_m = 1e-3;
  double rotation_sigma_rad = 1e-3;
  std::optional<int> threads;  ///< default 1, with --calibration the hardware's threads
  std::optional<std::string> plot_dir;
  bool json = false;
};

using Clock = DemoStages::Clock;

/// One fit and how it compares with the truth.
struct DemoFit {
  std::string name;
  FitResult result;
  double fit_time_s = 0.0;  ///< wall time of fit_trajectory (set-up + solve)
  double position_rms_m = 0, position_max_m = 0, orientation_rms_rad = 0, orientation_max_rad = 0;
};

void compare_with_truth(DemoFit& fit, const FittedSpline& fitted, const FittedSpline& truth,
                        const std::vector<TimeNs>& times) {
  double sum_p = 0, sum_r = 0;
  for (const TimeNs t : times) {
    const auto a = pose_kinematics<kValue>(fitted, t), b = pose_kinematics<kValue>(truth, t);
    const double dp = (a.position - b.position).norm(), dr = (b.rotation.inverse() * a.rotation).log().norm();
    sum_p += dp * dp;
    sum_r += dr * dr;
    fit.position_max_m = std::max(fit.position_max_m, dp);
    fit.orientation_max_rad = std::max(fit.orientation_max_rad, dr);
  }
  fit.position_rms_m = std::sqrt(sum_p / static_cast<double>(times.size()));
  fit.orientation_rms_rad = std::sqrt(sum_r / static_cast<double>(times.size()));
}

Eigen::Vector3d mean_bias(const std::vector<simulation::ImuBiasSample>& biases, bool gyroscope) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& b : biases) sum += gyroscope ? b.gyroscope : b.accelerometer;
  return sum / static_cast<double>(biases.size());
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

nlohmann::ordered_json json_vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// ---- figures: CSV tables for tools/plots/liespline_plots.py ----

// The files --plot DIR holds: the tables written here, then the script's figures.
constexpr const char* kPlotFiles[] = {"demo_imu.csv",  "demo_poses.csv", "demo_sigmas.csv", "gyroscope.png",
                                      "accelerometer.png", "position.png", "residuals.png"};

std::vector<OutputPath> plot_output_paths(const std::filesystem::path& dir) {
  std::vector<OutputPath> outputs = {{"--plot", dir, OutputPath::Kind::kDirectory}};
  for (const char* name : kPlotFiles) outputs.push_back({"--plot", dir / name, OutputPath::Kind::kFileInNewDirectories});
  return outputs;
}

void write_table(std::ostream& out, const std::string& header, const std::vector<std::vector<double>>& rows) {
  out << header << "\n";
  std::string line;
  for (const auto& row : rows) {
    line.clear();
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) line += ',';
      append_number(line, row[i]);
    }
    out << line << "\n";
  }
}

void write_plot_data(const std::filesystem::path& dir, const Scenario& scenario, const FittedSpline& fitted,
                     const FittedSpline& truth, const FitReport& report, const PoseNoise& pose_noise) {
  create_output_directory(dir);
  OutputSet tables;
  const TimeNs t0 = truth.t_min_ns();
  const auto since = [&](TimeNs t) { return ns_to_seconds(t - t0); };
  const Eigen::Vector3d bg = report.gyroscope_bias.value_or(Eigen::Vector3d::Zero());
  const Eigen::Vector3d ba = report.accelerometer_bias.value_or(Eigen::Vector3d::Zero());
  const Eigen::Vector3d g = report.gravity.value_or(scenario.gravity);
  const SO3d body_to_imu = report.imu_to_body.value_or(SO3d()).inverse();
  std::vector<std::vector<double>> imu_rows;
  for (const ImuSample& m : scenario.imu.measurements) {
    const auto k = pose_kinematics<kAcceleration>(fitted, m.t_ns);
    const Eigen::Vector3d gyro = body_to_imu.act(k.body_angular_velocity) + bg;
    const Eigen::Vector3d accel = body_to_imu.act(k.specific_force(g)) + ba;
    imu_rows.push_back({since(m.t_ns), m.gyro.x(), m.gyro.y(), m.gyro.z(), gyro.x(), gyro.y(), gyro.z(), m.accel.x(),
                        m.accel.y(), m.accel.z(), accel.x(), accel.y(), accel.z()});
  }
  write_table(tables.add(dir / "demo_imu.csv"),
              "t_s,gyro_x,gyro_y,gyro_z,fit_gyro_x,fit_gyro_y,fit_gyro_z,accel_x,accel_y,accel_z,fit_accel_x,"
              "fit_accel_y,fit_accel_z",
              imu_rows);
  std::vector<std::vector<double>> pose_rows;
  for (std::size_t i = 0; i < scenario.poses.size(); ++i) {
    const PoseSample& m = scenario.poses[i];
    const auto f = pose_kinematics<kValue>(fitted, m.t_ns);
    const Eigen::Vector3d residual = (m.rotation.inverse() * f.rotation).log();
    const double error = (scenario.true_poses[i].rotation.inverse() * f.rotation).log().norm();
    const Eigen::Vector3d& p = scenario.true_poses[i].position;
    pose_rows.push_back({since(m.t_ns), m.position.x(), m.position.y(), m.position.z(), f.position.x(),
                         f.position.y(), f.position.z(), p.x(), p.y(), p.z(), residual.x(), residual.y(),
                         residual.z(), error});
  }
  write_table(tables.add(dir / "demo_poses.csv"),
              "t_s,meas_x,meas_y,meas_z,fit_x,fit_y,fit_z,true_x,true_y,true_z,rot_res_x,rot_res_y,rot_res_z,rot_err",
              pose_rows);
  const double sqrt_rate = std::sqrt(scenario.imu_noise.rate_hz);
  write_table(tables.add(dir / "demo_sigmas.csv"), "gyro,accel,position,rotation",
              {{scenario.imu_noise.gyroscope_noise_density * sqrt_rate,
                scenario.imu_noise.accelerometer_noise_density * sqrt_rate, pose_noise.position_sigma_m,
                pose_noise.rotation_sigma_rad}});
  tables.commit();
}

// ---- the demo ----

void run_demo(const DemoOptions& o) {
  const DemoStages stage;

  if (o.plot_dir) check_output_paths(plot_output_paths(*o.plot_dir));
  for (const auto& [sigma, name] : {std::pair{o.position_sigma_m, "--position-sigma"},
                                    std::pair{o.rotation_sigma_rad, "--rotation-sigma"}}) {
    if (!std::isfinite(sigma) || !(sigma > 0.0)) {
      throw InvalidArgument(std::string(name) + " " + shortest(sigma) +
                            " is invalid; the fit weighs poses by 1/sigma, so it must be finite and > 0");
    }
  }
  ScenarioSettings settings;
  settings.reference.motion =
      o.trajectory == "drone" ? simulation::ReferenceMotion::kDrone : simulation::ReferenceMotion::kHandheld;
  settings.reference.duration_s = o.duration_s.value_or(kFitDemoDurationS);
  // The fitted spacing is checked first: it is also the truth's default, and an error should name
  // the option the user gave.
  const TimeNs knot_spacing_ns = seconds_option_to_ns(o.knot_spacing_s, "--knot-spacing");
  settings.reference.knot_spacing_ns =
      o.truth_knot_spacing_s ? seconds_option_to_ns(*o.truth_knot_spacing_s, "--truth-knot-spacing") : knot_spacing_ns;
  settings.poses.rate_hz = o.pose_rate_hz;
  settings.poses.position_sigma_m = o.position_sigma_m;
  settings.poses.rotation_sigma_rad = o.rotation_sigma_rad;
  settings.seed = o.seed;
  stage("simulating " + o.trajectory + " motion, IMU and motion capture");
  const Scenario scenario = simulate_scenario(settings);
  const FittedSpline truth = io::spline_from_description<FittedSpline>(scenario.truth);

  FitOptions options;
  options.model = TrajectoryModel::kSplit;
  options.order = kDemoOrder;
  options.knot_spacing_ns = knot_spacing_ns;
  options.pose_noise = {o.position_sigma_m, o.rotation_sigma_rad};
  options.estimate_noise = false;  // the simulated noise is known; the demo times one fit of each kind
  options.threads = o.threads.value_or(1);
  ImuFitOptions imu;
  imu.noise = scenario.imu_noise;
  options.imu = imu;
  const FitInput input{scenario.poses, scenario.imu.measurements};

  std::vector<DemoFit> fits;
  for (const JacobianMode mode : {JacobianMode::kAnalytic, JacobianMode::kAutodiff}) {
    stage(std::string("fitting with ") + (mode == JacobianMode::kAnalytic ? "analytic Jacobians"
                                                                          : "automatic differentiation"));
    options.jacobians = mode;
    DemoFit fit;
    fit.name = to_name(mode);
    const Clock::time_point fit_start = Clock::now();
    fit.result = fit_trajectory(input, options);
    fit.fit_time_s = DemoStages::seconds_since(fit_start);
    fits.push_back(std::move(fit));
  }
  std::vector<TimeNs> grid;  // the IMU times, 200 Hz by default
  for (const ImuSample& m : scenario.imu.measurements) grid.push_back(m.t_ns);
  std::vector<FittedSpline> splines;
  for (DemoFit& fit : fits) {
    splines.push_back(io::spline_from_description<FittedSpline>(fit.result.spline));
    compare_with_truth(fit, splines.back(), truth, grid);
  }
  double agree_position = 0, agree_rotation = 0;
  for (const TimeNs t : grid) {
    const auto a = pose_kinematics<kValue>(splines[0], t), b = pose_kinematics<kValue>(splines[1], t);
    agree_position = std::max(agree_position, (a.position - b.position).norm());
    agree_rotation = std::max(agree_rotation, (b.rotation.inverse() * a.rotation).log().norm());
  }
  const Eigen::Vector3d true_bg = mean_bias(scenario.imu.biases, true), true_ba = mean_bias(scenario.imu.biases, false);
  const FitReport& ours = fits[0].result.report;
  const FitReport& autodiff = fits[1].result.report;
  const double speed_up = autodiff.solve_time_s / ours.solve_time_s;

  if (o.plot_dir) {
    stage("writing figures to " + *o.plot_dir);
    write_plot_data(*o.plot_dir, scenario, splines[0], truth, ours, options.pose_noise);
    run_plot_script(*o.plot_dir);
  }
  const double total_s = stage.elapsed();
  const double sqrt_rate = std::sqrt(scenario.imu_noise.rate_hz);
  const double gyro_sigma = scenario.imu_noise.gyroscope_noise_density * sqrt_rate;
  const double accel_sigma = scenario.imu_noise.accelerometer_noise_density * sqrt_rate;

  if (o.json) {
    nlohmann::ordered_json j;
    j["trajectory"] = o.trajectory;
    j["duration_s"] = ns_to_seconds(truth.t_max_ns() - truth.t_min_ns());
    j["seed"] = o.seed;
    j["truth"] = {{"group", "R3xSO3"}, {"order", 4}, {"knot_spacing_s", ns_to_seconds(truth.dt_ns())}};
    j["imu"] = {{"rate_hz", scenario.imu_noise.rate_hz},
                {"samples", scenario.imu.measurements.size()},
                {"gyroscope_sigma", gyro_sigma},
                {"accelerometer_sigma", accel_sigma},
                {"gyroscope_random_walk", scenario.imu_noise.gyroscope_random_walk},
                {"accelerometer_random_walk", scenario.imu_noise.accelerometer_random_walk}};
    j["poses"] = {{"rate_hz", o.pose_rate_hz},
                  {"samples", scenario.poses.size()},
                  {"position_sigma_m", o.position_sigma_m},
                  {"rotation_sigma_rad", o.rotation_sigma_rad}};
    j["fit"] = {{"model", to_name(options.model)},
                {"order", kDemoOrder},
                {"knot_spacing_s", ns_to_seconds(ours.dt_ns)},
                {"control_points", ours.num_control_points}};
    j["true_gyroscope_bias_mean"] = json_vector(true_bg);
    j["true_accelerometer_bias_mean"] = json_vector(true_ba);
    j["true_gravity"] = json_vector(scenario.gravity);
    for (const DemoFit& fit : fits) {
      const FitReport& r = fit.result.report;
      nlohmann::ordered_json f;
      f["fit_time_s"] = fit.fit_time_s;
      f["position_rms_m"] = fit.position_rms_m;
      f["position_max_m"] = fit.position_max_m;
      f["orientation_rms_rad"] = fit.orientation_rms_rad;
      f["orientation_max_rad"] = fit.orientation_max_rad;
      f["gyroscope_bias_error"] = (r.gyroscope_bias.value_or(Eigen::Vector3d::Zero()) - true_bg).norm();
      f["accelerometer_bias_error"] = (r.accelerometer_bias.value_or(Eigen::Vector3d::Zero()) - true_ba).norm();
      f["gravity_angle_error_rad"] = angle_between(r.gravity.value_or(scenario.gravity), scenario.gravity);
      f["report"] = nlohmann::ordered_json::parse(report_to_json(r));  // solve times, costs, biases, rms
      j[fit.name] = f;
    }
    j["speed_up"] = speed_up;
    j["fits_agree"] = {{"position_max_m", agree_position}, {"orientation_max_rad", agree_rotation}};
    if (o.plot_dir) j["plots"] = *o.plot_dir;
    j["total_time_s"] = total_s;
    std::cout << j.dump(2) << "\n";
  } else {
    std::ostringstream out;
    constexpr double kDeg = 180.0 / std::numbers::pi;
    out << "liespline demo: " << o.trajectory << " motion, "
        << fixed(ns_to_seconds(truth.t_max_ns() - truth.t_min_ns()), 1) << " s, seed " << o.seed
        << " (simulated, no input files)\n"
        << "  ground truth   R3xSO3 spline, order 4, knots every " << fixed(ns_to_seconds(truth.dt_ns()), 3) << " s\n"
        << "  IMU            " << scenario.imu.measurements.size() << " samples at "
        << fixed(scenario.imu_noise.rate_hz, 0) << " Hz, EuRoC ADIS16448 noise: gyro sigma "
        << fixed(gyro_sigma * 1e3, 2) << " mrad/s, accel sigma " << fixed(accel_sigma * 1e3, 1)
        << " mm/s^2, bias random walks\n"
        << "  motion capture " << scenario.poses.size() << " poses at " << fixed(o.pose_rate_hz, 0)
        << " Hz, sigma " << fixed(o.position_sigma_m * 1e3, 2) << " mm, " << fixed(o.rotation_sigma_rad * 1e3, 2)
        << " mrad\n"
        << "fit: split R3xSO3 spline, order " << kDemoOrder << ", knots every "
        << fixed(ns_to_seconds(ours.dt_ns), 3) << " s (" << ours.num_control_points
        << " control points), constant biases, gravity direction estimated\n\n"
        << "                              analytic     autodiff\n";
    const auto row = [&](const std::string& label, double a, double b, int decimals) {
      const std::string left = fixed(a, decimals);
      out << "  " << label << std::string(label.size() < 25 ? 25 - label.size() : 0, ' ')
          << std::string(left.size() < 10 ? 10 - left.size() : 0, ' ') << left << "     " << fixed(b, decimals) << "\n";
    };
    row("solve time [s]", ours.solve_time_s, autodiff.solve_time_s, 2);
    row("  residual evaluation", ours.solve_times.residual_evaluation_s,
        autodiff.solve_times.residual_evaluation_s, 2);
    row("  Jacobian evaluation", ours.solve_times.jacobian_evaluation_s, autodiff.solve_times.jacobian_evaluation_s,
        2);
    row("  linear solver", ours.solve_times.linear_solver_s, autodiff.solve_times.linear_solver_s, 2);
    row("  other", ours.solve_times.other_s, autodiff.solve_times.other_s, 2);
    row("iterations", ours.iterations, autodiff.iterations, 0);
    row("position RMS error [mm]", 1e3 * fits[0].position_rms_m, 1e3 * fits[1].position_rms_m, 3);
    row("orientation RMS [mrad]", 1e3 * fits[0].orientation_rms_rad, 1e3 * fits[1].orientation_rms_rad, 3);
    out << "  (errors against the simulated truth at the " << grid.size() << " IMU times; the two fits differ by at most "
        << fixed(agree_position * 1e3, 6) << " mm, " << fixed(agree_rotation * 1e3, 6) << " mrad)\n\n"
        << "speed-up of the analytic Jacobians over autodiff (solve time): " << fixed(speed_up, 1) << "x\n\n"
        << "biases (IMU frame), estimated by the analytic fit vs true (mean over the run):\n"
        << "  gyroscope [rad/s]      estimated " << vector_text(ours.gyroscope_bias.value_or(Eigen::Vector3d::Zero()), 5)
        << "  true " << vector_text(true_bg, 5) << "  error "
        << fixed((ours.gyroscope_bias.value_or(Eigen::Vector3d::Zero()) - true_bg).norm(), 6) << "\n"
        << "  accelerometer [m/s^2]  estimated "
        << vector_text(ours.accelerometer_bias.value_or(Eigen::Vector3d::Zero()), 4) << "  true "
        << vector_text(true_ba, 4) << "  error "
        << fixed((ours.accelerometer_bias.value_or(Eigen::Vector3d::Zero()) - true_ba).norm(), 5) << "\n"
        << "gravity [m/s^2]: estimated " << vector_text(ours.gravity.value_or(scenario.gravity), 4) << ", true "
        << vector_text(scenario.gravity, 4) << ", direction error "
        << fixed(kDeg * angle_between(ours.gravity.value_or(scenario.gravity), scenario.gravity), 4) << " deg\n";
    if (o.plot_dir) {
      out << "figures: " << *o.plot_dir << "/{gyroscope,accelerometer,position,residuals}.png\n";
    }
    out << "total run time: " << fixed(total_s, 1) << " s\n";
    std::cout << out.str();
  }
  std::cout.flush();
  if (!std::cout) throw io::FileError("writing to standard output failed; the report is incomplete");
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* demo = app.add_subcommand(
      "demo",
      "The main job, no input files: simulate a motion with IMU and motion capture, fit it with analytic "
      "Jacobians and with automatic differentiation, report accuracy, biases and the speed-up; or "
      "(--calibration) render, detect and calibrate a stereo camera-IMU recording the same two ways");
  CLI::Option* calibration = demo->add_flag(
      "--calibration", o->calibration,
      "the camera-IMU calibration instead: simulate a stereo recording (TUM-VI-like double-sphere 512x512 "
      "cameras, IMU at 200 Hz), render its images, detect the AprilGrid, calibrate with analytic Jacobians and "
      "with autodiff; prints truth vs estimate with the posterior sigma and the speed-up; exit status 1 when "
      "the truth is not recovered (see below)");
  CLI::Option* trajectory =
      demo->add_option("--trajectory", o->trajectory,
                       "simulated motion: handheld (walking a loop in a motion-capture room) or drone (figure of eight)")
          ->check(CLI::IsMember({"handheld", "drone"}))
          ->capture_default_str();
  demo->add_option("--duration", o->duration_s,
                   "length of the simulated run [s] (default: " + shortest(kFitDemoDurationS) + "; with --calibration " +
                       shortest(kCalibrationDemoDurationS) + ")")
      ->check(positive_number(simulation::kMaxReferenceDurationS));
  demo->add_option("--seed", o->seed, "seed of the motion and of every noise stream")
      ->check(integer_in(0, std::numeric_limits<long long>::max()))
      ->capture_default_str();
  CLI::Option* knot_spacing = demo->add_option("--knot-spacing", o->knot_spacing_s, "knot spacing of the fitted spline [s]")
                                  ->check(seconds_duration())
                                  ->capture_default_str();
  CLI::Option* truth_knot_spacing =
      demo->add_option("--truth-knot-spacing", o->truth_knot_spacing_s,
                       "knot spacing of the ground-truth spline [s] (default: --knot-spacing, so the truth lies in the "
                       "fitted model and the errors measure the noise alone)")
          ->check(seconds_duration());
  CLI::Option* pose_rate = demo->add_option("--pose-rate", o->pose_rate_hz, "motion-capture rate [Hz]")
                               ->check(positive_number(simulation::kMaxSampleRateHz))
                               ->capture_default_str();
  CLI::Option* position_sigma =
      demo->add_option("--position-sigma", o->position_sigma_m, "motion-capture position noise per axis [m]")
          ->check(positive_number())
          ->capture_default_str();
  CLI::Option* rotation_sigma =
      demo->add_option("--rotation-sigma", o->rotation_sigma_rad, "motion-capture rotation noise per axis [rad]")
          ->check(positive_number())
          ->capture_default_str();
  for (CLI::Option* fit_only : {trajectory, knot_spacing, truth_knot_spacing, pose_rate, position_sigma, rotation_sigma}) {
    calibration->excludes(fit_only);
  }
  demo->add_option("--threads", o->threads,
                   "Ceres threads of both fits (default: 1); with --calibration also the rendering and detection "
                   "workers (default: the hardware's threads)")
      ->check(integer_in(1, 1024));
  demo->add_option("--plot", o->plot_dir,
                   "write PNG figures and their data to DIR, drawn by /usr/bin/python3 with matplotlib (created if "
                   "needed): gyroscope, accelerometer, position, residuals; with --calibration calibrate --plot's "
                   "(reprojection errors over time and over the image, IMU residuals and biases)")
      ->type_name("DIR");
  demo->add_flag("--json", o->json, "print the report as JSON");
  demo->footer(
      std::string("The IMU is the EuRoC ADIS16448 model (white noise and bias random walk from its sensor.yaml, 200 Hz,\n"
      "gravity (0, 0, -9.81) m/s^2), the motion capture adds Gaussian position and rotation noise. Both fits\n"
      "use the same problem (split R3xSO3, order 4, constant biases, gravity direction estimated) and differ\n"
      "only in how Ceres gets the Jacobians; the speed-up is the ratio of their Ceres solve times. Errors are\n"
      "RMS over the IMU times of |p_fit - p_true| and of the angle of R_true^-1 R_fit.\n") +
      calibration_demo_footer());
  demo->callback([o] {
    if (!o->calibration) return run_demo(*o);
    CalibrationDemoOptions calibration;
    calibration.duration_s = o->duration_s.value_or(kCalibrationDemoDurationS);
    calibration.seed = o->seed;
    calibration.threads = o->threads.value_or(std::max(1, int(std::thread::hardware_concurrency())));
    calibration.plot_dir = o->plot_dir;
    calibration.json = o->json;
    run_calibration_demo(calibration);
  });
}

}  // namespace liespline::cli
