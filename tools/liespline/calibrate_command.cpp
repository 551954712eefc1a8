// `liespline calibrate`: camera–IMU calibration from the files a Kalibr user has (target yaml,
// camchain.yaml, imu.yaml, the IMU CSV) and detected corners (corners.csv), or straight from the
// recording's ASL folder (--cams-dir mav0: the images are detected, and the detections cached
// beside --out): per camera T_cam_imu and timeshift_cam_imu with their posterior σ, written as
// Kalibr's camchain-imucam.yaml, with a text report (and optionally JSON and figures).

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "liespline/io/corner_observations.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/io/kalibr_target.hpp"
#include "liespline/io/text_parsing.hpp"
#include "liespline/optimisation/camera_imu_calibration.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"
#include "calibration_report.hpp"
#include "choice_option.hpp"
#include "help_format.hpp"
#include "measurement_files.hpp"
#include "number_checks.hpp"
#include "output_paths.hpp"
#include "output_set.hpp"
#include "progress_lines.hpp"
#include "recording_detection.hpp"
#include "subcommands.hpp"
#include "usage_error.hpp"
#include "vector_option.hpp"

namespace liespline::cli {
namespace {

using json = nlohmann::ordered_json;
constexpr double kDeg = 180.0 / std::numbers::pi;

struct CalibrateCommandOptions {
  std::string target_path, cams_path, imu_noise_path, imu_data_path, corners_path, out_path;
  std::optional<std::string> report_json_path, plot_dir;
  /// --cams-dir: the recording's ASL folder; its images are detected (or their cache read) into
  /// corners_path, the cache beside --out, and imu_data_path defaults to its imu0/data.csv.
  std::optional<std::string> cams_dir;
  bool redetect = false;  ///< detect even when the cache is current
  int detect_threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  MeasurementFileOptions files;  ///< how the IMU CSV is read (--imu-format, --non-finite, --imu-csv-*)
  /// The library's options: every default shown by --help is this struct's.
  CameraImuCalibrationOptions calibration;
  std::string model = std::string(to_name(CameraImuCalibrationOptions{}.model));
  double knot_spacing_s = ns_to_seconds(CameraImuCalibrationOptions{}.knot_spacing_ns);
  double bias_knot_spacing_s = ns_to_seconds(CameraImuCalibrationOptions{}.bias_knot_spacing_ns);
  bool quiet = false;
};

std::vector<OutputPath> output_paths(const CalibrateCommandOptions& o) {
  std::vector<OutputPath> outputs = {{"--out", o.out_path}};
  if (o.cams_dir) outputs.push_back({"--cams-dir (the detection cache beside --out)", o.corners_path});
  if (o.report_json_path) outputs.push_back({"--report-json", *o.report_json_path});
  if (o.plot_dir) {
    for (const OutputPath& path : calibration_plot_output_paths("--plot", *o.plot_dir)) outputs.push_back(path);
  }
  return outputs;
}

std::string triple(const Eigen::Vector3d& v, int decimals) {
  return fixed(v.x(), decimals) + " " + fixed(v.y(), decimals) + " " + fixed(v.z(), decimals);
}

/// "rotation 12.3456 deg about (x, y, z)" of a rotation vector.
std::string angle_axis_text(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle == 0.0) return "0 deg";
  return fixed(angle * kDeg, 4) + " deg about (" + triple(phi / angle, 6) + ")";
}

std::string text_report(const CalibrateCommandOptions& o, const CameraImuCalibrationResult& r,
                        std::size_t imu_read, const io::ReadReport& imu_report, std::size_t corner_rows) {
  std::ostringstream out;
  out << "input: corners " << o.corners_path << " (" << corner_rows << " corners";
  if (o.cams_dir) out << ", detected in " << *o.cams_dir;
  out << "), imu " << o.imu_data_path << " ("
      << imu_read << " samples read, " << r.imu_samples << " inside the spline";
  if (!imu_report.skipped_non_finite_lines.empty()) {
    out << ", " << imu_report.skipped_non_finite_lines.size() << " rows with nan/inf skipped";
  }
  out << "), noise " << o.imu_noise_path << ", cameras " << o.cams_path << ", target " << o.target_path << "\n";
  out << "model: " << to_name(o.calibration.model) << ", order " << o.calibration.order << ", knot spacing "
      << r.dt_ns << " ns, " << r.num_control_points << " control points over ["
      << io::format_time(r.t_min_ns, io::TimeUnit::kSeconds) << ", "
      << io::format_time(r.t_max_ns, io::TimeUnit::kSeconds) << "] s (IMU clock)\n";
  for (std::size_t c = 0; c < r.cameras.size(); ++c) {
    const CalibratedCamera& cam = r.cameras[c];
    const SE3d& T = cam.camera_from_imu;
    out << "cam" << c << ":\n"
        << "  T_cam_imu: rotation " << angle_axis_text(T.rotation().log()) << ", translation [mm] "
        << triple(1e3 * T.translation(), 3) << "\n";
    if (cam.camera_from_imu_sigma) {
      const Eigen::Matrix<double, 6, 1>& s = *cam.camera_from_imu_sigma;
      out << "  sigma of T_cam_imu (tangent at T_cam_imu * Exp(rho, phi)): rho [mm] "
          << triple(1e3 * Eigen::Vector3d(s.head<3>()), 4) << ", phi [deg] "
          << triple(kDeg * Eigen::Vector3d(s.tail<3>()), 5) << "\n";
    } else {
      out << "  sigma of T_cam_imu: not available\n";
    }
    out << "  timeshift_cam_imu [ms]: " << fixed(1e3 * cam.time_offset_s, 4);
    if (cam.time_offset_sigma_s) out << " +- " << fixed(1e3 * *cam.time_offset_sigma_s, 4) << " (1 sigma)";
    out << " (t_imu = t_cam + timeshift)\n";
    if (o.calibration.estimate_intrinsics) {
      out << "  intrinsics (estimated, " << camera_model_kind_name(cam.intrinsics.kind) << "):";
      for (std::size_t i = 0; i < cam.intrinsics.parameters.size(); ++i) {
        out << (i ? "," : "") << " " << parameter_names_text(cam.intrinsics.kind, int(i), int(i) + 1) << " "
            << io::format_shortest(cam.intrinsics.parameters[i]);
        if (cam.intrinsics_sigma) out << " +- " << io::format_shortest((*cam.intrinsics_sigma)[i]);
      }
      out << (cam.intrinsics_sigma ? " (1 sigma)\n" : " (sigma not available)\n");
      if (const auto& pixel = cam.intrinsics_pixel_uncertainty) {
        out << "  intrinsics in pixels: a camera-frame direction lands within " << fixed(pixel->max_sigma_px, 3)
            << " px (1 sigma) at worst, near (" << fixed(pixel->at_pixel.x(), 0) << ", " << fixed(pixel->at_pixel.y(), 0)
            << ")\n";
      }
    }
    out
        << "  start: rotation " << angle_axis_text(cam.initial_camera_from_imu.rotation().log())
        << ", translation [mm] " << triple(1e3 * cam.initial_camera_from_imu.translation(), 3)
        << ", timeshift [ms] " << fixed(1e3 * cam.initial_time_offset_s, 4) << "\n"
        << "  frames: " << cam.frames << " given, " << cam.frames_used << " used, " << cam.frames_rejected
        << " rejected (no target pose), " << cam.frames_outside << " outside the spline; " << cam.corners
        << " corners\n"
        << "  reprojection rms [px]: " << fixed(cam.reprojection_rms_px, 4) << ", outliers (beyond "
        << kCornerOutlierSigmas << " sigma): " << cam.outliers << "\n";
    if (c > 0) {
      const SE3d T_cn_cnm1 = T * r.cameras[c - 1].camera_from_imu.inverse();
      out << "  T_cn_cnm1 (cam" << c - 1 << " to cam" << c << "): rotation " << angle_axis_text(T_cn_cnm1.rotation().log())
          << ", translation [mm] " << triple(1e3 * T_cn_cnm1.translation(), 3) << "\n";
    }
  }
  if (r.gyroscope_bias_spline) {
    out << "biases: random-walk splines, " << r.gyroscope_bias_spline->control_points.size() << " control points every "
        << fixed(ns_to_seconds(r.gyroscope_bias_spline->dt_ns), 3) << " s (in --report-json); their time averages:\n";
  }
  out << "gyroscope bias [rad/s]: " << triple(r.gyroscope_bias, 6) << "\n"
      << "accelerometer bias [m/s^2]: " << triple(r.accelerometer_bias, 5) << "\n"
      << "gravity [m/s^2] (target frame): " << triple(r.gravity, 5) << "\n"
      << "normalised imu rms: gyroscope " << fixed(r.gyroscope_normalised_rms, 4) << ", accelerometer "
      << fixed(r.accelerometer_normalised_rms, 4) << "\n";
  for (const SensorResidualRms& s : r.imu_residual_rms) {
    out << "rms " << s.sensor << " [" << s.unit << "]: " << s.rms.x() << " " << s.rms.y() << " " << s.rms.z() << " ("
        << s.count << " measurements)\n";
    if (s.count == 0) continue;
    out << "  " << s.sensor << " vs noise (sigma " << s.sigma.x() << " " << s.unit << "): rms/sigma "
        << s.normalised_rms.x() << " " << s.normalised_rms.y() << " " << s.normalised_rms.z()
        << ", lag-1 correlation " << s.lag1_correlation.x() << " " << s.lag1_correlation.y() << " "
        << s.lag1_correlation.z() << ", robust scale " << s.normalised_robust_scale.x() << " "
        << s.normalised_robust_scale.y() << " " << s.normalised_robust_scale.z() << ", beyond " << kOutlierSigmas
        << " sigma " << 100.0 * s.outlier_fraction << "%\n";
  }
  out << "solver: " << to_name(o.calibration.jacobians) << " Jacobians, " << r.iterations << " iterations in "
      << r.solves << " solve(s), "
      << (r.converged ? "converged" : "not converged") << " (" << r.termination << ")\n"
      << "cost: initial " << r.initial_cost << ", final " << r.final_cost << "\n"
      << "time [s]: initialisation " << fixed(r.initialisation_time_s, 3) << ", solve " << fixed(r.solve_time_s, 3)
      << ", covariance " << fixed(r.covariance_time_s, 3) << "\n";
  for (const FitWarning& w : r.warnings) out << "warning: " << w.message << "\n";
  return out.str();
}

// The CLI option behind a CameraImuCalibrationOptions field, for the library's InvalidFitOption
// messages (the tool's validators catch most values before the library sees them).
std::string cli_option_name(const std::string& option_path) {
  static const std::array<std::pair<std::string_view, std::string_view>, 12> kOptions = {{
      {"model", "--model"},
      {"knot_spacing_ns", "--knot-spacing"},
      {"bias_model", "--bias-model"},
      {"bias_knot_spacing_ns", "--bias-knot-spacing"},
      {"estimate_intrinsics", "--estimate-intrinsics"},
      {"jacobians", "--jacobians"},
      {"pixel_sigma_px", "--pixel-sigma"},
      {"huber_scale", "--huber-scale"},
      {"min_frames", "--min-frames"},
      {"max_time_offset_s", "--max-time-offset"},
      {"threads", "--threads"},
      {"max_iterations", "--max-iterations"},
  }};
  for (const auto& [path, option] : kOptions) {
    if (option_path == path) return std::string(option);
  }
  return "the calibration setting " + option_path;  // not settable from the command line
}

/// The detection cache of --cams-dir: beside --out and named after it
/// ("calib/camchain-imucam.yaml" -> "calib/camchain-imucam.corners.csv"), a corner file that
/// --corners also reads.
std::filesystem::path detection_cache_path(const std::string& out_path) {
  const std::filesystem::path out(out_path);
  return out.parent_path() / (out.stem().string() + ".corners.csv");
}

/// --corners and --imu-data from --cams-dir where it stands for them; a usage error for neither.
void resolve_input_paths(CalibrateCommandOptions& o) {
  if (o.cams_dir) {
    if (o.imu_data_path.empty()) o.imu_data_path = (std::filesystem::path(*o.cams_dir) / "imu0" / "data.csv").string();
    o.corners_path = detection_cache_path(o.out_path).string();
    return;
  }
  if (o.corners_path.empty()) {
    throw_usage_error("--corners or --cams-dir is required: the detected corners, or the recording to detect them in");
  }
  if (o.imu_data_path.empty()) {
    throw_usage_error("--imu-data is required with --corners (with --cams-dir it defaults to the folder's imu0/data.csv)");
  }
}

/// How the corners of a --cams-dir run were obtained, for the report.
struct DetectionSource {
  bool cached = false;
  std::vector<std::string> summary_lines;
  std::size_t images = 0;
  double seconds = 0.0;
  int threads = 0;
};

/// The corners of --cams-dir's images: the cache's if it is current (and no --redetect), else
/// detected and cached. The cache is written at once, before the solve, so that a run that fails
/// later (a bad option, a motion the calibration refuses) is repeated without detecting again.
std::vector<io::CornerFrame> recording_corners(const CalibrateCommandOptions& o,
                                               const calibration::CalibrationTarget& target,
                                               const io::KalibrCamchain& chain,
                                               const io::CornerObservationLimits& limits, DetectionSource& source) {
  const std::filesystem::path mav0(*o.cams_dir), cache(o.corners_path);
  const std::vector<vision::AslCamera> cameras = read_recording_cameras(mav0, chain);
  const std::string fingerprint = detection_fingerprint(o.target_path, chain, cameras);
  if (!o.redetect) {
    if (std::optional<CachedDetections> cached = read_detection_cache(cache, fingerprint, limits)) {
      source.cached = true;
      source.summary_lines = std::move(cached->summary_lines);
      return std::move(cached->frames);
    }
  }
  const bool show_progress = !o.quiet && ::isatty(STDERR_FILENO) == 1;
  const RecordingDetections detections = detect_recording(cameras, target, chain, o.detect_threads, show_progress);
  check_target_found(detections, o.target_path, mav0, "no calibration was run", "liespline calibrate");
  write_detection_cache(cache, fingerprint, detections);
  source.summary_lines = detections.summary_lines();
  source.images = detections.images;
  source.seconds = detections.seconds;
  source.threads = detections.threads;
  return detections.frames;
}

void run_calibrate(CalibrateCommandOptions o) {
  resolve_input_paths(o);
  check_measurement_file_options(o.files, false);  // --imu-csv-* only with --imu-format csv
  check_output_paths(output_paths(o));             // before the files are read and the solve runs
  CameraImuCalibrationOptions& options = o.calibration;
  options.model = from_name<TrajectoryModel>(o.model);
  options.knot_spacing_ns = seconds_option_to_ns(o.knot_spacing_s, "--knot-spacing");
  options.bias_knot_spacing_ns = seconds_option_to_ns(o.bias_knot_spacing_s, "--bias-knot-spacing");
  options.keep_corner_errors = o.plot_dir.has_value();

  // Read everything before solving, so a bad file fails fast.
  const calibration::CalibrationTarget target = io::read_kalibr_target(std::filesystem::path(o.target_path));
  const io::KalibrCamchain chain = io::read_kalibr_camchain(std::filesystem::path(o.cams_path));
  const io::ImuNoise noise = io::read_imu_noise(std::filesystem::path(o.imu_noise_path));
  io::ReadOptions read_options;
  read_options.non_finite = o.files.non_finite;
  io::ReadReport imu_report;
  std::vector<ImuSample> imu = read_imu(o.imu_data_path, o.files, read_options, imu_report);
  io::CornerObservationLimits limits;
  limits.corner_count = target.corner_count();
  limits.camera_count = static_cast<int>(chain.cameras.size());
  for (const io::KalibrCamera& camera : chain.cameras) {
    limits.image_sizes.push_back({camera.intrinsics.width, camera.intrinsics.height});
  }
  CameraImuCalibrationInput input;
  DetectionSource detection;
  input.frames = o.cams_dir ? recording_corners(o, target, chain, limits, detection)
                            : io::read_corner_observations(std::filesystem::path(o.corners_path), limits);
  std::size_t corner_rows = 0;
  for (const io::CornerFrame& frame : input.frames) corner_rows += frame.corners.size();
  input.target = target;
  for (const io::KalibrCamera& camera : chain.cameras) input.cameras.push_back({camera.intrinsics, {}, {}});
  const std::size_t imu_read = imu.size();
  input.imu = std::move(imu);
  input.imu_noise = noise;

  options.progress = terminal_progress(o.quiet);
  const CameraImuCalibrationResult result = [&] {
    try {
      return calibrate_camera_imu(input, options);
    } catch (const InvalidFitOption& e) {
      throw InvalidArgument(e.message(cli_option_name));
    } catch (const InvalidArgument& e) {
      const std::string corners =
          o.cams_dir ? "--cams-dir " + *o.cams_dir + ", its corners in " + o.corners_path : "--corners " + o.corners_path;
      throw InvalidArgument(std::string(e.what()) + " (" + corners + ", --imu-data " + o.imu_data_path + ")");
    }
  }();
  // A doubtful calibration is still written (exit 0), but never silently, not even with --quiet.
  for (const FitWarning& w : result.warnings) {
    std::fprintf(stderr, "liespline calibrate: warning: %s\n", w.message.c_str());
  }

  // camchain-imucam.yaml, the JSON report and the figures: all of them or none. The chain is
  // written with the intrinsics of the result (the estimate with --estimate-intrinsics).
  std::vector<io::CameraImuCalibration> calibrations;
  io::KalibrCamchain calibrated_chain = chain;
  for (std::size_t c = 0; c < result.cameras.size(); ++c) {
    calibrations.push_back({result.cameras[c].camera_from_imu, seconds_to_ns(result.cameras[c].time_offset_s)});
    calibrated_chain.cameras[c].intrinsics = result.cameras[c].intrinsics;
  }
  json report;
  report["input"] = {{"target", o.target_path},     {"cams", o.cams_path},
                     {"imu", o.imu_noise_path},      {"imu_data", o.imu_data_path},
                     {"corners", o.corners_path},    {"imu_read", imu_read},
                     {"imu_non_finite_skipped", imu_report.skipped_non_finite_lines.size()},
                     {"frames_read", input.frames.size()}, {"corners_read", corner_rows}};
  if (o.cams_dir) {
    report["input"]["cams_dir"] = *o.cams_dir;
    report["input"]["detection"] = {{"cached", detection.cached},
                                    {"summary", detection.summary_lines},
                                    {"images", detection.images},
                                    {"threads", detection.threads},
                                    {"seconds", detection.seconds}};
  }
  report["output"] = o.out_path;
  report["options"] = calibration_options_json(options);
  report["result"] = calibration_result_json(result);
  OutputSet outputs;
  io::write_kalibr_camchain_imucam(outputs.add(o.out_path), calibrated_chain, calibrations);
  if (o.report_json_path) outputs.add(*o.report_json_path) << report.dump(2) << "\n";
  if (o.plot_dir) write_calibration_plots(*o.plot_dir, report, result, options.pixel_sigma_px);
  outputs.commit();
  if (o.quiet) return;
  std::ostringstream text;
  if (o.cams_dir && detection.cached) {
    text << "detections: read from the cache " << o.corners_path
         << " (the target, cameras and images are those it was detected from; --redetect detects again)\n";
  } else if (o.cams_dir) {
    text << "detections: " << detection.images << " images in " << fixed(detection.seconds, 3) << " s ("
         << fixed(detection.seconds > 0.0 ? double(detection.images) / detection.seconds : 0.0, 1) << " frames/s, "
         << detection.threads << " threads), cached in " << o.corners_path << "\n";
  }
  for (const std::string& line : detection.summary_lines) text << "  " << line << "\n";
  text << text_report(o, result, imu_read, imu_report, corner_rows) << "wrote " << o.out_path << "\n";
  if (o.report_json_path) text << "wrote " << *o.report_json_path << "\n";
  if (o.plot_dir) text << "figures: " << *o.plot_dir << "/{reprojection_time,reprojection_image,imu}.png\n";
  std::cout << text.str();
  std::cout.flush();
  if (!std::cout) throw io::FileError("writing to standard output failed; the report is incomplete");
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto o = std::make_shared<CalibrateCommandOptions>();
  const CameraImuCalibrationOptions defaults;
  CLI::App* cal = app.add_subcommand(
      "calibrate",
      "Camera-IMU calibration: T_cam_imu and timeshift_cam_imu of every camera, with their posterior sigma, from "
      "target corners and an IMU recording (Kalibr files in, Kalibr camchain-imucam.yaml out)");
  cal->add_option("--target", o->target_path, "the calibration target, Kalibr target yaml (aprilgrid or checkerboard)")
      ->type_name("aprilgrid.yaml")
      ->required();
  cal->add_option("--cams", o->cams_path,
                  "the cameras' intrinsics, Kalibr camchain.yaml (camera_model, intrinsics, distortion_model, "
                  "distortion_coeffs, resolution); extrinsics in it are not used as start values")
      ->type_name("camchain.yaml")
      ->required();
  cal->add_option("--imu", o->imu_noise_path,
                  "the IMU noise model, Kalibr imu.yaml (or EuRoC sensor.yaml; its T_BS is not used)")
      ->type_name("imu.yaml")
      ->required();
  cal->add_option("--imu-data", o->imu_data_path,
                  "the IMU measurements (--imu-format; default EuRoC/ASL imu0 CSV); with --cams-dir default "
                  "its imu0/data.csv")
      ->type_name("imu0.csv");
  CLI::Option* corners =
      cal->add_option("--corners", o->corners_path,
                      "detected target corners: CSV 'timestamp_ns,camera,corner_id,u,v' (camera clock, camchain "
                      "index, Kalibr corner id, pixel with the top-left pixel centre at (0, 0)), as `liespline "
                      "detect` writes them")
          ->type_name("corners.csv");
  CLI::Option* cams_dir =
      cal->add_option("--cams-dir", o->cams_dir,
                      "instead of --corners: the recording's ASL folder (cam0 .. camN-1 of --cams, each camN/data.csv "
                      "and camN/data/*.png); its AprilGrid corners are detected as `liespline detect` does and "
                      "cached beside --out (OUT_STEM.corners.csv), so a rerun on the same images skips the detection")
          ->type_name("mav0")
          ->excludes(corners);
  cal->add_flag("--redetect", o->redetect, "--cams-dir: detect the images even when the cache is current")
      ->needs(cams_dir);
  cal->add_option("--detect-threads", o->detect_threads,
                  "--cams-dir: detection threads, one detector each (default: the hardware's threads)")
      ->check(integer_in(1, 1024))
      ->needs(cams_dir)
      ->capture_default_str();
  add_imu_reader_options(cal, o->files,
                         "rows with nan or inf in the IMU file: error, or skip (left out and counted in the report)");
  cal->add_option("--out", o->out_path,
                  std::string("the calibration, Kalibr camchain-imucam.yaml (the input chain with T_cam_imu, "
                              "timeshift_cam_imu and T_cn_cnm1); ") +
                      kOutputFileHelp)
      ->type_name("FILE")
      ->required();
  cal->add_option("--report-json", o->report_json_path, "also write the report as JSON to FILE (like --out)")
      ->type_name("FILE");
  cal->add_option("--plot", o->plot_dir,
                  "write PNG figures (reprojection errors over time and over the image per camera, IMU residuals "
                  "and biases) and their data to DIR, drawn by /usr/bin/python3 with matplotlib (created if needed)")
      ->type_name("DIR");
  cal->add_option("--model", o->model,
                  "trajectory: split (R3xSO3, position and rotation splines on shared knots) or se3 (joint SE3 spline)")
      ->check(CLI::IsMember({"split", "se3"}))
      ->capture_default_str();
  cal->add_option("--knot-spacing", o->knot_spacing_s,
                  "knot spacing of the IMU trajectory (order " + std::to_string(defaults.order) + ") [s]")
      ->type_name("SECONDS")
      ->check(seconds_duration())
      ->capture_default_str();
  cal->add_option("--pixel-sigma", o->calibration.pixel_sigma_px, "corner noise per pixel axis [px]")
      ->check(positive_number())
      ->capture_default_str();
  add_switch(cal, "--huber", o->calibration.huber, "Huber loss on each corner (off: plain least squares)");
  cal->add_option("--huber-scale", o->calibration.huber_scale,
                  "Huber threshold in units of --pixel-sigma (corners beyond it count linearly)")
      ->check(positive_number())
      ->capture_default_str();
  cal->add_option("--max-time-offset", o->calibration.max_time_offset_s,
                  "bound on |timeshift_cam_imu| of the search and of the solve [s]")
      ->check(positive_number())
      ->capture_default_str();
  cal->add_option("--min-frames", o->calibration.min_frames,
                  "frames with a target pose every camera needs (fewer: an error)")
      ->check(integer_in(2, 1'000'000'000))
      ->capture_default_str();
  add_choice_option(cal, o->calibration.bias_model,
                    "constant (as in the paper's Table 3), or random-walk-spline: linear bias splines with knots every "
                    "--bias-knot-spacing s and the --imu file's random walks as their prior, for biases that drift");
  cal->add_option("--bias-knot-spacing", o->bias_knot_spacing_s, "bias spline knot spacing [s]")
      ->check(seconds_duration())
      ->capture_default_str();
  add_switch(cal, "--estimate-intrinsics", o->calibration.estimate_intrinsics,
             "estimate every camera's intrinsics and distortion too, from the --cams values (written to --out "
             "with their sigma in the report); the target must be seen at varied distances and angles");
  add_choice_option(cal, o->calibration.jacobians,
                    "how the solver gets the Jacobians: analytic (one block per camera frame and per IMU knot "
                    "interval), or autodiff (ceres::Jet through the same residuals, one block per frame and per IMU "
                    "sample: the same solution, several times slower; the reference of demo --calibration's speed-up)");
  add_switch(cal, "--covariance", o->calibration.compute_covariance,
             "the posterior sigma of T_cam_imu, timeshift_cam_imu and estimated intrinsics (ceres::Covariance)");
  cal->add_option("--threads", o->calibration.threads, "Ceres threads")
      ->check(integer_in(1, 1024))
      ->capture_default_str();
  cal->add_option("--max-iterations", o->calibration.max_iterations, "Levenberg-Marquardt iterations (per solve)")
      ->check(integer_in(1, 1'000'000))
      ->capture_default_str();
  cal->add_flag("--quiet", o->quiet, "no progress lines and no text report (errors and warnings are still printed)");
  cal->footer(
      "Conventions (Kalibr's): T_cam_imu maps IMU-frame points into the camera frame; timeshift_cam_imu is\n"
      "t_imu = t_cam + timeshift_cam_imu [s]; T_cn_cnm1 maps camera n-1's frame into camera n's. The world is\n"
      "the target frame; gravity is estimated (|g| = 9.81 m/s^2), with the gyroscope and accelerometer\n"
      "biases (--bias-model); intrinsics are held fixed unless --estimate-intrinsics. In the JSON report\n"
      "quaternions are x, y, z, w and every transform is given as translation, quaternion and 4x4 matrix;\n"
      "sigma of T_cam_imu is of its tangent (rho [m], phi [rad]) at T_cam_imu * Exp(rho, phi). A progress\n"
      "line per solver iteration goes to stderr when it is a terminal (not with --quiet); warnings go to\n"
      "stderr always. With --cams-dir the detection cache is written before the solve (a failed solve is\n"
      "rerun without detecting); the other files are written after it, all or none.");
  cal->callback([o] { run_calibrate(*o); });
}

}  // namespace liespline::cli
