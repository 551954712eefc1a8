// `liespline demo`: its printed accuracy against bounds derived from the simulated noise, the
// agreement of its two fits, the figures (skipped without matplotlib), and bad options.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support/cli_fixture.hpp"

namespace liespline {
namespace {

using test::quoted;
using test::read_text;
using test::ToolRun;
namespace fs = std::filesystem;

using Demo = test::CliTest;

// Sanitizer and unoptimised builds (LIESPLINE_SHORT_FITS, tests/CMakeLists.txt) run shorter
// demos: the bounds below scale with the run (they are per-sample averages), so they hold for both.
#ifdef LIESPLINE_SHORT_FITS
constexpr double kDuration = 4.0;
constexpr const char* kShortDuration = "2";
#else
constexpr double kDuration = 20.0;
constexpr const char* kShortDuration = "4";
#endif

double norm3(const nlohmann::json& v) {
  return std::sqrt(v[0].get<double>() * v[0].get<double>() + v[1].get<double>() * v[1].get<double>() +
                   v[2].get<double>() * v[2].get<double>());
}

// The accuracy bounds, from the simulated noise (the demo prints all of it in its JSON):
//
// * Position. The ground truth lies in the fitted model (the same order-4 split spline on the same
//   knots), so the fit errs by noise alone. A least-squares fit of p parameters per axis to M pose
//   samples of per-axis σ_p has a mean error variance over the samples of σ_p²·trace(H)/M =
//   σ_p²·p/M (H the hat matrix, trace(H) = p). Adding the IMU only lowers it (more information in
//   a linear-Gaussian estimate never raises the variance). With p = N_cp control points and
//   M = N_poses, the 3D RMS error is at most √3·σ_p·√(N_cp/N_poses); the sample RMS over the run
//   fluctuates by ~1/√N_cp around its expectation, so 1.5× that is a bound a correct fit fails
//   with negligible probability.
// * Orientation: the same argument with σ_R.
// * Gyroscope bias: a constant fitted to N_imu gyro samples of per-axis σ_g has an error of
//   σ_g/√N_imu per axis, while the true bias wanders as a random walk of density σ_bg: its RMS
//   deviation from the run's mean is σ_bg·√(T/6) per axis. The bound is 5× the root-sum-square of
//   both, in 3D (√3).
// * Accelerometer bias likewise with σ_a, σ_ba, plus the coupling with gravity: a tilt error δθ of
//   the gravity estimate appears as |g|·δθ of bias; δθ is bounded below, so the bound adds |g|·δθ.
// * Gravity direction: the accelerometer bias and gravity are separable only through the motion's
//   rotations; a bias error of b shifts the direction by at most b/|g|. Bounded by the accelerometer
//   bias's noise and walk terms over |g| (5×).
TEST_F(Demo, AccuracyIsWithinTheNoiseBoundsAndBothFitsAgree) {
  const ToolRun r = run("demo --json --duration " + std::to_string(kDuration));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double sigma_p = j["poses"]["position_sigma_m"], sigma_r = j["poses"]["rotation_sigma_rad"];
  const double n_poses = j["poses"]["samples"], n_imu = j["imu"]["samples"], n_cp = j["fit"]["control_points"];
  const double sigma_g = j["imu"]["gyroscope_sigma"], sigma_a = j["imu"]["accelerometer_sigma"];
  const double walk_g = j["imu"]["gyroscope_random_walk"], walk_a = j["imu"]["accelerometer_random_walk"];
  const double T = j["duration_s"], g = norm3(j["true_gravity"]);
  EXPECT_NEAR(T, kDuration, 0.05);
  EXPECT_EQ(n_imu, std::round(T * 200.0) + 1);  // 200 Hz, both ends
  EXPECT_EQ(n_poses, std::round(T * 100.0) + 1);

  const double position_bound = 1.5 * std::sqrt(3.0) * sigma_p * std::sqrt(n_cp / n_poses);
  const double rotation_bound = 1.5 * std::sqrt(3.0) * sigma_r * std::sqrt(n_cp / n_poses);
  const auto rss = [](double a, double b) { return std::sqrt(a * a + b * b); };
  const double gyro_bias_bound = 5.0 * std::sqrt(3.0) * rss(sigma_g / std::sqrt(n_imu), walk_g * std::sqrt(T / 6.0));
  const double accel_terms = 5.0 * std::sqrt(3.0) * rss(sigma_a / std::sqrt(n_imu), walk_a * std::sqrt(T / 6.0));
  const double gravity_bound = accel_terms / g;
  const double accel_bias_bound = accel_terms + g * gravity_bound;
  for (const char* name : {"analytic", "autodiff"}) {
    SCOPED_TRACE(name);
    const auto& f = j[name];
    const auto& report = f["report"];  // report_to_json's object, as in fit --report-json
    EXPECT_TRUE(report["converged"].get<bool>());
    EXPECT_GT(report["iterations"].get<int>(), 0);
    EXPECT_GT(report["solve_time_s"].get<double>(), 0.0);
    EXPECT_GT(report["solve_times"]["jacobian_evaluation_s"].get<double>(), 0.0);
    EXPECT_EQ(report["order"], 4);
    EXPECT_LT(f["position_rms_m"].get<double>(), position_bound);
    EXPECT_LT(f["orientation_rms_rad"].get<double>(), rotation_bound);
    EXPECT_LT(f["gyroscope_bias_error"].get<double>(), gyro_bias_bound);
    EXPECT_LT(f["accelerometer_bias_error"].get<double>(), accel_bias_bound);
    EXPECT_LT(f["gravity_angle_error_rad"].get<double>(), gravity_bound);
    // Not vacuous: the errors are those of a noisy fit, not of a copy of the truth.
    EXPECT_GT(f["position_rms_m"].get<double>(), 1e-3 * position_bound);
  }
  // Same problem, same start, different Jacobian code: the solutions agree to the solver tolerance.
  EXPECT_LT(j["fits_agree"]["position_max_m"].get<double>(), 1e-3 * sigma_p);
  EXPECT_LT(j["fits_agree"]["orientation_max_rad"].get<double>(), 1e-3 * sigma_r);
  EXPECT_TRUE(std::isfinite(j["speed_up"].get<double>()));
  EXPECT_GT(j["speed_up"].get<double>(), 0.0);  // its value is measured by bench/, not asserted here
}

TEST_F(Demo, TextReportHasEveryItem) {
  const ToolRun r = run(std::string("demo --trajectory drone --duration ") + kShortDuration + " --seed 3");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const std::string& item : std::vector<std::string>{
           std::string("liespline demo: drone motion, ") + kShortDuration + ".0 s, seed 3", "analytic     autodiff",
                                 "solve time [s]", "Jacobian evaluation", "linear solver",
                                 "position RMS error [mm]", "orientation RMS [mrad]",
                                 "speed-up of the analytic Jacobians over autodiff", "gyroscope [rad/s]",
                                 "accelerometer [m/s^2]", "estimated", "true", "gravity [m/s^2]", "total run time"}) {
    EXPECT_NE(r.out.find(item), std::string::npos) << "lacks: " << item << "\n" << r.out;
  }
}

bool matplotlib_available() { return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0; }

TEST_F(Demo, PlotsArePngFiguresWithData) {
  if (!matplotlib_available()) GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib (apt-get install python3-matplotlib)";
  const fs::path plots = dir_ / "plots";
  const ToolRun r = run(std::string("demo --duration ") + kShortDuration + " --plot " + quoted(plots));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("figures: " + plots.string()), std::string::npos) << r.out;
  for (const std::string name : {"gyroscope.png", "accelerometer.png", "position.png", "residuals.png"}) {
    SCOPED_TRACE(name);
    const std::string png = read_text(plots / name);
    ASSERT_GT(png.size(), 20'000u);  // a figure with curves, not an empty canvas
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  }
  for (const std::string name : {"demo_imu.csv", "demo_poses.csv", "demo_sigmas.csv"}) {
    EXPECT_GT(read_text(plots / name).size(), 10u) << name;
  }
  EXPECT_FALSE(fs::exists(plots / "plots.log"));  // removed on success
}

TEST_F(Demo, BadOptionsAndAMissingPlotter) {
  const auto expect_rejected = [&](const std::string& args, int status, const std::string& fragment) {
    const ToolRun r = run("demo " + args);
    EXPECT_EQ(r.status, status) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\nstderr: " << r.err << "\nlacks: " << fragment;
  };
  expect_rejected("--duration 0", 2, "--duration: 0 is invalid; it must be finite and > 0");
  expect_rejected("--trajectory car", 2, "car");
  expect_rejected("--position-sigma 0", 2, "--position-sigma: 0 is invalid");
  expect_rejected("--knot-spacing -1", 2, "--knot-spacing: -1 is invalid");
  expect_rejected("--threads 0", 2, "--threads: 0 is invalid");
  expect_rejected("--seed -1", 2, "--seed: -1 is invalid");
  // Without a working Python the figures fail with a hint, exit status 1.
  const std::string command = "LIESPLINE_PYTHON=/nonexistent/python3 " + quoted(fs::path(LIESPLINE_CLI_PATH)) +
                              " demo --duration 1 --plot " + quoted(dir_ / "q") + " >/dev/null 2>" + quoted(dir_ / "err");
  const int raw = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  const std::string err = read_text(dir_ / "err");
  EXPECT_NE(err.find("cannot draw the figures: cannot run /nonexistent/python3"), std::string::npos) << err;
  EXPECT_NE(err.find("python3-matplotlib"), std::string::npos) << err;
}

// ---- demo --calibration ----

// Release only: under the sanitizers at -O0 (LIESPLINE_SHORT_FITS) rendering, detection and above
// all the autodiff calibration of even a few seconds take many minutes (test_camera_imu_calibration
// and test_cli_simulate_render cover the pieces there).
#ifdef LIESPLINE_SHORT_FITS
constexpr bool kCalibrationRuns = false;
#else
constexpr bool kCalibrationRuns = true;
#endif
constexpr const char* kSkipCalibration = "demo --calibration's run: in the Release suite only (LIESPLINE_SHORT_FITS)";

/// δ per tangent component against 3σ, and τ_c, from the JSON's errors and σ.
void expect_within_three_sigma(const nlohmann::json& camera) {
  const nlohmann::json& e = camera["error"];
  ASSERT_TRUE(e["sigma"].is_object()) << camera.dump(2);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(std::abs(e["translation_error_m"][i].get<double>()), 3.0 * e["sigma"]["translation_m"][i].get<double>()) << i;
    EXPECT_LE(std::abs(e["rotation_error_rad"][i].get<double>()), 3.0 * e["sigma"]["rotation_rad"][i].get<double>()) << i;
  }
  EXPECT_LE(std::abs(e["time_offset_error_ms"].get<double>()), 3.0 * e["time_offset_sigma_ms"].get<double>());
  // Not vacuous: an estimate from noisy corners, not the truth copied.
  EXPECT_GT(e["translation_error_mm"].get<double>(), 0.0);
  // The σ of a few seconds of stereo corners: below a millimetre, a tenth of a degree, a millisecond.
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(e["sigma"]["translation_m"][i].get<double>(), 1e-3) << i;
    EXPECT_LT(e["sigma"]["rotation_rad"][i].get<double>(), 0.1 * std::numbers::pi / 180.0) << i;
  }
  EXPECT_LT(e["time_offset_sigma_ms"].get<double>(), 1.0);
}

