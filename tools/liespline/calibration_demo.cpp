#include "calibration_demo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <iterator>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "liespline/core/errors.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/optimisation/camera_imu_calibration.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"
#include "calibration_recording.hpp"
#include "calibration_report.hpp"
#include "demo_stages.hpp"
#include "image_detection.hpp"
#include "number_checks.hpp"
#include "parallel_jobs.hpp"
#include "rendered_recording.hpp"
#include "simulation_scenario.hpp"
#include "json_values.hpp"
#include "vector_text.hpp"

namespace liespline::cli {
namespace {

using json = nlohmann::ordered_json;
constexpr double kDeg = 180.0 / std::numbers::pi;

/// Every camera's frame rate [Hz]: half TUM-VI's 20 Hz, so that the default run stays short;
/// the corners of 10 frames/s pin T_c_i and τ_c to a fraction of a millimetre and millisecond.
constexpr double kCameraRateHz = 10.0;
/// The corner σ the calibration is told [px]: the detector's accuracy on rendered images
/// (docs/detection.md: ~0.08 px RMS), not the measured RMS, which a real user would not know.
constexpr double kCornerSigmaPx = 0.1;
/// Images rendered before they are detected (and dropped): 256 × 256 KB at 512 × 512.
constexpr std::size_t kImagesPerChunk = 256;
/// A detected corner farther than this from its id's exact projection counts as a wrong id [px].
constexpr double kWrongCornerPx = 1.0;
/// The estimate must lie within this many posterior σ of the truth in every component.
constexpr double kTruthSigmas = 3.0;
/// The autodiff solve must agree with the analytic one to this fraction of the posterior σ.
constexpr double kAgreementSigmas = 0.01;

/// The detected corners against the exact projections (the simulator's frames without noise).
struct DetectionAccuracy {
  std::size_t corners = 0;   ///< detected corners that have an exact projection
  std::size_t expected = 0;  ///< exact projections in the frames the detector accepted
  std::size_t wrong = 0;     ///< farther than kWrongCornerPx from their id's projection
  /// Over the corners not wrong: RMS of |error|, of the error components (the unit of the corner
  /// σ and of the reprojection RMS), largest |error|.
  double rms_px = 0.0, axis_rms_px = 0.0, max_px = 0.0;
};

DetectionAccuracy detection_accuracy(const std::vector<io::CornerFrame>& detected,
                                     const std::vector<io::CornerFrame>& exact) {
  std::map<std::pair<int, TimeNs>, const io::CornerFrame*> by_image;
  for (const io::CornerFrame& frame : exact) by_image[{frame.camera, frame.t_ns}] = &frame;
  DetectionAccuracy a;
  double sum = 0.0;
  for (const io::CornerFrame& frame : detected) {
    const auto found = by_image.find({frame.camera, frame.t_ns});
    if (found == by_image.end()) continue;  // no corner inside the simulator's view limits
    std::map<int, Eigen::Vector2d> truth;
    for (const io::CornerPixel& c : found->second->corners) truth[c.corner_id] = c.pixel;
    a.expected += truth.size();
    for (const io::CornerPixel& c : frame.corners) {
      const auto t = truth.find(c.corner_id);
      // A corner the simulator left out (outside its view limits) may still be drawn: no reference.
      if (t == truth.end()) continue;
      const double error = (c.pixel - t->second).norm();
      ++a.corners;
      if (error > kWrongCornerPx) {
        ++a.wrong;
        continue;
      }
      sum += error * error;
      a.max_px = std::max(a.max_px, error);
    }
  }
  const std::size_t right = a.corners - a.wrong;
  a.rms_px = right > 0 ? std::sqrt(sum / double(right)) : 0.0;
  a.axis_rms_px = a.rms_px / std::sqrt(2.0);
  return a;
}

/// One camera's estimate against the truth, in the tangent of the posterior σ: T_est·Exp(δ) = T_true.
struct CameraComparison {
  Eigen::Matrix<double, 6, 1> error = Eigen::Matrix<double, 6, 1>::Zero();  ///< δ = (ρ [m], φ [rad])
  double time_offset_error_s = 0.0;                                          ///< τ_est − τ_true
  std::optional<Eigen::Matrix<double, 6, 1>> sigma;
  std::optional<double> time_offset_sigma_s;
  /// The largest |component| / σ of the translation, the rotation and τ_c (unset without σ).
  std::optional<double> translation_sigmas, rotation_sigmas, time_offset_sigmas;

