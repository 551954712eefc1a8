// End-to-end tests of `liespline calibrate`: a simulated recording (`simulate --calibration`)
// calibrated back to its truth within the reported posterior σ, the camchain-imucam.yaml read back
// by the library's reader, the JSON report and the figures, --help showing the library's defaults,
// and each kind of bad input refused with exit status 1 and a message naming the file and value.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdlib>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "liespline/io/corner_observations.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/optimisation/camera_imu_calibration.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"
#include "test_support/cli_fixture.hpp"

namespace liespline {
namespace {

namespace fs = std::filesystem;
using test::on_off;
using test::quoted;
using test::read_text;
using test::shown_default;
using test::shown_number;
using test::split;
using test::write_text;

// Sanitizer and Debug builds (LIESPLINE_SHORT_FITS) run far slower: a 3.5 s recording with every
// fourth corner id (three columns of every row), as test_camera_imu_calibration does, and the
// cameras at 10 Hz; the checks are the same. (At 20 Hz, EndToEnd took 283 s under ASan+UBSan at
// -O0 on the shared 2-core machine.) Release: 6 s at 20 Hz with every corner.
#ifdef LIESPLINE_SHORT_FITS
constexpr const char* kDuration = "3.5";
constexpr const char* kCameraRate = "10";
constexpr int kCornerStride = 4;
#else
constexpr const char* kDuration = "6";
constexpr const char* kCameraRate = "20";
constexpr int kCornerStride = 1;
#endif

/// Runs the tool outside a test (the recording shared by the suite).
class Runner : public test::CliTest {
 public:
  void TestBody() override {}
  using CliTest::run;
  void use(const fs::path& dir) { dir_ = dir; }
};

bool matplotlib_available() { return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0; }

class CliCalibrate : public test::CliTest {
 protected:
  /// One recording for the suite. ctest runs every case in a process of its own (gtest_discover_tests),
  /// so the calibration itself runs once, in EndToEnd, which makes all of its checks on it.
  static void SetUpTestSuite() {
    // Per process: ctest runs the cases in parallel, each making its own copy of the suite's recording.
    shared_ = fs::path(::testing::TempDir()) / ("liespline_cli_calibrate_shared_" + std::to_string(::getpid()));
    fs::remove_all(shared_);
    fs::create_directories(shared_);
    Runner runner;
    runner.use(shared_);
    rec_ = shared_ / "rec";
    simulate_ = runner.run(std::string("simulate --calibration --duration ") + kDuration + " --camera-rate " +
                           kCameraRate + " --seed 3 --out-dir " + quoted(rec_));
    if (simulate_.status != 0) return;
    if (kCornerStride > 1) {
      std::vector<io::CornerFrame> frames = io::read_corner_observations(rec_ / "corners.csv");
      for (io::CornerFrame& f : frames) {
        std::erase_if(f.corners, [](const io::CornerPixel& c) { return c.corner_id % kCornerStride != 0; });
      }
      std::erase_if(frames, [](const io::CornerFrame& f) { return f.corners.empty(); });
      std::ofstream out(rec_ / "corners.csv");
      io::write_corner_observations(out, frames);
    }
  }
  static void TearDownTestSuite() { fs::remove_all(shared_); }

  /// `calibrate` with every input file of recording `rec` (and no output option).
  static std::string inputs(const fs::path& rec, const std::string& corners = "corners.csv",
                            const std::string& cams = "camchain.yaml", const std::string& imu_data = "imu0.csv") {
    return "calibrate --target " + quoted(rec / "aprilgrid.yaml") + " --cams " + quoted(rec / cams) + " --imu " +
           quoted(rec / "imu.yaml") + " --imu-data " + quoted(rec / imu_data) + " --corners " + quoted(rec / corners);
  }

  void SetUp() override {
    CliTest::SetUp();
    ASSERT_EQ(simulate_.status, 0) << simulate_.err;
  }

  /// A copy of the shared recording in this test's directory, to be spoiled.
  fs::path copy_recording() const {
    const fs::path rec = dir_ / "rec";
    fs::create_directories(rec);
    for (const auto& entry : fs::directory_iterator(rec_)) fs::copy_file(entry.path(), rec / entry.path().filename());
    return rec;
  }

  /// Runs calibrate on `rec` expecting exit status 1 and no output file; returns stderr.
  std::string refused(const std::string& arguments) const {
    const fs::path out = dir_ / "out.yaml";
    const test::ToolRun r = run(arguments + " --quiet --out " + quoted(out));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
    return r.err;
  }

