// `liespline fit`: a continuous-time trajectory (spline JSON) from pose measurements and,
// optionally, an IMU log, with a report of the solve and the residuals.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "liespline/io/imu_noise.hpp"
#include "liespline/io/text_parsing.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "choice_option.hpp"
#include "help_format.hpp"
#include "measurement_files.hpp"
#include "number_checks.hpp"
#include "output_paths.hpp"
#include "output_set.hpp"
#include "progress_lines.hpp"
#include "subcommands.hpp"
#include "usage_error.hpp"
#include "vector_option.hpp"

namespace liespline::cli {
namespace {

struct FitCommandOptions {
  std::string poses_path;
  std::string pose_format = "tum";
  io::PoseCsvColumns csv;
  std::optional<std::string> imu_path;
  MeasurementFileOptions files;
  std::vector<double> imu_noise_scale = {1.0, 1.0};
  std::string out_path;
  std::optional<std::string> report_json_path;
  TrajectoryModel model = TrajectoryModel::kSplit;
  int order = 4;
  std::string knot_spacing = "auto";  ///< "auto" or seconds
  double position_sigma_m = 0.01, rotation_sigma_rad = 0.01;
  bool estimate_biases = true, estimate_gravity = true, estimate_time_offset = false;
  double max_time_offset_s = 0.05;
  std::vector<double> gravity = vector3_default(ImuFitOptions{}.gravity);
  BiasModel bias_model = BiasModel::kConstant;
  double bias_knot_spacing_s = 1.0;
  std::string smoothness = "none";
  std::vector<double> smoothness_density = {1.0, 1.0};
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 1.0;
  JacobianMode jacobians = JacobianMode::kAnalytic;
  ResidualBlocks residual_blocks = ResidualBlocks::kPerSegment;
  int threads = 1, max_iterations = 50;
  io::DuplicatePolicy duplicates = io::DuplicatePolicy::kError;
  double from_s = 0.0;
  std::optional<double> duration_s;
  bool quiet = false;
  bool estimate_noise = FitOptions{}.estimate_noise;
  bool bridge_gaps = true;
};

PoseFormat pose_format(const std::string& name) {
  return name == "euroc" ? PoseFormat::kEuroc : name == "csv" ? PoseFormat::kCsv : PoseFormat::kTum;
}

std::string seconds(TimeNs t) { return io::format_time(t, io::TimeUnit::kSeconds); }

// ", N rows with nan/inf skipped (first on line L)" when --non-finite skip left rows out.
std::string skipped_rows(const io::ReadReport& report) {
  if (report.skipped_non_finite_lines.empty()) return {};
  return ", " + std::to_string(report.skipped_non_finite_lines.size()) + " rows with nan/inf skipped (first on line " +
         std::to_string(report.skipped_non_finite_lines.front()) + ")";
}

// Keeps the samples with from ≤ t ≤ to.
template <class Sample>
std::vector<Sample> inside(const std::vector<Sample>& samples, TimeNs from, TimeNs to) {
  std::vector<Sample> kept;
  for (const Sample& s : samples) {
    if (s.t_ns >= from && s.t_ns <= to) kept.push_back(s);
  }
  return kept;
}

// --bias-model random-walk-spline: OUT.json → OUT_gyroscope_bias.json.
std::filesystem::path beside(const std::string& out, const std::string& suffix) {
  std::filesystem::path path(out);
  const std::string stem = path.extension() == ".json" ? path.stem().string() : path.filename().string();
  return path.parent_path() / (stem + suffix);
}

// Every file the fit will write; the bias splines only with --bias-model random-walk-spline.
std::vector<OutputPath> output_paths(const FitCommandOptions& o) {
  std::vector<OutputPath> outputs = {{"--out", o.out_path}};
  if (o.imu_path && o.bias_model == BiasModel::kRandomWalkSpline) {
    outputs.push_back({"--out", beside(o.out_path, "_gyroscope_bias.json")});
    if (o.model != TrajectoryModel::kSO3) outputs.push_back({"--out", beside(o.out_path, "_accelerometer_bias.json")});
  }
  if (o.report_json_path) outputs.push_back({"--report-json", *o.report_json_path});
  return outputs;
}

// The CLI option behind a FitOptions path, for the library's InvalidFitOption messages. Values the
// tool checks itself never reach the library; these are the ones a file (--imu-noise) or a
// combination of options can still make invalid.
std::string cli_option_name(const std::string& option_path) {
  static const std::array<std::pair<std::string_view, std::string_view>, 18> kOptions = {{
      {"imu", "--imu"},
      {"order", "--order"},
      {"model", "--model"},
      {"jacobians", "--jacobians"},
      {"knot_spacing_ns", "--knot-spacing"},
      {"interval_begin_ns", "--from"},
      {"interval_end_ns", "--duration"},
      {"pose_noise.position_sigma_m", "--position-sigma"},
      {"pose_noise.rotation_sigma_rad", "--rotation-sigma"},
      {"threads", "--threads"},
      {"max_iterations", "--max-iterations"},
      {"loss_scale", "--loss-scale"},
      {"smoothness.derivative", "--smoothness"},
      {"smoothness.rotation_density", "--smoothness-density"},
      {"smoothness.position_density", "--smoothness-density"},
      {"imu.bias_knot_spacing_ns", "--bias-knot-spacing"},
      {"imu.gravity", "--gravity"},
      {"imu.max_time_offset_s", "--max-time-offset"},
  }};
  for (const auto& [path, option] : kOptions) {
    if (option_path == path) return std::string(option);
  }
  constexpr std::string_view kNoise = "imu.noise.";
  if (option_path.starts_with(kNoise)) {
    if (auto name = imu_noise_option_name(option_path.substr(kNoise.size()))) return *name;
  }
  if (option_path == "imu.estimate_gyroscope_bias") return "--estimate-biases";
  return "the fit setting " + option_path;  // not settable from the command line
}

void run_fit(const FitCommandOptions& o) {
  check_measurement_file_options(o.files, o.imu_path.has_value());
  if (o.jacobians == JacobianMode::kAutodiff && !is_autodiff_fit_order(o.order)) {
    throw_usage_error("--order " + std::to_string(o.order) + " with --jacobians autodiff: supported orders are [" +
                      std::to_string(kMinAutodiffFitOrder) + ", " + std::to_string(kMaxAutodiffFitOrder) + "]");
  }
  if (o.imu_path && vector3_option(o.gravity).norm() == 0.0) {
    throw_usage_error("--gravity: 0,0,0 is invalid with --imu; the fit keeps |g| and estimates its direction");
  }
  const int prior_derivative = o.smoothness == "acceleration" ? 2 : 3;
  if (o.smoothness != "none" && o.order <= prior_derivative) {  // that derivative is piecewise constant
    throw_usage_error("--smoothness " + o.smoothness + " needs --order " + std::to_string(prior_derivative + 1) +
                      " or higher; --order is " + std::to_string(o.order));
  }
  if (o.pose_format != "csv" && !(o.csv == io::PoseCsvColumns{})) {
    throw_usage_error("--csv-time-column, --csv-time-unit and --csv-columns apply to --pose-format csv only");
  }
  check_output_paths(output_paths(o));  // before the files are read and the fit runs
  io::ReadOptions read_options;
  read_options.duplicates = o.duplicates;
  read_options.non_finite = o.files.non_finite;

  FitOptions options;
  options.model = o.model;
  options.order = o.order;
  options.estimate_noise = o.estimate_noise;
  if (o.knot_spacing != "auto") options.knot_spacing_ns = seconds_option_to_ns(std::stod(o.knot_spacing), "--knot-spacing");
  options.bridge_gaps = o.bridge_gaps;
  options.pose_noise = {o.position_sigma_m, o.rotation_sigma_rad};
  options.duplicates = read_options.duplicates;
  options.jacobians = o.jacobians;
  options.residual_blocks = o.residual_blocks;
  options.loss = o.loss;
  options.loss_scale = o.loss_scale;
  options.threads = o.threads;
  options.max_iterations = o.max_iterations;
  if (o.smoothness != "none") {
    SmoothnessPrior prior;
    prior.derivative = prior_derivative;
    prior.rotation_density = o.smoothness_density.at(0);
    prior.position_density = o.smoothness_density.at(1);
    options.smoothness = prior;
  }

  // Read everything before solving, so a bad file fails fast.
  io::ReadReport pose_report, imu_report;
  std::vector<PoseSample> all_poses =
      read_poses(o.poses_path, pose_format(o.pose_format), o.csv, read_options, pose_report);
  std::vector<ImuSample> all_imu;
  if (o.imu_path) {
    all_imu = read_imu(*o.imu_path, o.files, read_options, imu_report);
    ImuFitOptions imu;
    imu.noise = read_imu_noise(o.files);
    for (int i = 0; i < 2; ++i) {
      if (!std::isfinite(o.imu_noise_scale[i]) || !(o.imu_noise_scale[i] > 0.0)) {
        throw InvalidArgument("--imu-noise-scale " + shortest(o.imu_noise_scale[0]) + "," +
                              shortest(o.imu_noise_scale[1]) + " is invalid; both factors must be finite and > 0");
      }
    }
    imu.noise.gyroscope_noise_density *= o.imu_noise_scale[0];
    imu.noise.accelerometer_noise_density *= o.imu_noise_scale[1];
    if (imu.noise.T_BS) imu.imu_to_body = SO3d::from_matrix(imu.noise.T_BS->topLeftCorner<3, 3>());
    imu.use_accelerometer = options.model != TrajectoryModel::kSO3;
    imu.estimate_gyroscope_bias = imu.estimate_accelerometer_bias = o.estimate_biases;
    if (!o.estimate_biases) imu.initial_gyroscope_bias = imu.initial_accelerometer_bias = Eigen::Vector3d::Zero();
    imu.bias_model = o.bias_model;
    imu.bias_knot_spacing_ns = seconds_option_to_ns(o.bias_knot_spacing_s, "--bias-knot-spacing");
    imu.gravity = vector3_option(o.gravity);
    imu.estimate_gravity = o.estimate_gravity && imu.use_accelerometer;
    imu.estimate_time_offset = o.estimate_time_offset;
    imu.max_time_offset_s = o.max_time_offset_s;
    options.imu = imu;
  }

  // The time window: [first pose + from, + duration]; IMU samples outside the poses' span are
  // left out by the fitter (OutOfRangePolicy::kDrop) and counted in the report.
  if (!std::isfinite(o.from_s) || o.from_s < 0.0) {
    throw InvalidArgument("--from " + shortest(o.from_s) + " s is invalid; it must be >= 0");
  }
  const TimeNs first = all_poses.front().t_ns + seconds_to_ns(o.from_s);
  const TimeNs last = o.duration_s ? first + seconds_option_to_ns(*o.duration_s, "--duration") : all_poses.back().t_ns;
  FitInput input{inside(all_poses, first, last), {}};
  if (input.poses.size() < 2) {
    throw InvalidArgument(o.poses_path + ": " + std::to_string(input.poses.size()) + " poses in the window [" +
                          seconds(first) + ", " + seconds(last) + "] s (--from/--duration); at least 2 are needed");
  }
  options.interval_begin_ns = input.poses.front().t_ns;
  options.interval_end_ns = input.poses.back().t_ns;
  if (o.imu_path) {
    input.imu = all_imu;  // the fitter leaves out (and counts) those outside the poses' window
    options.out_of_range = OutOfRangePolicy::kDrop;
  }

  options.progress = terminal_progress(o.quiet);

  const FitResult result = [&] {
    try {
      return fit_trajectory(input, options);
    } catch (const InvalidFitOption& e) {
      throw InvalidArgument(e.message(cli_option_name));
    }
  }();
  // A fit far from its noise model is still written (exit 0), but never silently, not even with --quiet.
  for (const FitWarning& w : result.report.warnings) std::fprintf(stderr, "liespline fit: warning: %s\n", w.message.c_str());
  // The spline, the bias splines and the JSON report are written together or not at all.
  OutputSet outputs;
  outputs.add(o.out_path) << io::format_spline_description(result.spline);
  std::vector<std::filesystem::path> bias_files;
  if (result.gyroscope_bias_spline) {
    bias_files.push_back(beside(o.out_path, "_gyroscope_bias.json"));
    outputs.add(bias_files.back()) << io::format_spline_description(*result.gyroscope_bias_spline);
  }
  if (result.accelerometer_bias_spline) {
    bias_files.push_back(beside(o.out_path, "_accelerometer_bias.json"));
    outputs.add(bias_files.back()) << io::format_spline_description(*result.accelerometer_bias_spline);
  }

  if (o.report_json_path) {
    nlohmann::ordered_json j;
    j["input"] = {{"poses", o.poses_path},
                  {"pose_format", o.pose_format},
                  {"poses_read", all_poses.size()},
                  {"poses_used", input.poses.size()},
                  {"pose_duplicates_skipped", pose_report.skipped_duplicate_lines.size()},
                  {"pose_non_finite_skipped", pose_report.skipped_non_finite_lines.size()},
                  {"max_quaternion_norm_error", pose_report.max_quaternion_norm_error},
                  {"imu", o.imu_path ? nlohmann::ordered_json(*o.imu_path) : nlohmann::ordered_json(nullptr)},
                  {"imu_read", all_imu.size()},
                  {"imu_duplicates_skipped", imu_report.skipped_duplicate_lines.size()},
                  {"imu_non_finite_skipped", imu_report.skipped_non_finite_lines.size()},
                  {"imu_used", input.imu.size() - result.report.dropped_imu - result.report.duplicate_imu},
                  {"imu_outside_window", result.report.dropped_imu},
                  {"window_begin_ns", first},
                  {"window_end_ns", last}};
    j["output"] = o.out_path;
    j["fit"] = nlohmann::ordered_json::parse(report_to_json(result.report));
    outputs.add(*o.report_json_path) << j.dump(2) << "\n";
  }
  outputs.commit();
  if (o.quiet) return;
  std::ostringstream text;
  text << "poses: " << o.poses_path << " (" << o.pose_format << "), " << all_poses.size() << " read, "
       << input.poses.size() << " in [" << seconds(input.poses.front().t_ns) << ", "
       << seconds(input.poses.back().t_ns) << "] s";
  if (!pose_report.skipped_duplicate_lines.empty()) {
    text << ", " << pose_report.skipped_duplicate_lines.size() << " duplicate time stamps skipped";
  }
  text << skipped_rows(pose_report) << "\n";
  if (o.imu_path) {
    text << "imu: " << *o.imu_path << ", " << all_imu.size() << " read, "
         << input.imu.size() - result.report.dropped_imu - result.report.duplicate_imu << " used, "
         << result.report.dropped_imu << " outside the poses' window" << skipped_rows(imu_report) << "; noise "
         << imu_noise_source(o.files) << "\n";
  }
  text << "model: " << to_name(o.model) << ", order " << o.order << ", knot spacing " << result.report.dt_ns
       << " ns (" << (options.knot_spacing_ns ? "--knot-spacing " + o.knot_spacing : "auto") << "), "
       << to_name(o.jacobians) << " Jacobians";
  if (o.jacobians == JacobianMode::kAnalytic) text << ", " << to_name(o.residual_blocks) << " residual blocks";
  text << "\n"
       << format_report(result.report) << "wrote " << o.out_path << "\n";
  for (const auto& f : bias_files) text << "wrote " << f.string() << "\n";
  std::cout << text.str();
  std::cout.flush();
  if (!std::cout) throw io::FileError("writing to standard output failed; the report is incomplete");
}

}  // namespace

void add_fit_command(CLI::App& app) {
  auto o = std::make_shared<FitCommandOptions>();
  CLI::App* fit = app.add_subcommand(
      "fit", "Fit a continuous-time trajectory (spline JSON) to poses and, optionally, IMU measurements");
  fit->add_option("--poses", o->poses_path, "pose measurements (body in world)")->required();
  fit->add_option("--pose-format", o->pose_format,
                  "tum: 'timestamp tx ty tz qx qy qz qw', seconds; euroc: mocap0/data.csv (8 columns) or "
                  "state_groundtruth_estimate0/data.csv (17), told apart by the header (ns, quaternion w first); "
                  "csv: named columns with units (--csv-columns, --csv-time-column)")
      ->check(CLI::IsMember({"tum", "euroc", "csv"}))
      ->capture_default_str();
  fit->add_option("--csv-time-column", o->csv.time, "csv: the time column")->capture_default_str();
  fit->add_option_function<std::string>(
         "--csv-time-unit",
         [o](const std::string& unit) {
           o->csv.time_unit = unit == "s" ? io::TimeUnit::kSeconds : io::TimeUnit::kNanoseconds;
         },
         "csv: unit of the time column when its header has no [ns] or [s]")
      ->check(CLI::IsMember({"ns", "s"}))
      ->default_str("ns");
  fit->add_option("--csv-columns", o->csv.values,
                  "csv: the 7 columns tx,ty,tz,qx,qy,qz,qw (eval's names), in any file order; position [m] or [mm] "
                  "from the header (none: m)")
      ->delimiter(',')
      ->capture_default_str();
  fit->add_option("--imu", o->imu_path, "IMU measurements (--imu-format)");
  add_measurement_file_options(fit, o->files);
  fit->add_option("--imu-noise-scale", o->imu_noise_scale,
                  "GYRO,ACCEL: multiply the white-noise densities of --imu-noise by these factors (e.g. for the "
                  "vibration of a flying platform, which sensor.yaml's static values leave out); random walks "
                  "unchanged")
      ->expected(2)
      ->delimiter(',')
      ->check(positive_number())
      ->capture_default_str();
  fit->add_option("--out", o->out_path,
                  std::string("the fitted spline (liespline-spline/1 JSON); ") + kOutputFileHelp)
      ->type_name("FILE")
      ->required();
  fit->add_option("--report-json", o->report_json_path, "also write the report as JSON to FILE (like --out)")
      ->type_name("FILE");
  add_choice_option(fit, o->model,
                    "split: R3xSO3 (position and rotation splines on shared knots); se3: joint SE3 spline; so3: "
                    "orientation only (pose rotations, gyroscope)");
  fit->add_option("--order", o->order,
                  "spline order K (degree K-1): " + std::to_string(kMinFitOrder) + ".." + std::to_string(kMaxFitOrder) +
                      " analytic, " + std::to_string(kMinAutodiffFitOrder) + ".." +
                      std::to_string(kMaxAutodiffFitOrder) + " with autodiff")
      ->check(integer_in(kMinFitOrder, kMaxFitOrder))
      ->capture_default_str();
  fit->add_option("--knot-spacing", o->knot_spacing,
                  "auto: chosen from the data by held-out residuals (the report says which and why); or the "
                  "largest knot spacing in SECONDS (rounded to whole ns; shortened so that whole segments span "
                  "the poses exactly)")
      ->check(word_or("auto", seconds_duration()))
      ->capture_default_str();
  add_switch(fit, "--bridge-gaps", o->bridge_gaps,
             "where a gap leaves knots without measurements, add a weak acceleration prior with densities from "
             "the data (off: such gaps are an error)");
  fit->add_option("--position-sigma", o->position_sigma_m, "pose position noise per axis [m]")
      ->check(positive_number())
      ->capture_default_str();
  fit->add_option("--rotation-sigma", o->rotation_sigma_rad, "pose rotation noise per axis [rad]")
      ->check(positive_number())
      ->capture_default_str();
  add_switch(fit, "--estimate-biases", o->estimate_biases,
             "estimate the gyroscope and accelerometer biases (off: held at zero)");
  add_switch(fit, "--estimate-gravity", o->estimate_gravity, "estimate the gravity direction, |g| fixed");
  add_switch(fit, "--estimate-time-offset", o->estimate_time_offset,
             "estimate the IMU clock offset (trajectory time = IMU stamp + offset)");
  fit->add_option("--max-time-offset", o->max_time_offset_s, "bound on |offset| [s]")
      ->check(positive_number())
      ->capture_default_str();
  add_vector3_option(fit, "--gravity", o->gravity, "world gravity vector (start value) [m/s^2]");
  add_choice_option(fit, o->bias_model,
                    "constant, or random-walk-spline: a linear bias spline with a random-walk prior (knots every "
                    "--bias-knot-spacing s; written to OUT_gyroscope_bias.json and OUT_accelerometer_bias.json)");
  fit->add_option("--bias-knot-spacing", o->bias_knot_spacing_s, "bias spline knot spacing [s]")
      ->check(seconds_duration())
      ->capture_default_str();
  fit->add_option("--smoothness", o->smoothness,
                  "prior pulling a derivative to zero: none, acceleration or jerk (keeps gaps well posed)")
      ->check(CLI::IsMember({"none", "acceleration", "jerk"}))
      ->capture_default_str();
  fit->add_option("--smoothness-density", o->smoothness_density,
                  "white-noise densities of the prior: ROTATION,POSITION (rad/s^n*sqrt(s), m/s^n*sqrt(s))")
      ->expected(2)
      ->delimiter(',')
      ->check(positive_number())
      ->capture_default_str();
  add_switch(fit, "--estimate-noise", o->estimate_noise,
             "estimate each sensor's noise level (position, rotation, gyroscope, accelerometer) from its "
             "residuals, re-fitting until the scales settle, the given sigmas and IMU noise being start values; "
             "the report gives each sensor's scale (off: the given noise is the model)");
  add_choice_option(fit, o->loss, "robust loss on the measurements");
  fit->add_option("--loss-scale", o->loss_scale, "robust loss scale in sigma units")
      ->check(positive_number())
      ->capture_default_str();
  add_choice_option(fit, o->jacobians,
                    "analytic (ours) or autodiff (ceres::Jet through ours, one residual block per measurement: "
                    "a check of the analytic Jacobians)");
  add_choice_option(fit, o->residual_blocks,
                    "with analytic Jacobians: per-segment (one block per sensor and knot interval) or "
                    "per-measurement (one block per measurement, for comparison)");
  fit->add_option("--threads", o->threads, "Ceres threads")->check(integer_in(1, 1024))->capture_default_str();
  fit->add_option("--max-iterations", o->max_iterations, "Levenberg-Marquardt iterations")
      ->check(integer_in(1, 1'000'000))
      ->capture_default_str();
  add_choice_option(fit, o->duplicates,
                    "equal consecutive time stamps in a file: error, or keep-first (the later rows are skipped and "
                    "counted)");
  fit->add_option("--from", o->from_s, "use measurements from this many seconds after the first pose")
      ->check(seconds_duration(true))
      ->capture_default_str();
  fit->add_option("--duration", o->duration_s, "use this many seconds of measurements (default: all)")
      ->check(seconds_duration());
  fit->add_flag("--quiet", o->quiet, "no progress lines and no text report (errors are still printed)");
  fit->footer(
      "The spline covers the poses in the window; IMU samples outside it are left out and counted\n"
      "('dropped ... imu'). Quaternions in the files may deviate from unit norm by up to " +
      shortest(io::kRoundedQuaternionTolerance) + " (dataset\n"
      "rounding); they are normalised. A progress line per solver iteration goes to stderr when it is a\n"
      "terminal (not with --quiet). Report lines: 'rms SENSOR [unit]: x y z' are unweighted residual RMS\n"
      "per axis; biases are in the IMU frame, gravity in the world frame.");
  fit->callback([o] { run_fit(*o); });
}

}  // namespace liespline::cli