TEST_F(Demo, CalibrationRecoversTheTruthWithinThreeSigma) {
  if (!kCalibrationRuns) GTEST_SKIP() << kSkipCalibration;
  const ToolRun r = run("demo --calibration --json --duration 4 --seed 2");
  ASSERT_EQ(r.status, 0) << r.err << "\n" << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["recovered"].get<bool>()) << j["failures"].dump();
  EXPECT_TRUE(j["failures"].empty());
  EXPECT_EQ(j["recording"]["cameras"], 2);
  EXPECT_EQ(j["recording"]["camera_model"], "ds");
  // Every exposure of both cameras rendered and detected.
  const std::size_t images = 2 * j["recording"]["exposures"].get<std::size_t>();
  EXPECT_EQ(j["render"]["images"], images);
  EXPECT_EQ(j["detection"]["images"], images);
  EXPECT_GT(j["detection"]["frames_per_s"].get<double>(), 0.0);
  // The detector against the exact projections (docs/detection.md: ~0.08 px RMS, no wrong ids).
  EXPECT_EQ(j["detection"]["wrong_ids"], 0);
  EXPECT_GT(j["detection"]["rms_px"].get<double>(), 0.0);
  EXPECT_LT(j["detection"]["rms_px"].get<double>(), 0.2);
  EXPECT_GT(j["detection"]["corners_compared"].get<double>(), 0.8 * j["detection"]["corners_expected"].get<double>());
  const auto& cameras = j["calibration"]["cameras"];
  ASSERT_EQ(cameras.size(), 2u);
  for (const auto& camera : cameras) {
    SCOPED_TRACE(camera["camera"].get<std::string>());
    expect_within_three_sigma(camera);
    EXPECT_GT(camera["corners"].get<int>(), 1000);
    EXPECT_LT(camera["reprojection_rms_px"].get<double>(), 0.2);
  }
  for (const char* solve : {"analytic", "autodiff"}) {
    SCOPED_TRACE(solve);
    EXPECT_TRUE(j[solve]["converged"].get<bool>());
    EXPECT_GT(j[solve]["solve_time_s"].get<double>(), 0.0);
  }
  EXPECT_NEAR(j["autodiff"]["iterations"].get<int>(), j["analytic"]["iterations"].get<int>(), 3);
  EXPECT_TRUE(j["same_calibration"].get<bool>());
  EXPECT_LT(j["difference_sigmas"].get<double>(), 0.01);
  // The speed-up is measured, not asserted beyond its direction: analytic Jacobians are faster.
  EXPECT_GT(j["speed_up"].get<double>(), 1.0);
  EXPECT_TRUE(j["analytic"]["warnings"].empty()) << j["analytic"]["warnings"].dump();
  EXPECT_TRUE(j["autodiff"]["warnings"].empty()) << j["autodiff"]["warnings"].dump();
}