  // The checks of EndToEnd, on calibrate_'s outputs in shared_.
  void recovers_the_truth_within_its_posterior_sigma() const;
  void yaml_keeps_the_input_chain_and_adds_the_extrinsics() const;
  void json_report_has_the_result_as_typed_numbers() const;
  void text_report_and_warnings() const;
  void plots_draw_the_corner_errors_of_the_result() const;

  static inline fs::path shared_, rec_;
  static inline test::ToolRun simulate_, calibrate_;
  static inline bool plots_ = false;
};

// ---- the calibration recovers the truth ----

void CliCalibrate::recovers_the_truth_within_its_posterior_sigma() const {
  const io::KalibrCamchain truth = io::read_kalibr_camchain(rec_ / "truth-camchain-imucam.yaml");
  const io::KalibrCamchain ours = io::read_kalibr_camchain(shared_ / "camchain-imucam.yaml");
  const nlohmann::json report = nlohmann::json::parse(read_text(shared_ / "report.json"));
  ASSERT_EQ(ours.cameras.size(), 2u);
  ASSERT_EQ(truth.cameras.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    SCOPED_TRACE("cam" + std::to_string(c));
    ASSERT_TRUE(ours.cameras[c].T_cam_imu && ours.cameras[c].timeshift_cam_imu_ns);
    const SE3d& estimate = ours.cameras[c].T_cam_imu->pose;
    const SE3d& true_pose = truth.cameras[c].T_cam_imu->pose;
    // The error in the tangent the σ are of: T_true = T_est·Exp(δ), δ = (ρ, φ).
    const Eigen::Matrix<double, 6, 1> delta = (estimate.inverse() * true_pose).log();
    const nlohmann::json& camera = report["result"]["cameras"][c];
    ASSERT_TRUE(camera["camera_from_imu_sigma"].is_object()) << camera.dump();
    for (int i = 0; i < 3; ++i) {
      const double sigma_t = camera["camera_from_imu_sigma"]["translation"][i];
      const double sigma_r = camera["camera_from_imu_sigma"]["rotation"][i];
      EXPECT_GT(sigma_t, 0.0);
      EXPECT_GT(sigma_r, 0.0);
      EXPECT_LE(std::abs(delta[i]), 3.0 * sigma_t) << "translation axis " << i;
      EXPECT_LE(std::abs(delta[3 + i]), 3.0 * sigma_r) << "rotation axis " << i;
    }
    // Sane absolute bounds for a few seconds of stereo at 0.5 px: a few mm and a few hundredths of a degree.
    EXPECT_LT(delta.head<3>().norm(), 5e-3);
    EXPECT_LT(delta.tail<3>().norm(), 0.1 * std::numbers::pi / 180.0);
    const double tau_error_s = 1e-9 * static_cast<double>(*ours.cameras[c].timeshift_cam_imu_ns -
                                                          *truth.cameras[c].timeshift_cam_imu_ns);
    const double sigma_tau = camera["time_offset_sigma_s"];
    EXPECT_GT(sigma_tau, 0.0);
    EXPECT_LE(std::abs(tau_error_s), 3.0 * sigma_tau);
    EXPECT_LT(std::abs(tau_error_s), 0.5e-3);
    // The yaml's time shift is the report's, rounded to the nanosecond.
    EXPECT_EQ(*ours.cameras[c].timeshift_cam_imu_ns, seconds_to_ns(camera["time_offset_s"].get<double>()));
    // The simulated corners are Gaussian with σ 0.5 px: the RMS after the fit is close to it.
    EXPECT_GT(camera["reprojection_rms_px"].get<double>(), 0.4);
    EXPECT_LT(camera["reprojection_rms_px"].get<double>(), 0.6);
    EXPECT_GT(camera["frames_used"].get<int>(), 20);
  }
  EXPECT_TRUE(report["result"]["converged"].get<bool>()) << report["result"]["termination"];
}

void CliCalibrate::yaml_keeps_the_input_chain_and_adds_the_extrinsics() const {
  const io::KalibrCamchain input = io::read_kalibr_camchain(rec_ / "camchain.yaml");
  const io::KalibrCamchain ours = io::read_kalibr_camchain(shared_ / "camchain-imucam.yaml");
  ASSERT_EQ(ours.cameras.size(), input.cameras.size());
  for (std::size_t c = 0; c < ours.cameras.size(); ++c) {
    EXPECT_EQ(ours.cameras[c].intrinsics.kind, input.cameras[c].intrinsics.kind);
    EXPECT_EQ(ours.cameras[c].intrinsics.parameters, input.cameras[c].intrinsics.parameters);
    EXPECT_EQ(ours.cameras[c].intrinsics.width, input.cameras[c].intrinsics.width);
    EXPECT_EQ(ours.cameras[c].rostopic, input.cameras[c].rostopic);
    EXPECT_TRUE(ours.cameras[c].T_cam_imu.has_value());
    EXPECT_TRUE(ours.cameras[c].timeshift_cam_imu_ns.has_value());
  }
  EXPECT_FALSE(ours.cameras[0].T_cn_cnm1.has_value());
  ASSERT_TRUE(ours.cameras[1].T_cn_cnm1.has_value());
  const SE3d expected = ours.cameras[1].T_cam_imu->pose * ours.cameras[0].T_cam_imu->pose.inverse();
  EXPECT_LT((ours.cameras[1].T_cn_cnm1->matrix - expected.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

void CliCalibrate::json_report_has_the_result_as_typed_numbers() const {
  const nlohmann::json report = nlohmann::json::parse(read_text(shared_ / "report.json"));
  const io::KalibrCamchain ours = io::read_kalibr_camchain(shared_ / "camchain-imucam.yaml");
  const nlohmann::json& result = report["result"];
  // The default constant biases: no bias splines.
  EXPECT_EQ(report["options"]["bias_model"], "constant");
  EXPECT_TRUE(result["gyroscope_bias_spline"].is_null());
  EXPECT_TRUE(result["accelerometer_bias_spline"].is_null());
  for (const char* key : {"gyroscope_bias", "accelerometer_bias", "gravity"}) {
    ASSERT_TRUE(result[key].is_array()) << key;
    ASSERT_EQ(result[key].size(), 3u) << key;
    for (const auto& v : result[key]) EXPECT_TRUE(v.is_number_float()) << key;
  }
  EXPECT_NEAR(Eigen::Vector3d(result["gravity"][0], result["gravity"][1], result["gravity"][2]).norm(), 9.81, 1e-9);
  for (const char* key : {"gyroscope_normalised_rms", "accelerometer_normalised_rms", "initial_cost", "final_cost",
                          "initialisation_time_s", "solve_time_s", "covariance_time_s"}) {
    EXPECT_TRUE(result[key].is_number_float()) << key;
  }
  for (const char* key : {"iterations", "solves", "imu_samples", "t_min_ns", "t_max_ns", "dt_ns", "num_control_points"}) {
    EXPECT_TRUE(result[key].is_number_integer()) << key;
  }
  EXPECT_EQ(result["dt_ns"].get<std::int64_t>(), CameraImuCalibrationOptions{}.knot_spacing_ns);
  EXPECT_LT(result["final_cost"].get<double>(), result["initial_cost"].get<double>());
  EXPECT_TRUE(result["imu_residual_rms"].is_array());
  EXPECT_TRUE(result["warnings"].is_array());
  EXPECT_TRUE(result["termination"].is_string());
  EXPECT_TRUE(result["converged"].is_boolean());
  EXPECT_EQ(report["options"]["model"], "split");
  ASSERT_EQ(result["cameras"].size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const nlohmann::json& camera = result["cameras"][c];
    for (const char* key : {"frames", "frames_used", "frames_rejected", "frames_outside", "corners", "outliers"}) {
      EXPECT_TRUE(camera[key].is_number_unsigned()) << key;
    }
    EXPECT_EQ(camera["frames"].get<int>(),
              camera["frames_used"].get<int>() + camera["frames_rejected"].get<int>() +
                  camera["frames_outside"].get<int>());
    // The SE3 as translation, quaternion x, y, z, w and 4x4: all three the yaml's T_cam_imu.
    const nlohmann::json& T = camera["camera_from_imu"];
    const Eigen::Matrix4d& yaml = ours.cameras[c].T_cam_imu->matrix;
    const Eigen::Quaterniond q(T["quaternion"][3].get<double>(), T["quaternion"][0].get<double>(),
                               T["quaternion"][1].get<double>(), T["quaternion"][2].get<double>());
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_LT((q.toRotationMatrix() - yaml.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 1e-12);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(T["translation"][i].get<double>(), yaml(i, 3), 1e-15);
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(T["matrix"][r][k].get<double>(), yaml(r, k), 1e-12);
    }
    EXPECT_TRUE(camera["initial_camera_from_imu"]["quaternion"].is_array());
    EXPECT_TRUE(camera["time_offset_sigma_s"].is_number_float());
    EXPECT_TRUE(camera["initial_time_offset_s"].is_number_float());
  }
}

void CliCalibrate::text_report_and_warnings() const {
  const std::string& out = calibrate_.out;
  for (const char* line : {"cam0:\n", "cam1:\n", "  T_cam_imu: rotation ", "sigma of T_cam_imu (tangent",
                           "timeshift_cam_imu [ms]: ", " (1 sigma)", "reprojection rms [px]: ", "frames: ",
                           "gyroscope bias [rad/s]: ", "accelerometer bias [m/s^2]: ", "gravity [m/s^2]",
                           "normalised imu rms: gyroscope ", "solver: ", "cost: initial ", "T_cn_cnm1 (cam0 to cam1)",
                           "wrote "}) {
    EXPECT_NE(out.find(line), std::string::npos) << line << "\n" << out;
  }
  // The report's time shift is the yaml's, in ms.
  const io::KalibrCamchain ours = io::read_kalibr_camchain(shared_ / "camchain-imucam.yaml");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(out, match, std::regex(R"(timeshift_cam_imu \[ms\]: (\S+) \+- )")));
  EXPECT_NEAR(std::stod(match[1]), 1e-6 * static_cast<double>(*ours.cameras[0].timeshift_cam_imu_ns), 1e-4);
  // Every warning of the result, on stderr and in the text report.
  const nlohmann::json report = nlohmann::json::parse(read_text(shared_ / "report.json"));
  for (const auto& w : report["result"]["warnings"]) {
    const std::string message = w["message"];
    EXPECT_NE(calibrate_.err.find("liespline calibrate: warning: " + message), std::string::npos) << calibrate_.err;
    EXPECT_NE(out.find("warning: " + message), std::string::npos);
  }
  // Not a terminal: no progress lines.
  EXPECT_EQ(calibrate_.err.find("iteration "), std::string::npos) << calibrate_.err;
}

void CliCalibrate::plots_draw_the_corner_errors_of_the_result() const {
  if (!plots_) {
    std::cout << "figures not checked: /usr/bin/python3 cannot import matplotlib (apt-get install python3-matplotlib)\n";
    return;
  }
  const fs::path plots = shared_ / "plots";
  for (const char* name : {"reprojection_time.png", "reprojection_image.png", "imu.png"}) {
    const std::string png = read_text(plots / name);
    ASSERT_GT(png.size(), 1000u) << name;
    EXPECT_EQ(png.substr(1, 3), "PNG") << name;
  }
  EXPECT_FALSE(fs::exists(plots / "plots.log"));
  // The corner table holds every corner of the solve; its RMS is the reported one.
  const nlohmann::json report = nlohmann::json::parse(read_text(shared_ / "report.json"));
  const std::vector<std::string> lines = split(read_text(plots / "calibration_corners.csv"), '\n');
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "camera,t_s,corner_id,u,v,error_u,error_v");
  std::vector<double> sum(2, 0.0);
  std::vector<std::size_t> rows(2, 0);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = split(lines[i], ',');
    ASSERT_EQ(cells.size(), 7u) << lines[i];
    const int camera = std::stoi(cells[0]);
    ASSERT_TRUE(camera == 0 || camera == 1);
    const double eu = std::stod(cells[5]), ev = std::stod(cells[6]);
    sum[camera] += eu * eu + ev * ev;
    ++rows[camera];
  }
  for (int c = 0; c < 2; ++c) {
    const nlohmann::json& camera = report["result"]["cameras"][c];
    EXPECT_EQ(rows[c], camera["corners"].get<std::size_t>());
    EXPECT_NEAR(std::sqrt(sum[c] / (2.0 * double(rows[c]))), camera["reprojection_rms_px"].get<double>(), 1e-9);
  }
  EXPECT_NE(calibrate_.out.find("figures: " + plots.string()), std::string::npos) << calibrate_.out;
}


// One calibration of the simulated stereo recording, with every output; each check on it in turn.
TEST_F(CliCalibrate, EndToEnd) {
  plots_ = matplotlib_available();
  calibrate_ = run(inputs(rec_) + " --out " + quoted(shared_ / "camchain-imucam.yaml") + " --report-json " +
                   quoted(shared_ / "report.json") + (plots_ ? " --plot " + quoted(shared_ / "plots") : std::string()));
  ASSERT_EQ(calibrate_.status, 0) << calibrate_.err;
  {
    SCOPED_TRACE("recovers the truth within its posterior sigma");
    recovers_the_truth_within_its_posterior_sigma();
  }
  {
    SCOPED_TRACE("the yaml keeps the input chain and adds the extrinsics");
    yaml_keeps_the_input_chain_and_adds_the_extrinsics();
  }
  {
    SCOPED_TRACE("the JSON report has the result as typed numbers");
    json_report_has_the_result_as_typed_numbers();
  }
  {
    SCOPED_TRACE("text report and warnings");
    text_report_and_warnings();
  }
  {
    SCOPED_TRACE("the figures and the corner errors");
    plots_draw_the_corner_errors_of_the_result();
  }
}

// --bias-model random-walk-spline reaches the library and the reports: the options, the bias
// splines' knots and control points in the JSON report, a line in the text report, the figure. Two
// iterations without the covariance: what is checked is the plumbing (test_camera_imu_calibration
// checks what the splines recover).
TEST_F(CliCalibrate, RandomWalkBiasesAreReportedAsSplines) {
  const fs::path out = dir_ / "out.yaml", report = dir_ / "report.json";
  const bool plots = matplotlib_available();  // the IMU figure draws the splines over time
  const test::ToolRun r = run(inputs(rec_) + " --bias-model random-walk-spline --bias-knot-spacing 0.5 --no-covariance "
                              "--max-iterations 2 --out " + quoted(out) + " --report-json " + quoted(report) +
                              (plots ? " --plot " + quoted(dir_ / "plots") : std::string()));
  ASSERT_EQ(r.status, 0) << r.err;
  if (plots) EXPECT_GT(fs::file_size(dir_ / "plots" / "imu.png"), 10'000u);
  EXPECT_NE(r.out.find("biases: random-walk splines, "), std::string::npos) << r.out;
  const nlohmann::json json = nlohmann::json::parse(read_text(report));
  EXPECT_EQ(json["options"]["bias_model"], "random-walk-spline");
  EXPECT_EQ(json["options"]["bias_knot_spacing_ns"], 500'000'000);
  const TimeNs t_min = json["result"]["t_min_ns"], t_max = json["result"]["t_max_ns"];
  for (const char* sensor : {"gyroscope_bias_spline", "accelerometer_bias_spline"}) {
    const nlohmann::json& spline = json["result"][sensor];
    ASSERT_TRUE(spline.is_object()) << sensor;
    EXPECT_EQ(spline["order"], 2) << sensor;
    EXPECT_EQ(spline["dt_ns"], 500'000'000) << sensor;
    // A linear spline covering the trajectory's interval [t_min, t_max].
    const TimeNs t0 = spline["t0_ns"];
    const auto points = spline["control_points"].size();
    EXPECT_LE(t0, t_min) << sensor;
    EXPECT_GE(t0 + TimeNs(points - 1) * 500'000'000, t_max) << sensor;
    for (const auto& p : spline["control_points"]) EXPECT_EQ(p.size(), 3u) << sensor;
  }
}

// --estimate-intrinsics from a camchain whose intrinsics are off (focal lengths ±2 %, principal
// point 2 px): camchain-imucam.yaml carries the estimate, within 3σ of the truth (the simulated
// camchain), and the reports give every parameter with its σ. (That the estimate moves from a
// start beyond 3σ is test_camera_imu_calibration's check, on a longer recording: on this 6 s one
// a focal length 8 % off distorts the planar poses until camera 1's angular speeds no longer
// determine τ_c, which the initialisation refuses, asking for a start value.)
TEST_F(CliCalibrate, EstimatedIntrinsicsAreWrittenWithTheirSigma) {
  const fs::path rec = copy_recording(), out = dir_ / "out.yaml", report = dir_ / "report.json";
  const io::KalibrCamchain truth = io::read_kalibr_camchain(rec / "camchain.yaml");
  io::KalibrCamchain start = truth;
  for (io::KalibrCamera& camera : start.cameras) {
    ASSERT_EQ(camera.intrinsics.kind, CameraModelKind::kDoubleSphere);  // xi, alpha, fu, fv, pu, pv
    camera.intrinsics.parameters[2] *= 1.02;
    camera.intrinsics.parameters[3] *= 0.98;
    camera.intrinsics.parameters[4] += 2.0;
  }
  {
    std::ofstream file(rec / "camchain-off.yaml");
    io::write_kalibr_camchain(file, start);
  }
  const test::ToolRun r = run(inputs(rec, "corners.csv", "camchain-off.yaml") + " --estimate-intrinsics --out " +
                              quoted(out) + " --report-json " + quoted(report));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("intrinsics (estimated, ds-none): xi "), std::string::npos) << r.out;
  const io::KalibrCamchain ours = io::read_kalibr_camchain(out);
  const nlohmann::json json = nlohmann::json::parse(read_text(report));
  EXPECT_EQ(json["options"]["estimate_intrinsics"], true);
  ASSERT_EQ(ours.cameras.size(), truth.cameras.size());
  for (std::size_t c = 0; c < truth.cameras.size(); ++c) {
    const auto& estimate = ours.cameras[c].intrinsics.parameters;
    const nlohmann::json& intrinsics = json["result"]["cameras"][c]["intrinsics"];
    EXPECT_EQ(intrinsics["camera_model"], "ds");
    ASSERT_EQ(intrinsics["sigma"].size(), estimate.size()) << "camera " << c;
    for (std::size_t i = 0; i < estimate.size(); ++i) {
      const double sigma = intrinsics["sigma"][i].get<double>();
      const double truth_i = truth.cameras[c].intrinsics.parameters[i];
      EXPECT_GT(sigma, 0.0) << "camera " << c << " parameter " << i;
      EXPECT_DOUBLE_EQ(intrinsics["parameters"][i].get<double>(), estimate[i]) << "camera " << c << " parameter " << i;
      // Not on the short recording (3.5 s at 10 Hz, every fourth corner): there the estimate slides
      // along the xi-focal-length ridge (cam0: xi -0.2 -> 0.41, fu 191 -> 336 +- 52 px, alpha 5.3
      // sigma off), which the warnings below must then say; the 6 s recording at 20 Hz with every
      // corner is within 3σ, without them.
      if (kCornerStride == 1) EXPECT_LE(std::abs(estimate[i] - truth_i), 3.0 * sigma) << "camera " << c << " parameter " << i;
    }
    // The intrinsics in pixels: 0.60-0.66 px at worst on the 6 s recording, 2.0-2.2 px on the short one.
    const nlohmann::json& pixel = intrinsics["pixel_sigma"];
    ASSERT_TRUE(pixel.is_object()) << intrinsics.dump();
    const bool undetermined = pixel["max_px"].get<double>() > kIntrinsicsPixelSigmaLimitPx;
    EXPECT_EQ(undetermined, kCornerStride > 1) << pixel.dump();
    const std::string warning = "liespline calibrate: warning: camera " + std::to_string(c) +
                                ": the recording does not determine the intrinsics";
    EXPECT_EQ(r.err.find(warning) != std::string::npos, undetermined) << r.err;
    EXPECT_NE(r.out.find("intrinsics in pixels: a camera-frame direction lands within "), std::string::npos) << r.out;
  }
}

// One more solve (without the covariance) for two checks: a corner sigma 5x below the corners'
// 0.5 px gives the result a warning per camera, printed on stderr with --quiet too; and when the
// figures cannot be drawn (after the solve), none of the outputs is written.
TEST_F(CliCalibrate, WarningsWithQuietAndFailedPlotsWriteNothing) {
  const fs::path out = dir_ / "out.yaml", report = dir_ / "report.json";
  ::setenv("LIESPLINE_PYTHON", "/nonexistent/python3", 1);
  // A σ 10× too small gives an RMS of ~10σ from the first iterations on: three are enough.
  const test::ToolRun r = run(inputs(rec_) + " --pixel-sigma 0.1 --no-covariance --max-iterations 3 --quiet --out " +
                              quoted(out) + " --report-json " +
                              quoted(report) + " --plot " + quoted(dir_ / "plots"));
  ::unsetenv("LIESPLINE_PYTHON");
  for (const char* camera : {"camera 0", "camera 1"}) {
    EXPECT_NE(r.err.find(std::string("liespline calibrate: warning: ") + camera + ": reprojection RMS "),
              std::string::npos)
        << r.err;
  }
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("cannot draw the figures"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(report));
}

// ---- --help ----

TEST_F(CliCalibrate, HelpShowsTheLibrarysDefaults) {
  const test::ToolRun r = run("calibrate --help");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string& help = r.out;
  const CameraImuCalibrationOptions defaults;
  EXPECT_EQ(shown_default(help, "--model"), "split");
  EXPECT_EQ(defaults.model, TrajectoryModel::kSplit);
  EXPECT_DOUBLE_EQ(shown_number(help, "--knot-spacing"), ns_to_seconds(defaults.knot_spacing_ns));
  EXPECT_EQ(shown_default(help, "--bias-model"), to_name(defaults.bias_model));
  EXPECT_DOUBLE_EQ(shown_number(help, "--bias-knot-spacing"), ns_to_seconds(defaults.bias_knot_spacing_ns));
  EXPECT_DOUBLE_EQ(shown_number(help, "--pixel-sigma"), defaults.pixel_sigma_px);
  EXPECT_EQ(shown_default(help, "--huber"), on_off(defaults.huber));
  EXPECT_DOUBLE_EQ(shown_number(help, "--huber-scale"), defaults.huber_scale);
  EXPECT_DOUBLE_EQ(shown_number(help, "--max-time-offset"), defaults.max_time_offset_s);
  EXPECT_EQ(shown_number(help, "--min-frames"), defaults.min_frames);
  EXPECT_EQ(shown_default(help, "--covariance"), on_off(defaults.compute_covariance));
  EXPECT_EQ(shown_default(help, "--estimate-intrinsics"), on_off(defaults.estimate_intrinsics));
  EXPECT_EQ(shown_default(help, "--jacobians"), to_name(defaults.jacobians));
  EXPECT_EQ(shown_number(help, "--threads"), defaults.threads);
  EXPECT_EQ(shown_number(help, "--max-iterations"), defaults.max_iterations);
  EXPECT_NE(help.find("--no-huber"), std::string::npos);
  EXPECT_NE(help.find("t_imu = t_cam + timeshift_cam_imu"), std::string::npos);
  EXPECT_EQ(shown_number(help, "--detect-threads"), std::max(1, int(std::thread::hardware_concurrency())));
  for (const char* option : {"--target", "--cams", "--imu ", "--imu-data", "--corners", "--cams-dir", "--redetect",
                             "--out", "--report-json", "--plot", "--quiet"}) {
    EXPECT_NE(help.find(option), std::string::npos) << option;
  }
}

TEST_F(CliCalibrate, MissingRequiredOptionIsAUsageError) {
  const test::ToolRun r = run("calibrate --target a.yaml --cams b.yaml --imu c.yaml --imu-data d.csv --out e.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--corners"), std::string::npos) << r.err;
}

// ---- bad input: exit status 1, a message naming the file, line and value ----

/// `text` with the first occurrence of `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The 1-based line of `text` on which `what` first occurs.
int line_of(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  return at == std::string::npos ? -1 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

TEST_F(CliCalibrate, CamchainWithAMissingKey) {
  const fs::path rec = copy_recording();
  const std::string chain = read_text(rec / "camchain.yaml");
  const std::size_t cam1 = chain.find("cam1:");
  ASSERT_NE(cam1, std::string::npos);
  const std::size_t resolution = chain.find("  resolution:", cam1);
  ASSERT_NE(resolution, std::string::npos);
  std::string broken = chain;
  broken.erase(resolution, chain.find('\n', resolution) + 1 - resolution);
  write_text(rec / "camchain.yaml", broken);
  const std::string err = refused(inputs(rec));
  EXPECT_NE(err.find((rec / "camchain.yaml").string()), std::string::npos) << err;
  EXPECT_NE(err.find("resolution"), std::string::npos) << err;
  EXPECT_NE(err.find("cam1"), std::string::npos) << err;
}

TEST_F(CliCalibrate, CamchainWithAnUnknownCameraModel) {
  const fs::path rec = copy_recording();
  const std::string chain = read_text(rec / "camchain.yaml");
  const std::string broken = replaced(chain, "camera_model: ds", "camera_model: fisheye");
  write_text(rec / "camchain.yaml", broken);
  const std::string err = refused(inputs(rec));
  EXPECT_NE(err.find((rec / "camchain.yaml").string() + ":" + std::to_string(line_of(broken, "fisheye"))),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("fisheye"), std::string::npos) << err;
  EXPECT_NE(err.find("pinhole"), std::string::npos) << err;  // the valid models are listed
}

TEST_F(CliCalibrate, CamchainWithTheWrongNumberOfDistortionCoefficients) {
  const fs::path rec = copy_recording();
  const std::string chain = read_text(rec / "camchain.yaml");
  const std::string broken = replaced(chain, "distortion_coeffs: []", "distortion_coeffs: [0.1, 0.2]");
  write_text(rec / "camchain.yaml", broken);
  const std::string err = refused(inputs(rec));
  EXPECT_NE(err.find((rec / "camchain.yaml").string() + ":" + std::to_string(line_of(broken, "[0.1, 0.2]"))),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("distortion_coeffs"), std::string::npos) << err;
  EXPECT_NE(err.find("2"), std::string::npos) << err;
}

/// corners.csv with one more row, for camera 0 at the time of the first row (line 3 of the file).
fs::path corners_with_row(const fs::path& rec, const std::string& corner_id, const std::string& u,
                          const std::string& v, int* line) {
  const std::vector<std::string> lines = split(read_text(rec / "corners.csv"), '\n');
  const std::vector<std::string> first = split(lines.at(1), ',');
  std::string text = lines[0] + "\n" + lines[1] + "\n" + first[0] + ",0," + corner_id + "," + u + "," + v + "\n";
  *line = 3;
  for (std::size_t i = 2; i < lines.size(); ++i) text += lines[i] + "\n";
  write_text(rec / "spoiled.csv", text);
  return rec / "spoiled.csv";
}

TEST_F(CliCalibrate, CornerIdOffTheTarget) {
  const fs::path rec = copy_recording();
  int line = 0;
  const fs::path corners = corners_with_row(rec, "144", "100", "100", &line);  // 6x6 AprilGrid: ids 0..143
  const std::string err = refused(inputs(rec, "spoiled.csv"));
  EXPECT_NE(err.find(corners.string() + ":" + std::to_string(line)), std::string::npos) << err;
  EXPECT_NE(err.find("144"), std::string::npos) << err;
  EXPECT_NE(err.find("143"), std::string::npos) << err;
}

TEST_F(CliCalibrate, CornerOutsideTheImage) {
  const fs::path rec = copy_recording();
  int line = 0;
  const fs::path corners = corners_with_row(rec, "143", "512.25", "100", &line);  // 512 px wide: u <= 511.5
  const std::string err = refused(inputs(rec, "spoiled.csv"));
  EXPECT_NE(err.find(corners.string() + ":" + std::to_string(line)), std::string::npos) << err;
  EXPECT_NE(err.find("512.25"), std::string::npos) << err;
  EXPECT_NE(err.find("511.5"), std::string::npos) << err;  // the valid range
}

TEST_F(CliCalibrate, CameraWithTooFewFrames) {
  const fs::path rec = copy_recording();
  std::vector<io::CornerFrame> frames = io::read_corner_observations(rec / "corners.csv");
  int kept = 0;
  std::erase_if(frames, [&](const io::CornerFrame& f) { return f.camera == 1 && ++kept > 5; });
  {
    std::ofstream out(rec / "few.csv");
    io::write_corner_observations(out, frames);
  }
  const std::string err = refused(inputs(rec, "few.csv"));
  EXPECT_NE(err.find("camera 1 has 5 usable frames"), std::string::npos) << err;
  EXPECT_NE(err.find("at least " + std::to_string(CameraImuCalibrationOptions{}.min_frames)), std::string::npos) << err;
  EXPECT_NE(err.find((rec / "few.csv").string()), std::string::npos) << err;
}

TEST_F(CliCalibrate, ImuThatDoesNotCoverTheFrames) {
  const fs::path rec = copy_recording();
  const std::vector<std::string> lines = split(read_text(rec / "imu0.csv"), '\n');
  std::string text;
  for (std::size_t i = 0; i < lines.size() / 2; ++i) text += lines[i] + "\n";
  write_text(rec / "short_imu.csv", text);
  const std::string err = refused(inputs(rec, "corners.csv", "camchain.yaml", "short_imu.csv"));
  EXPECT_NE(err.find("do not cover camera"), std::string::npos) << err;
  EXPECT_NE(err.find((rec / "short_imu.csv").string()), std::string::npos) << err;
}

TEST_F(CliCalibrate, MissingInputFileIsNamed) {
  const std::string err = refused(inputs(rec_, "no-such-corners.csv"));
  EXPECT_NE(err.find("no-such-corners.csv"), std::string::npos) << err;
}

// Output paths are checked before anything is read: the inputs here do not even exist.
TEST_F(CliCalibrate, UnwritableOutputsFailBeforeTheWork) {
  const std::string missing_inputs =
      "calibrate --target none.yaml --cams none.yaml --imu none.yaml --imu-data none.csv --corners none.csv --quiet";
  struct Case {
    std::string arguments, message;
  };
  write_text(dir_ / "a_file", "x");
  const std::vector<Case> cases = {
      {" --out " + quoted(dir_ / "no" / "such" / "dir" / "out.yaml"), "--out: cannot write"},
      {" --out " + quoted(dir_), "--out: cannot write"},
      {" --out " + quoted(dir_ / "ok.yaml") + " --report-json " + quoted(dir_ / "missing" / "r.json"),
       "--report-json: cannot write"},
      {" --out " + quoted(dir_ / "ok.yaml") + " --plot " + quoted(dir_ / "a_file"), "--plot: cannot write"},
  };
  for (const Case& c : cases) {
    const test::ToolRun r = run(missing_inputs + c.arguments);
    EXPECT_EQ(r.status, 1) << c.arguments;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.arguments << "\n" << r.err;
    EXPECT_EQ(r.err.find("none."), std::string::npos) << r.err;  // no input was opened
  }
  EXPECT_FALSE(fs::exists(dir_ / "ok.yaml"));
}

}  // namespace
}  // namespace liespline