  bool within(double sigmas) const {
    return translation_sigmas && rotation_sigmas && time_offset_sigmas && *translation_sigmas <= sigmas &&
           *rotation_sigmas <= sigmas && *time_offset_sigmas <= sigmas;
  }
};

CameraComparison compare(const CalibratedCamera& estimate, const SE3d& true_T_c_i, double true_time_offset_s) {
  CameraComparison c;
  c.error = (estimate.camera_from_imu.inverse() * true_T_c_i).log();
  c.time_offset_error_s = estimate.time_offset_s - true_time_offset_s;
  c.sigma = estimate.camera_from_imu_sigma;
  c.time_offset_sigma_s = estimate.time_offset_sigma_s;
  if (c.sigma) {
    const Eigen::Matrix<double, 6, 1> ratio = c.error.cwiseQuotient(*c.sigma).cwiseAbs();
    c.translation_sigmas = ratio.head<3>().maxCoeff();
    c.rotation_sigmas = ratio.tail<3>().maxCoeff();
  }
  if (c.time_offset_sigma_s) c.time_offset_sigmas = std::abs(c.time_offset_error_s) / *c.time_offset_sigma_s;
  return c;
}

/// The largest difference of the autodiff solve from the analytic one, in the analytic σ.
double difference_in_sigmas(const CameraImuCalibrationResult& autodiff, const CameraImuCalibrationResult& analytic) {
  double largest = 0.0;
  for (std::size_t c = 0; c < analytic.cameras.size(); ++c) {
    const CalibratedCamera &a = analytic.cameras[c], &b = autodiff.cameras[c];
    if (!a.camera_from_imu_sigma || !a.time_offset_sigma_s) return std::nan("");
    const Eigen::Matrix<double, 6, 1> d = (a.camera_from_imu.inverse() * b.camera_from_imu).log();
    largest = std::max(largest, d.cwiseQuotient(*a.camera_from_imu_sigma).cwiseAbs().maxCoeff());
    largest = std::max(largest, std::abs(b.time_offset_s - a.time_offset_s) / *a.time_offset_sigma_s);
  }
  return largest;
}

json comparison_json(const CameraComparison& c) {
  json sigma = nullptr;
  if (c.sigma) sigma = {{"translation_m", vector_json(c.sigma->head<3>())}, {"rotation_rad", vector_json(c.sigma->tail<3>())}};
  return {{"translation_error_m", vector_json(c.error.head<3>())},
          {"rotation_error_rad", vector_json(c.error.tail<3>())},
          {"translation_error_mm", 1e3 * c.error.head<3>().norm()},
          {"rotation_error_deg", kDeg * c.error.tail<3>().norm()},
          {"time_offset_error_ms", 1e3 * c.time_offset_error_s},
          {"sigma", sigma},
          {"time_offset_sigma_ms", c.time_offset_sigma_s ? json(1e3 * *c.time_offset_sigma_s) : json(nullptr)},
          {"translation_error_sigmas", optional_json(c.translation_sigmas)},
          {"rotation_error_sigmas", optional_json(c.rotation_sigmas)},
          {"time_offset_error_sigmas", optional_json(c.time_offset_sigmas)},
          {"within_3_sigma", c.within(kTruthSigmas)}};
}

/// x with two significant digits ("3.5e-08"), for differences near round-off.
std::string two_digits(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2g", x);
  return buffer;
}

/// "2.1 sigma" or "no sigma".
std::string in_sigmas(const std::optional<double>& ratio) {
  return ratio ? fixed(*ratio, 2) + " sigma" : std::string("no sigma");
}

}  // namespace

std::string calibration_demo_footer() {
  return "With --calibration: simulate --calibration --render, detect and calibrate in memory (the same IMU, " +
         fixed(kCameraRateHz, 0) + " frames/s\nper camera, images with noise sigma " +
         shortest(RenderSettings{}.noise_sigma) + " grey levels; the calibration is told " +
         shortest(kCornerSigmaPx) + " px corners, split spline of order " + std::to_string(kCalibrationOrder) +
         ",\n" + fixed(1e3 * ns_to_seconds(CameraImuCalibrationOptions{}.knot_spacing_ns), 0) +
         " ms knots). The autodiff solve (ceres::Jet through the same residuals, one block per frame and per IMU\n"
         "sample) starts where the analytic one does; the speed-up is the ratio of their solve times. The run fails\n"
         "(exit status 1, after the report) when a camera's T_c_i or tau_c is more than " +
         shortest(kTruthSigmas) + " sigma from the truth in some\ncomponent, the calibration warns, a solve does "
         "not converge, the two solves differ by more than " + shortest(kAgreementSigmas) +
         " sigma,\nor a detected corner lies more than " + shortest(kWrongCornerPx) +
         " px from its id's exact projection.";
}

void run_calibration_demo(const CalibrationDemoOptions& o) {
  check_recording_duration(o.duration_s, "--duration", "--calibration");
  if (o.plot_dir) check_output_paths(calibration_plot_output_paths("--plot", *o.plot_dir));
  const DemoStages stage;

  // 1. The recording: the `simulate --calibration` defaults but the rate, exact corners (the
  // reference of the detector; the images carry the noise).
  stage("simulating a stereo calibration recording");
  CalibrationRecordingSettings settings;
  settings.duration_s = o.duration_s;
  settings.camera_rate_hz = kCameraRateHz;
  settings.pixel_sigma_px = 0.0;
  settings.imu_noise = default_imu_noise();
  settings.imu_rate_hz = settings.imu_noise.rate_hz;
  settings.initial_gyroscope_bias = ScenarioSettings{}.initial_gyroscope_bias;
  settings.initial_accelerometer_bias = ScenarioSettings{}.initial_accelerometer_bias;
  settings.seed = o.seed;
  const CalibrationRecording recording = simulate_calibration_recording(settings, recording_target(std::nullopt));
  const auto& simulated = recording.simulated;
  const std::size_t camera_count = simulated.cameras.size();

  // 2.–3. The images, rendered in memory and detected as `detect --cams` does (the homography
  // check on the bearings), a chunk at a time so that a long run does not hold all its images.
  RenderSettings render;
  render.threads = o.threads;
  const std::vector<Exposure> exposures = recording_exposures(recording);
  std::vector<ImageSource> sources;
  for (const Exposure& e : exposures) sources.push_back({std::size_t(e.camera), e.stamp_ns});
  stage("rendering and detecting " + std::to_string(exposures.size()) + " images");
  std::vector<vision::AprilGridDetection> detections;
  double render_s = 0.0, detect_s = 0.0;
  std::vector<vision::GrayImage> images;
  for (std::size_t first = 0; first < exposures.size(); first += kImagesPerChunk) {
    const std::size_t count = std::min(kImagesPerChunk, exposures.size() - first);
    images.assign(count, {});
    const DemoStages::Clock::time_point render_start = DemoStages::Clock::now();
    run_parallel_jobs(count, o.threads,
                      [&](std::size_t k, int) { images[k] = render_exposure(recording, exposures, first + k, render); });
    render_s += DemoStages::seconds_since(render_start);
    const DemoStages::Clock::time_point detect_start = DemoStages::Clock::now();
    std::vector<vision::AprilGridDetection> chunk = detect_images(
        count, recording.options.target, o.threads, [&](std::size_t k) { return images[k]; },
        [&](std::size_t k) -> std::optional<CameraIntrinsics> {
          return recording.camchain.cameras[sources[first + k].camera].intrinsics;
        },
        nullptr);
    detect_s += DemoStages::seconds_since(detect_start);
    std::move(chunk.begin(), chunk.end(), std::back_inserter(detections));
  }
  images.clear();
  const DetectionSummary detected = summarise_detections(detections, sources, camera_count);
  const DetectionAccuracy accuracy = detection_accuracy(detected.frames, simulated.frames);

  // 4. The calibration, twice from the same start.
  CameraImuCalibrationInput input;
  input.frames = detected.frames;
  input.target = recording.options.target;
  for (const io::KalibrCamera& camera : recording.camchain.cameras) input.cameras.push_back({camera.intrinsics, {}, {}});
  input.imu = simulated.imu.measurements;
  input.imu_noise = recording.imu_noise;
  CameraImuCalibrationOptions options;
  options.pixel_sigma_px = kCornerSigmaPx;
  options.threads = o.threads;
  options.keep_corner_errors = o.plot_dir.has_value();
  stage("calibrating with analytic Jacobians");
  const CameraImuCalibrationResult analytic = calibrate_camera_imu(input, options);
  stage("calibrating with automatic differentiation");
  CameraImuCalibrationOptions autodiff_options = options;
  autodiff_options.jacobians = JacobianMode::kAutodiff;
  autodiff_options.compute_covariance = false;  // the same problem: the analytic solve's σ serve both
  autodiff_options.keep_corner_errors = false;
  const CameraImuCalibrationResult autodiff = calibrate_camera_imu(input, autodiff_options);
  const double speed_up = autodiff.solve_time_s / analytic.solve_time_s;
  const double disagreement = difference_in_sigmas(autodiff, analytic);

  // 5. Truth against estimate, and what makes the run a failure.
  std::vector<CameraComparison> comparisons;
  std::vector<std::string> failures;
  for (std::size_t c = 0; c < camera_count; ++c) {
    comparisons.push_back(compare(analytic.cameras[c], simulated.cameras[c].T_c_i,
                                  ns_to_seconds(simulated.cameras[c].time_offset_ns)));
    if (!comparisons.back().within(kTruthSigmas)) {
      failures.push_back("cam" + std::to_string(c) + ": the estimate is not within " + fixed(kTruthSigmas, 0) +
                         " sigma of the truth (translation " + in_sigmas(comparisons.back().translation_sigmas) +
                         ", rotation " + in_sigmas(comparisons.back().rotation_sigmas) + ", time offset " +
                         in_sigmas(comparisons.back().time_offset_sigmas) + ")");
    }
  }
  for (const auto& [name, result] : {std::pair{"analytic", &analytic}, std::pair{"autodiff", &autodiff}}) {
    if (!result->converged) failures.push_back(std::string("the ") + name + " solve did not converge (" + result->termination + ")");
    for (const FitWarning& w : result->warnings) failures.push_back(std::string(name) + " calibration warning: " + w.message);
  }
  if (!(disagreement <= kAgreementSigmas)) {
    failures.push_back("the autodiff calibration differs from the analytic one by " + fixed(disagreement, 4) +
                       " sigma (more than " + fixed(kAgreementSigmas, 2) + ")");
  }
  if (accuracy.wrong > 0) {
    failures.push_back(std::to_string(accuracy.wrong) + " detected corners lie more than " + fixed(kWrongCornerPx, 0) +
                       " px from the projection of their id");
  }

  if (o.plot_dir) {
    stage("writing figures to " + *o.plot_dir);
    json report;
    report["options"] = calibration_options_json(options);
    report["result"] = calibration_result_json(analytic);
    write_calibration_plots(*o.plot_dir, report, analytic, options.pixel_sigma_px);
  }
  const double total_s = stage.elapsed();
  const std::size_t corners = [&] {
    std::size_t n = 0;
    for (const CameraTally& t : detected.cameras) n += std::size_t(t.corners);
    return n;
  }();
  const CameraIntrinsics& camera0 = recording.camchain.cameras.front().intrinsics;

  if (o.json) {
    json j;
    j["demo"] = "calibration";
    j["duration_s"] = o.duration_s;
    j["seed"] = o.seed;
    j["threads"] = o.threads;
    j["recording"] = {{"cameras", camera_count},
                      {"camera_model", std::string(camera_model_name(camera0.kind))},
                      {"resolution", {camera0.width, camera0.height}},
                      {"camera_rate_hz", kCameraRateHz},
                      {"exposures", simulated.exposure_times_ns.size()},
                      {"imu_samples", simulated.imu.measurements.size()},
                      {"imu_rate_hz", recording.imu_noise.rate_hz},
                      {"render_noise_sigma", render.noise_sigma}};
    j["render"] = {{"images", exposures.size()}, {"time_s", render_s}, {"frames_per_s", double(exposures.size()) / render_s}};
    json tallies = json::array();
    for (const CameraTally& t : detected.cameras) {
      tallies.push_back({{"images", t.images},
                         {"accepted", t.accepted},
                         {"too_few_tags", t.too_few_tags},
                         {"inconsistent", t.inconsistent},
                         {"corners", t.corners}});
    }
    j["detection"] = {{"images", detections.size()},
                      {"time_s", detect_s},
                      {"frames_per_s", double(detections.size()) / detect_s},
                      {"cameras", tallies},
                      {"corners", corners},
                      {"corners_compared", accuracy.corners},
                      {"corners_expected", accuracy.expected},
                      {"rms_px", accuracy.rms_px},
                      {"axis_rms_px", accuracy.axis_rms_px},
                      {"max_px", accuracy.max_px},
                      {"wrong_ids", accuracy.wrong}};
    json cameras = json::array();
    for (std::size_t c = 0; c < camera_count; ++c) {
      const CalibratedCamera& estimate = analytic.cameras[c];
      const SE3d& truth = simulated.cameras[c].T_c_i;
      cameras.push_back({{"camera", "cam" + std::to_string(c)},
                         {"true_translation_m", vector_json(truth.translation())},
                         {"estimated_translation_m", vector_json(estimate.camera_from_imu.translation())},
                         {"true_rotation_vector_rad", vector_json(truth.rotation().log())},
                         {"estimated_rotation_vector_rad", vector_json(estimate.camera_from_imu.rotation().log())},
                         {"true_time_offset_ms", 1e3 * ns_to_seconds(simulated.cameras[c].time_offset_ns)},
                         {"estimated_time_offset_ms", 1e3 * estimate.time_offset_s},
                         {"error", comparison_json(comparisons[c])},
                         {"reprojection_rms_px", estimate.reprojection_rms_px},
                         {"frames_used", estimate.frames_used},
                         {"corners", estimate.corners}});
    }
    j["calibration"] = {{"model", std::string(to_name(options.model))},
                        {"order", options.order},
                        {"knot_spacing_s", ns_to_seconds(options.knot_spacing_ns)},
                        {"pixel_sigma_px", options.pixel_sigma_px},
                        {"cameras", cameras}};
    // Each solve as calibrate --report-json's "result".
    j["analytic"] = calibration_result_json(analytic);
    j["autodiff"] = calibration_result_json(autodiff);
    j["speed_up"] = speed_up;
    j["difference_sigmas"] = std::isfinite(disagreement) ? json(disagreement) : json(nullptr);
    j["same_calibration"] = disagreement <= kAgreementSigmas;
    j["recovered"] = failures.empty();
    j["failures"] = failures;
    if (o.plot_dir) j["plots"] = *o.plot_dir;
    j["total_time_s"] = total_s;
    std::cout << j.dump(2) << "\n";
  } else {
    std::ostringstream out;
    out << "liespline demo --calibration: " << camera_count << " cameras ("
        << camera_model_name(camera0.kind) << ", " << camera0.width << "x" << camera0.height << ") at "
        << fixed(kCameraRateHz, 0) << " Hz and an IMU at " << fixed(recording.imu_noise.rate_hz, 0) << " Hz, "
        << fixed(o.duration_s, 1) << " s, seed " << o.seed << " (simulated, no input files)\n"
        << "render:   " << exposures.size() << " images with noise sigma " << fixed(render.noise_sigma, 1)
        << " grey levels in " << fixed(render_s, 2) << " s (" << fixed(double(exposures.size()) / render_s, 1)
        << " frames/s, " << o.threads << " threads)\n"
        << "detect:   " << detections.size() << " images in " << fixed(detect_s, 2) << " s ("
        << fixed(double(detections.size()) / detect_s, 1) << " frames/s, " << o.threads << " threads)\n";
    for (std::size_t c = 0; c < camera_count; ++c) out << "  " << summary_line("cam" + std::to_string(c), detected.cameras[c]) << "\n";
    out << "  corners against the exact projections: RMS " << fixed(accuracy.rms_px, 3) << " px ("
        << fixed(accuracy.axis_rms_px, 3) << " px per axis), max "
        << fixed(accuracy.max_px, 3) << " px over " << accuracy.corners << " corners (" << accuracy.expected
        << " expected in the accepted frames), " << accuracy.wrong << " wrong ids (more than "
        << fixed(kWrongCornerPx, 0) << " px off)\n"
        << "calibrate: " << to_name(options.model) << " spline of order " << options.order << ", knots every "
        << fixed(1e3 * ns_to_seconds(options.knot_spacing_ns), 0) << " ms, corner sigma "
        << fixed(options.pixel_sigma_px, 2) << " px, T_c_i, tau_c, gravity and biases estimated\n";
    for (std::size_t c = 0; c < camera_count; ++c) {
      const CalibratedCamera& estimate = analytic.cameras[c];
      const CameraComparison& k = comparisons[c];
      const SE3d& truth = simulated.cameras[c].T_c_i;
      const auto sigma3 = [&](int first, double scale, int decimals) {
        return k.sigma ? vector_text(scale * Eigen::Vector3d(k.sigma->segment<3>(first)), decimals) : std::string("n/a");
      };
      out << "cam" << c << " (error: T_est * Exp(error) = T_true, in the tangent of the sigma):\n"
          << "  translation [mm]  true " << vector_text(1e3 * truth.translation(), 3) << "  estimated "
          << vector_text(1e3 * estimate.camera_from_imu.translation(), 3) << "\n"
          << "                    error " << vector_text(1e3 * Eigen::Vector3d(k.error.head<3>()), 3) << ", |error| "
          << fixed(1e3 * k.error.head<3>().norm(), 3) << ", sigma " << sigma3(0, 1e3, 3) << ", largest "
          << in_sigmas(k.translation_sigmas) << "\n"
          << "  rotation [deg]    error " << vector_text(kDeg * Eigen::Vector3d(k.error.tail<3>()), 4) << ", |error| "
          << fixed(kDeg * k.error.tail<3>().norm(), 4) << ", sigma " << sigma3(3, kDeg, 4) << ", largest "
          << in_sigmas(k.rotation_sigmas) << "\n"
          << "  tau_c [ms]        true " << fixed(1e3 * ns_to_seconds(simulated.cameras[c].time_offset_ns), 4)
          << ", estimated " << fixed(1e3 * estimate.time_offset_s, 4) << ", error "
          << fixed(1e3 * k.time_offset_error_s, 4) << ", sigma "
          << (k.time_offset_sigma_s ? fixed(1e3 * *k.time_offset_sigma_s, 4) : std::string("n/a")) << ", "
          << in_sigmas(k.time_offset_sigmas) << "\n"
          << "  reprojection RMS  " << fixed(estimate.reprojection_rms_px, 3) << " px over " << estimate.corners
          << " corners in " << estimate.frames_used << " frames\n";
    }
    const auto row = [&](const std::string& label, double a, double b, int decimals) {
      const std::string left = fixed(a, decimals);
      out << "  " << label << std::string(label.size() < 25 ? 25 - label.size() : 0, ' ')
          << std::string(left.size() < 10 ? 10 - left.size() : 0, ' ') << left << "     " << fixed(b, decimals) << "\n";
    };
    out << "\n                              analytic     autodiff\n";
    row("solve time [s]", analytic.solve_time_s, autodiff.solve_time_s, 2);
    row("  Jacobian evaluation", analytic.jacobian_evaluation_time_s, autodiff.jacobian_evaluation_time_s, 2);
    row("  residual evaluation", analytic.residual_evaluation_time_s, autodiff.residual_evaluation_time_s, 2);
    row("  linear solver", analytic.linear_solver_time_s, autodiff.linear_solver_time_s, 2);
    row("iterations", analytic.iterations, autodiff.iterations, 0);
    row("final cost", analytic.final_cost, autodiff.final_cost, 3);
    out << "  (initialisation " << fixed(analytic.initialisation_time_s, 2) << " s, posterior sigma "
        << fixed(analytic.covariance_time_s, 2) << " s, analytic only)\n"
        << "speed-up of the analytic Jacobians over autodiff (solve time): " << fixed(speed_up, 1) << "x\n"
        << "same calibration: " << (disagreement <= kAgreementSigmas ? "yes" : "NO") << " (largest difference "
        << (std::isfinite(disagreement) ? two_digits(disagreement) : std::string("n/a")) << " sigma)\n";
    if (o.plot_dir) out << "figures: " << *o.plot_dir << "/{reprojection_time,reprojection_image,imu}.png\n";
    if (failures.empty()) {
      out << "recovered the truth: every camera within " << fixed(kTruthSigmas, 0)
          << " sigma, no warnings, both solves converged to the same calibration\n";
    } else {
      out << "FAILED to recover the truth:\n";
      for (const std::string& f : failures) out << "  " << f << "\n";
    }
    out << "total run time: " << fixed(total_s, 1) << " s\n";
    std::cout << out.str();
  }
  std::cout.flush();
  if (!std::cout) throw io::FileError("writing to standard output failed; the report is incomplete");
  if (!failures.empty()) {
    std::string what = "demo --calibration did not recover the truth:";
    for (const std::string& f : failures) what += "\n  " + f;
    throw Error(what);
  }
}

}  // namespace liespline::cli