TEST_F(Demo, CalibrationTextReportHasEveryItemAndItsFigures) {
  if (!kCalibrationRuns) GTEST_SKIP() << kSkipCalibration;
  const bool plots = matplotlib_available();
  const fs::path dir = dir_ / "figures";
  const ToolRun r = run("demo --calibration --duration 3 --threads 1" + (plots ? " --plot " + quoted(dir) : std::string()));
  ASSERT_EQ(r.status, 0) << r.err << "\n" << r.out;
  for (const std::string& item : std::vector<std::string>{
           "liespline demo --calibration: 2 cameras (ds, 512x512)", "3.0 s, seed 1", "render:", "frames/s, 1 threads",
           "detect:", "cam0: ", "cam1: ", "corners against the exact projections: RMS", "wrong ids",
           "translation [mm]  true", "rotation [deg]", "tau_c [ms]", "reprojection RMS", "analytic     autodiff",
           "solve time [s]", "Jacobian evaluation", "iterations", "speed-up of the analytic Jacobians over autodiff",
           "same calibration: yes", "recovered the truth", "total run time"}) {
    EXPECT_NE(r.out.find(item), std::string::npos) << "lacks: " << item << "\n" << r.out;
  }
  if (!plots) GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib: the figures are not checked";
  EXPECT_NE(r.out.find("figures: " + dir.string()), std::string::npos) << r.out;
  for (const std::string name : {"reprojection_time.png", "reprojection_image.png", "imu.png"}) {
    const std::string png = read_text(dir / name);
    ASSERT_GT(png.size(), 20'000u) << name;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
  }
  EXPECT_GT(read_text(dir / "calibration_corners.csv").size(), 1000u);
  EXPECT_EQ(nlohmann::json::parse(read_text(dir / "calibration_report.json"))["options"]["jacobians"], "analytic");
}

TEST_F(Demo, CalibrationOptionsAreChecked) {
  const auto expect_rejected = [&](const std::string& args, const std::string& fragment) {
    const ToolRun r = run("demo --calibration " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\nstderr: " << r.err << "\nlacks: " << fragment;
    EXPECT_TRUE(r.out.empty()) << r.out;
  };
  expect_rejected("--duration 0.1", "--duration: 0.1 is invalid with --calibration; it must be at least 0.2 s");
  expect_rejected("--duration 0", "--duration: 0 is invalid");
  expect_rejected("--threads 0", "--threads: 0 is invalid");
  // The fit demo's options have no meaning here.
  for (const char* fit_only : {"--trajectory drone", "--knot-spacing 0.05", "--pose-rate 50", "--position-sigma 0.01"}) {
    expect_rejected(fit_only, "excludes");
  }
  // --plot is checked before anything runs (a file is no directory).
  const fs::path file = dir_ / "a-file";
  std::ofstream(file) << "x";
  const ToolRun r = run("demo --calibration --plot " + quoted(file));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("--plot: cannot write '" + file.string() + "': it is not a directory"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const ToolRun help = run("demo --help");
  ASSERT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--calibration"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("With --calibration:"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace liespline
