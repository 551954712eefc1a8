// End-to-end tests of `liespline fit`: every pose reader's round trip through the tool (TUM, EuRoC
// ground truth, named-column CSV, with the EuRoC IMU and sensor.yaml), real data (EuRoC V1_01 with
// its IMU, TUM RGB-D fr1/xyz alone; skipped without LIESPLINE_SHARED_DIR), the report, progress
// lines on a terminal, and every bad input with its message and exit status.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "liespline/io/euroc.hpp"
#include "liespline/io/spline_io.hpp"
#include "liespline/io/tum.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"
#include "liespline/optimisation/fit_orders.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "test_support/cli_fixture.hpp"

namespace liespline {
namespace {

using test::quoted;
using test::read_text;
using test::ToolRun;
namespace fs = std::filesystem;

using Fit = test::CliTest;

// Position and rotation differences of two pose lists with equal times.
struct PoseErrors {
  double position_rms = 0, position_max = 0, rotation_rms = 0, rotation_max = 0;
};

PoseErrors compare(const std::vector<PoseSample>& a, const std::vector<PoseSample>& b) {
  EXPECT_EQ(a.size(), b.size());
  PoseErrors e;
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(a[i].t_ns, b[i].t_ns) << i;
    const double dp = (a[i].position - b[i].position).norm();
    const double dr = (a[i].rotation.inverse() * b[i].rotation).log().norm();
    e.position_rms += dp * dp;
    e.rotation_rms += dr * dr;
    e.position_max = std::max(e.position_max, dp);
    e.rotation_max = std::max(e.rotation_max, dr);
  }
  e.position_rms = std::sqrt(e.position_rms / static_cast<double>(n));
  e.rotation_rms = std::sqrt(e.rotation_rms / static_cast<double>(n));
  return e;
}

std::string times_file_text(const std::vector<PoseSample>& poses) {
  std::string text;
  for (const PoseSample& p : poses) text += std::to_string(p.t_ns) + "\n";
  return text;
}

// ---- round trips: simulate → every pose format → fit → the truth back ----

// The truth is a cubic split spline with knots every 0.1 s; the poses are noise-free and start at
// its t_min, so a fit with the same order and knot spacing has the truth in its model and must
// return it, up to the solver's convergence: Levenberg–Marquardt on this zero-residual problem
// converges quadratically and stops when the next step is below parameter_tolerance·(‖x‖ +
// parameter_tolerance) (the default 1e-8; "Parameter tolerance reached"), so the distance to the
// truth is at most about that step, ‖x‖ the norm of all control-point parameters. TUM and the eval
// CSV carry the same values (17 digits) at the same times, so those two fits are bit-identical; the
// EuRoC file is sampled at 200 Hz, a different data set.
TEST_F(Fit, EveryPoseFormatAndTheImuRoundTripThroughTheTool) {
  const fs::path sim = dir_ / "sim";
  const ToolRun simulated = run("simulate --quiet --trajectory drone --duration 6 --truth-knot-spacing 0.1 "
                                "--position-sigma 0 --rotation-sigma 0 --pose-rate 100 --out-dir " + quoted(sim));
  ASSERT_EQ(simulated.status, 0) << simulated.err;
  const auto truth = io::load_spline<SplitSpline<4>>(sim / "ground_truth.json");
  // The truth's poses as eval CSV (the csv reader's default columns are eval's names).
  const fs::path times = file("times.txt", times_file_text(io::read_tum_trajectory(sim / "poses_tum.txt").samples));
  const ToolRun csv = run("eval " + quoted(sim / "ground_truth.json") + " --times " + quoted(times) + " --out " +
                          quoted(dir_ / "poses.csv"));
  ASSERT_EQ(csv.status, 0) << csv.err;

  // The given σ are the noise model (the bound below derives from them): --no-estimate-noise.
  const std::string common =
      " --knot-spacing 0.1 --order 4 --position-sigma 0.001 --rotation-sigma 0.001 --no-estimate-noise --quiet";
  double x_norm_sq = 0.0;
  for (std::size_t m = 0; m < truth.num_control_points(); ++m) x_norm_sq += truth.control_point_parameters(m).squaredNorm();
  constexpr double kParameterTolerance = 1e-8;  // FitOptions' default, which the tool uses
  const double convergence = kParameterTolerance * (std::sqrt(x_norm_sq) + kParameterTolerance);
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"tum", "--poses " + quoted(sim / "poses_tum.txt")},
      {"euroc", "--pose-format euroc --poses " + quoted(sim / "state_groundtruth_estimate0/data.csv")},
      {"csv", "--pose-format csv --poses " + quoted(dir_ / "poses.csv")},
      {"tum+imu", "--poses " + quoted(sim / "poses_tum.txt") + " --imu " + quoted(sim / "imu0/data.csv") +
                      " --imu-noise " + quoted(sim / "imu0/sensor.yaml") + " --no-estimate-gravity"},
  };
  for (const auto& [name, args] : inputs) {
    SCOPED_TRACE(name);
    const fs::path out = dir_ / (name + ".json");
    const ToolRun r = run("fit " + args + common + " --out " + quoted(out));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");  // --quiet
    const auto fitted = io::load_spline<SplitSpline<4>>(out);
    ASSERT_EQ(fitted.t0_ns(), truth.t0_ns());
    ASSERT_EQ(fitted.dt_ns(), truth.dt_ns());
    ASSERT_EQ(fitted.num_control_points(), truth.num_control_points());
    if (name == "tum+imu") continue;  // the noisy IMU pulls the fit: checked below against its noise
    for (std::size_t m = 0; m < truth.num_control_points(); ++m) {
      const auto a = truth.control_point_parameters(m), b = fitted.control_point_parameters(m);
      EXPECT_LT((a.tail<3>() - b.tail<3>()).norm(), convergence) << m;
      EXPECT_LT((SO3d::from_parameters(a.head<4>()).inverse() * SO3d::from_parameters(b.head<4>())).log().norm(),
                convergence)
          << m;
    }
  }
  EXPECT_EQ(read_text(dir_ / "tum.json"), read_text(dir_ / "csv.json"));
  // With the IMU (ADIS16448 noise, biases estimated) the IMU noise pulls the fit off the exact
  // poses. Bound (the demo test's argument): in the linear-Gaussian estimate the error covariance
  // is at most the posterior's, which is at most the pose-only fit's, σ_p²·N_cp/M per axis at the
  // pose times (σ_p the assumed 1 mm, N_cp control points, M poses); so the 3D RMS error stays below
  // √3·σ_p·√(N_cp/M), with 1.5× for the sample RMS's fluctuation. The rotation likewise with σ_R.
  const fs::path fitted_tum = dir_ / "fitted.txt";
  ASSERT_EQ(run("eval " + quoted(dir_ / "tum+imu.json") + " --format tum --times " + quoted(times) + " --out " +
                quoted(fitted_tum)).status, 0);
  const auto measured = io::read_tum_trajectory(sim / "poses_tum.txt").samples;
  const PoseErrors e = compare(io::read_tum_trajectory(fitted_tum).samples, measured);
  const double ratio = std::sqrt(static_cast<double>(truth.num_control_points()) / static_cast<double>(measured.size()));
  EXPECT_LT(e.position_rms, 1.5 * std::sqrt(3.0) * 1e-3 * ratio);
  EXPECT_LT(e.rotation_rms, 1.5 * std::sqrt(3.0) * 1e-3 * ratio);
  EXPECT_GT(e.position_rms, 1e-6);  // the IMU does pull: the check is not vacuous
}

// ---- real data ----

// EuRoC V1_01: 10 s of the 200 Hz ground truth (TUM) and the raw IMU with its sensor.yaml.
TEST_F(Fit, EurocV101PosesAndImuEvaluateBackToTheGroundTruth) {
  const fs::path data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "LIESPLINE_SHARED_DIR/data is absent; the EuRoC V1_01 test needs it";
  const fs::path euroc = data / "euroc-v1_01_easy";
  const fs::path out = dir_ / "v101.json", report = dir_ / "v101_report.json";
  const ToolRun r = run("fit --poses " + quoted(euroc / "groundtruth_tum.txt") + " --imu " + quoted(euroc / "imu0.csv") +
                        " --imu-noise " + quoted(euroc / "imu0_sensor.yaml") + " --imu-noise-scale 17,35" +
                        " --from 20 --duration 10 --knot-spacing 0.05 --position-sigma 0.001 --rotation-sigma 0.001"
                        " --out " + quoted(out) + " --report-json " + quoted(report));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const std::string line : {"poses: ", "imu: ", "model: split, order 4", "rms position [m]:", "rms gyroscope [rad/s]:",
                                 "gyroscope bias [rad/s]:", "gravity [m/s^2]:", "wrote "}) {
    EXPECT_NE(r.out.find(line), std::string::npos) << "lacks: " << line << "\n" << r.out;
  }
  const auto j = nlohmann::json::parse(read_text(report));
  EXPECT_EQ(j["input"]["poses_read"], 28712);
  EXPECT_EQ(j["input"]["imu_read"], 29120);
  // The IMU outside the 10 s window is left out and counted (about 27 000 of the 29 120).
  EXPECT_GT(j["input"]["imu_outside_window"].get<std::size_t>(), 25000u);
  EXPECT_EQ(j["input"]["imu_outside_window"], j["fit"]["dropped_imu"]);
  EXPECT_EQ(j["input"]["imu_used"].get<std::size_t>() + j["input"]["imu_outside_window"].get<std::size_t>(), 29120u);
  EXPECT_TRUE(j["fit"]["converged"].get<bool>()) << j["fit"]["termination"];
  // The ground truth poses of the window, and the fit evaluated at their times as TUM.
  io::ReadOptions rounded;
  rounded.quaternion_norm_tolerance = io::kRoundedQuaternionTolerance;
  std::vector<PoseSample> gt;
  const TimeNs from = j["input"]["window_begin_ns"].get<TimeNs>(), to = j["input"]["window_end_ns"].get<TimeNs>();
  for (const PoseSample& p : io::read_tum_trajectory(euroc / "groundtruth_tum.txt", rounded).samples) {
    if (p.t_ns >= from && p.t_ns <= to) gt.push_back(p);
  }
  ASSERT_EQ(gt.size(), j["input"]["poses_used"].get<std::size_t>());
  const fs::path evaluated = dir_ / "evaluated.txt";
  const ToolRun e = run("eval " + quoted(out) + " --format tum --times " + quoted(file("t.txt", times_file_text(gt))) +
                        " --out " + quoted(evaluated));
  ASSERT_EQ(e.status, 0) << e.err;
  const PoseErrors errors = compare(io::read_tum_trajectory(evaluated).samples, gt);
  // The IMU is weighted by its in-flight noise: sensor.yaml's static densities scaled (17× gyroscope,
  // 35× accelerometer) so that density·√200 Hz equals the README's measured residual RMS (0.041 rad/s,
  // ~1 m/s² of multicopter vibration); with the static values the accelerometer outweighs the poses
  // ~1000:1 and pulls the positions by millimetres. Bound: the ground truth is itself smooth (a batch
  // estimate printed with 6 decimals, ~1e-6 m and ~1e-6 rad of rounding), so a cubic spline with 50 ms
  // knots follows it to the spline's approximation error, e ≈ (5/384)·Δt⁴·|p⁽⁴⁾|: for V1_01's
  // hand-flown motion (|p⁽⁴⁾| up to ~50 m/s⁴) that is ~4e-6·50 = 4e-5 m, far below the pose σ = 1 mm;
  // 1 mm RMS and 3 mm max (3σ of the pose weight) are the bounds, and the rotation (σ = 1 mrad)
  // likewise 1 mrad RMS, 3 mrad max.
  EXPECT_LT(errors.position_rms, 1e-3) << errors.position_max;
  EXPECT_LT(errors.position_max, 3e-3);
  EXPECT_LT(errors.rotation_rms, 1e-3) << errors.rotation_max;
  EXPECT_LT(errors.rotation_max, 3e-3);
  // The evaluated poses agree with the fitter's own pose residuals (same quantity, computed in the
  // library from the spline in memory): the file round trip loses nothing.
  for (const auto& s : j["fit"]["residual_rms"]) {
    if (s["sensor"] != "position") continue;
    const double reported = std::sqrt(s["rms"][0].get<double>() * s["rms"][0].get<double>() +
                                      s["rms"][1].get<double>() * s["rms"][1].get<double>() +
                                      s["rms"][2].get<double>() * s["rms"][2].get<double>());
    EXPECT_NEAR(errors.position_rms, reported, 1e-3 * reported + 1e-12);
  }
  // The gyroscope bias is the dataset's (README: about (−0.002, 0.021, 0.076) rad/s in V1_0x).
  const auto bias = j["fit"]["gyroscope_bias"];
  EXPECT_NEAR(bias[0].get<double>(), -0.002, 0.01);
  EXPECT_NEAR(bias[1].get<double>(), 0.021, 0.01);
  EXPECT_NEAR(bias[2].get<double>(), 0.076, 0.01);
  // Gravity points down in the Vicon frame (README: g = −z in R fits the data).
  EXPECT_LT(j["fit"]["gravity"][2].get<double>(), -9.7);
}

// TUM RGB-D fr1/xyz: the whole 30 s motion-capture trajectory, poses alone.
TEST_F(Fit, TumFr1XyzPosesAloneEvaluateBackToTheGroundTruth) {
  const fs::path data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "LIESPLINE_SHARED_DIR/data is absent; the TUM fr1/xyz test needs it";
  const fs::path gt_path = data / "tum-rgbd" / "fr1_xyz_groundtruth.txt";
  const fs::path out = dir_ / "fr1.json";
  const ToolRun r = run("fit --poses " + quoted(gt_path) + " --knot-spacing 0.05 --position-sigma 0.001 "
                        "--rotation-sigma 0.002 --out " + quoted(out) + " --report-json " + quoted(dir_ / "r.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir_ / "r.json"));
  EXPECT_EQ(j["input"]["poses_read"], 3000);
  EXPECT_TRUE(j["fit"]["converged"].get<bool>());
  EXPECT_EQ(j["fit"]["gyroscope_bias"], nullptr);  // no IMU
  io::ReadOptions rounded;
  rounded.quaternion_norm_tolerance = io::kRoundedQuaternionTolerance;
  const auto gt = io::read_tum_trajectory(gt_path, rounded).samples;
  const ToolRun e = run("eval " + quoted(out) + " --format tum --times " + quoted(file("t.txt", times_file_text(gt))) +
                        " --out " + quoted(dir_ / "e.txt"));
  ASSERT_EQ(e.status, 0) << e.err;
  const PoseErrors errors = compare(io::read_tum_trajectory(dir_ / "e.txt").samples, gt);
  // Bound: the file prints 4 decimals, a uniform rounding of ±5e-5 m (σ = 1e-4/√12 = 2.9e-5 m per
  // axis) and ±5e-5 per quaternion component (~1e-4 rad), below the motion capture's own jitter of
  // ~1 mm and ~1-2 mrad; a hand-held camera at 0.05 s knots is represented to better than that.
  // The fit averages ~5 poses per control point, so the RMS deviation from the measured poses stays
  // below the jitter σ: 1 mm and 2 mrad RMS, with 5σ maxima.
  EXPECT_LT(errors.position_rms, 1e-3) << errors.position_max;
  EXPECT_LT(errors.position_max, 5e-3);
  EXPECT_LT(errors.rotation_rms, 2e-3) << errors.rotation_max;
  EXPECT_LT(errors.rotation_max, 1e-2);
  EXPECT_GT(errors.position_rms, 1e-6);  // not trivially zero: the spline smooths the measurements
}

// ---- report and progress ----

TEST_F(Fit, ProgressLinesOnlyOnATerminalAndQuietSilencesEverything) {
  const ToolRun sim = run("simulate --quiet --trajectory handheld --duration 2 --out-dir " + quoted(dir_ / "s"));
  ASSERT_EQ(sim.status, 0) << sim.err;
  const std::string poses = "fit --poses " + quoted(dir_ / "s" / "poses_tum.txt") + " --out " + quoted(dir_ / "o.json");
  // A fit far from its noise model warns on stderr, with --quiet too: fit's default σ (10 mm,
  // 10 mrad), taken as the noise model with --no-estimate-noise, is ten times simulate's noise
  // (1 mm, 1 mrad).
  const ToolRun pessimistic = run(poses + " --quiet --no-estimate-noise");
  EXPECT_EQ(pessimistic.status, 0);
  EXPECT_EQ(pessimistic.out, "");
  EXPECT_EQ(pessimistic.err.find("liespline fit: warning: position: residual RMS 0."), 0u) << pessimistic.err;
  EXPECT_NE(pessimistic.err.find("liespline fit: warning: rotation: residual RMS 0."), std::string::npos);
  EXPECT_NE(pessimistic.err.find("σ is too large for these data"), std::string::npos) << pessimistic.err;
  // By default (--estimate-noise) the poses are weighted by their own scatter, and the warning says
  // how far the given σ was off.
  const ToolRun estimated = run(poses + " --report-json " + quoted(dir_ / "noise.json"));
  ASSERT_EQ(estimated.status, 0) << estimated.err;
  EXPECT_EQ(estimated.err.find("liespline fit: warning: position: noise estimated at 0."), 0u) << estimated.err;
  EXPECT_NE(estimated.err.find("× the given σ"), std::string::npos) << estimated.err;
  EXPECT_NE(estimated.out.find("noise: estimated from the residuals in "), std::string::npos) << estimated.out;
  const auto report = nlohmann::json::parse(read_text(dir_ / "noise.json"))["fit"];
  EXPECT_GE(report["noise_rounds"].get<int>(), 2);
  for (const auto& sensor : report["residual_rms"]) {
    const double sigma = sensor["sigma"][0].get<double>();  // simulate's σ: 1 mm, 1 mrad
    EXPECT_GT(sigma, 0.7e-3) << sensor["sensor"];
    EXPECT_LT(sigma, 1.15e-3) << sensor["sensor"];
  }
  // With the simulated noise there is nothing to warn about.
  const std::string args = poses + " --position-sigma 0.001 --rotation-sigma 0.001";
  const ToolRun piped = run(args);
  ASSERT_EQ(piped.status, 0) << piped.err;
  EXPECT_EQ(piped.err, "");  // stderr is a file here: no progress lines
  EXPECT_NE(piped.out.find("solver: "), std::string::npos) << piped.out;
  const ToolRun quiet = run(args + " --quiet");
  EXPECT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.out, "");
  EXPECT_EQ(quiet.err, "");
  // On a terminal (script(1) gives the tool a pseudo-terminal): one line per solver iteration.
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) is not installed";
  const fs::path log = dir_ / "tty.log";
  const std::string command = "script -qec " + test::quoted(fs::path(std::string(LIESPLINE_CLI_PATH) + " " + args)) + " " + quoted(log) +
                              " >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string tty = read_text(log);
  EXPECT_NE(tty.find("iteration   0  cost "), std::string::npos) << tty;
  EXPECT_NE(tty.find("iteration   1  cost "), std::string::npos) << tty;
  const std::string quiet_command = "script -qec " + test::quoted(fs::path(std::string(LIESPLINE_CLI_PATH) + " " + args + " --quiet")) +
                                    " " + quoted(dir_ / "tty_quiet.log") + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(quiet_command.c_str()), 0);
  EXPECT_EQ(read_text(dir_ / "tty_quiet.log").find("iteration"), std::string::npos);
}

// The JSON report is report_to_json's, with the solve time broken down as in the text report.
TEST_F(Fit, ReportsBreakTheSolveTimeDown) {
  const ToolRun sim = run("simulate --quiet --trajectory handheld --duration 2 --out-dir " + quoted(dir_ / "s"));
  ASSERT_EQ(sim.status, 0) << sim.err;
  const ToolRun r = run("fit --poses " + quoted(dir_ / "s" / "poses_tum.txt") + " --out " + quoted(dir_ / "o.json") +
                        " --report-json " + quoted(dir_ / "r.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("solve time [s]: residual evaluation "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", per-segment residual blocks"), std::string::npos) << r.out;
  const auto fit = nlohmann::json::parse(read_text(dir_ / "r.json"))["fit"];
  const auto& times = fit["solve_times"];
  double sum = 0.0;
  for (const char* key : {"residual_evaluation_s", "jacobian_evaluation_s", "linear_solver_s", "other_s"}) {
    ASSERT_TRUE(times.contains(key)) << key << "\n" << times;
    EXPECT_GE(times[key].get<double>(), 0.0) << key;
    sum += times[key].get<double>();
  }
  EXPECT_GT(times["jacobian_evaluation_s"].get<double>(), 0.0);  // every iteration evaluates Jacobians
  // The parts are Ceres' own timers inside its total.
  EXPECT_LE(sum, fit["solve_time_s"].get<double>() * (1.0 + 1e-9) + 1e-9);
  EXPECT_EQ(fit["imu_to_body"], nullptr);  // no IMU
}

// Every choice option takes exactly the names of its table (fit_choice_names.hpp), and --help lists
// them as the table orders them.
TEST_F(Fit, ChoiceOptionsTakeTheNamesOfTheirTable) {
  std::string text;
  for (int i = 0; i < 100; ++i) text += std::to_string(1 + i / 50.0) + " " + std::to_string(0.01 * i) + " 0 0 0 0 0 1\n";
  const std::string fit = "fit --quiet --poses " + quoted(file("p.txt", text)) + " --out " + quoted(dir_ / "o.json");
  const ToolRun help = run("fit --help");
  ASSERT_EQ(help.status, 0);
  int options = 0;
  ChoiceList<TrajectoryModel, JacobianMode, ResidualBlocks, RobustLoss, BiasModel, io::DuplicatePolicy>::for_each(
      [&]<class Enum>() {
        std::string option = "--" + std::string(ChoiceNames<Enum>::option);
        std::replace(option.begin(), option.end(), '_', '-');
        SCOPED_TRACE(option);
        ++options;
        // CLI11 prints an option's set of valid values as {a,b,c} on its help line.
        const std::size_t line = help.out.find("  " + option + " ");
        ASSERT_NE(line, std::string::npos) << help.out;
        const std::string help_line = help.out.substr(line, help.out.find('\n', line) - line);
        std::string set;
        for (const std::string& name : choice_names<Enum>()) set += (set.empty() ? "{" : ",") + name;
        EXPECT_NE(help_line.find(set + "}"), std::string::npos) << help_line;
        for (const NamedChoice<Enum>& choice : ChoiceNames<Enum>::values) {
          const ToolRun r = run(fit + " " + option + " " + std::string(choice.name));
          EXPECT_EQ(r.status, 0) << choice.name << "\n" << r.err;
        }
        const ToolRun wrong = run(fit + " " + option + " not-a-" + std::string(ChoiceNames<Enum>::option));
        EXPECT_EQ(wrong.status, 2) << wrong.err;
        EXPECT_NE(wrong.err.find("not-a-"), std::string::npos) << wrong.err;
      });
  EXPECT_EQ(options, 6);
}

// ---- bad input: message, exit status, and no output file ----

TEST_F(Fit, BadInputFilesNameFileLineAndColumn) {
  const std::string good_pose = "1.0 0 0 0 0 0 0 1\n";
  const std::string tum_header = "# timestamp tx ty tz qx qy qz qw\n";
  std::string many;  // 2 s of a resting pose at 100 Hz
  for (int i = 0; i < 200; ++i) many += std::to_string(2 + i) + ".00 0 0 0 0 0 0 1\n";
  const auto expect_rejected = [&](const std::string& args, int status, const std::vector<std::string>& fragments) {
    const ToolRun r = run("fit " + args + " --out " + quoted(dir_ / "out.json"));
    EXPECT_EQ(r.status, status) << args << "\n" << r.err;
    for (const std::string& fragment : fragments) {
      EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\nstderr: " << r.err << "\nlacks: " << fragment;
    }
    EXPECT_FALSE(fs::exists(dir_ / "out.json")) << args;
  };
  const auto tum = [&](const std::string& name, const std::string& text) {
    return "--poses " + quoted(file(name, tum_header + text));
  };
  expect_rejected(tum("number.txt", good_pose + "1.01 0 0 abc 0 0 0 1\n"), 1, {"number.txt:3:", "'abc'"});
  expect_rejected(tum("columns.txt", good_pose + "1.01 0 0 0 0 0 1\n"), 1, {"columns.txt:3:", "timestamp tx ty tz qx qy qz qw"});
  expect_rejected(tum("nan.txt", good_pose + "1.01 0 nan 0 0 0 0 1\n"), 1, {"nan.txt:3:"});
  expect_rejected(tum("unsorted.txt", "1.02 0 0 0 0 0 0 1\n" + good_pose), 1, {"unsorted.txt:3:", "line 2"});
  expect_rejected(tum("duplicate.txt", good_pose + good_pose), 1, {"duplicate.txt:3:", "line 2"});
  expect_rejected(tum("norm.txt", good_pose + "1.01 0 0 0 0 0 0 1.1\n"), 1, {"norm.txt:3:", "has norm 1.1"});
  expect_rejected(tum("empty.txt", ""), 1, {"empty.txt"});
  expect_rejected("--poses " + quoted(dir_ / "none.txt"), 1, {"cannot open", "none.txt"});
  // EuRoC ground truth: an IMU file in its place is named by its column count.
  expect_rejected("--pose-format euroc --poses " +
                      quoted(file("imu_as_gt.csv", "#timestamp,wx,wy,wz,ax,ay,az\n1000,0,0,0,0,0,9.8\n")),
                  1, {"imu_as_gt.csv:1:"});
  // Named-column CSV: a missing column, a non-unit quaternion (named by its line and column).
  expect_rejected("--pose-format csv --poses " + quoted(file("cols.csv", "t_ns,tx,ty,tz,qx,qy,qz\n1,0,0,0,0,0,0\n")), 1,
                  {"cols.csv:1:", "qw"});
  expect_rejected("--pose-format csv --poses " +
                      quoted(file("q.csv", "t_ns,tx,ty,tz,qx,qy,qz,qw\n1000,0,0,0,0,0,0,1\n2000,0,0,0,0,0,0,2\n")),
                  1, {"q.csv:3:", "has norm 2"});
  expect_rejected("--pose-format csv --csv-columns tx,ty,tz,qx,qy,qz --poses " +
                      quoted(file("six.csv", "t_ns,tx,ty,tz,qx,qy,qz,qw\n1000,0,0,0,0,0,0,1\n")),
                  1, {"needs 7 value columns", "got 6"});
  // The IMU and its noise model.
  const std::string poses = tum("poses.txt", many);
  const fs::path yaml = file("imu.yaml", "rate_hz: 200\ngyroscope_noise_density: 1e-4\ngyroscope_random_walk: 1e-5\n"
                                         "accelerometer_noise_density: 1e-3\naccelerometer_random_walk: 1e-3\n");
  expect_rejected(poses + " --imu " + quoted(file("imu.csv", "#t,wx,wy,wz,ax,ay,az\n2000000000,0,0,0,0,0,x\n")) +
                      " --imu-noise " + quoted(yaml), 1, {"imu.csv:2:", "'x'"});
  expect_rejected(poses + " --imu " + quoted(file("imu2.csv", "2000000000,0,0,0,0,0,9.8\n1999999999,0,0,0,0,0,9.8\n")) +
                      " --imu-noise " + quoted(yaml), 1, {"imu2.csv:2:", "line 1"});
  expect_rejected(poses + " --imu " + quoted(dir_ / "no_imu.csv") + " --imu-noise " + quoted(yaml), 1, {"no_imu.csv"});
  expect_rejected(poses + " --imu " + quoted(file("ok.csv", "2000000000,0,0,0,0,0,9.8\n")) + " --imu-noise " +
                      quoted(file("bad.yaml", "rate_hz: 200\n")), 1, {"bad.yaml", "gyroscope_noise_density"});
}

TEST_F(Fit, DuplicatesKeepFirstIsReportedNotSilent) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  for (int i = 0; i < 100; ++i) text += std::to_string(1 + i / 50.0) + " " + std::to_string(0.01 * i) + " 0 0 0 0 0 1\n";
  text += "2.98 0.99 0 0 0 0 0 1\n";  // 2.98 repeats the last time
  const fs::path poses = file("dup.txt", text);
  const ToolRun strict = run("fit --poses " + quoted(poses) + " --out " + quoted(dir_ / "a.json"));
  EXPECT_EQ(strict.status, 1);
  EXPECT_NE(strict.err.find("dup.txt:102:"), std::string::npos) << strict.err;
  const ToolRun kept = run("fit --poses " + quoted(poses) + " --duplicates keep-first --out " + quoted(dir_ / "b.json") +
                           " --report-json " + quoted(dir_ / "r.json"));
  ASSERT_EQ(kept.status, 0) << kept.err;
  EXPECT_NE(kept.out.find("1 duplicate time stamps skipped"), std::string::npos) << kept.out;
  EXPECT_EQ(nlohmann::json::parse(read_text(dir_ / "r.json"))["input"]["pose_duplicates_skipped"], 1);
}

// A recording with a 1 s hole: the fit bridges it (default), the spline file keeps the gap, eval
// warns with the number of requested times inside it and info marks it; times outside it are quiet.
TEST_F(Fit, GapsTravelWithTheSplineToEvalAndInfo) {
  const fs::path sim = dir_ / "sim";
  ASSERT_EQ(run("simulate --quiet --trajectory handheld --duration 4 --pose-rate 100 --out-dir " + quoted(sim)).status, 0);
  std::vector<PoseSample> poses = io::read_tum_trajectory(sim / "poses_tum.txt").samples;
  const TimeNs hole_begin = poses.front().t_ns + 1'500'000'000, hole_end = hole_begin + 1'000'000'000;
  std::erase_if(poses, [&](const PoseSample& p) { return p.t_ns > hole_begin && p.t_ns < hole_end; });
  const fs::path holed = dir_ / "holed.txt";
  io::write_tum_trajectory(holed, poses);
  const ToolRun fit = run("fit --quiet --poses " + quoted(holed) + " --knot-spacing 0.1 --out " + quoted(dir_ / "s.json"));
  ASSERT_EQ(fit.status, 0) << fit.err;
  const io::SplineDescription spline = io::read_spline_description(dir_ / "s.json");
  ASSERT_EQ(spline.measurement_gaps.size(), 1u);
  const MeasurementGap& gap = spline.measurement_gaps[0];
  EXPECT_EQ(gap.list, "poses");
  const auto last_before = std::prev(std::upper_bound(poses.begin(), poses.end(), hole_begin,
                                                      [](TimeNs t, const PoseSample& p) { return t < p.t_ns; }));
  EXPECT_EQ(gap.begin_ns, last_before->t_ns);
  EXPECT_EQ(gap.end_ns, std::next(last_before)->t_ns);

  // eval --rate 100 from t_min: the grid times strictly inside the gap, counted here.
  const ToolRun eval = run("eval " + quoted(dir_ / "s.json") + " --rate 100 --out " + quoted(dir_ / "e.csv"));
  ASSERT_EQ(eval.status, 0) << eval.err;
  const TimeNs t_min = poses.front().t_ns, t_max = poses.back().t_ns;
  std::size_t total = 0, inside_gap = 0;
  for (TimeNs t = t_min; t <= t_max; t += 10'000'000, ++total) inside_gap += inside(gap, t) ? 1 : 0;
  EXPECT_GT(inside_gap, 90u);
  EXPECT_NE(eval.err.find("warning: " + std::to_string(inside_gap) + " of " + std::to_string(total) +
                          " times lie inside gaps"),
            std::string::npos)
      << eval.err;
  EXPECT_NE(eval.err.find("poses " + std::to_string(gap.begin_ns) + " to " + std::to_string(gap.end_ns) + " ns"),
            std::string::npos)
      << eval.err;
  const fs::path outside = file("outside.txt", std::to_string(t_min) + "\n" + std::to_string(gap.begin_ns) + "\n" +
                                                  std::to_string(gap.end_ns) + "\n");
  const ToolRun quiet = run("eval " + quoted(dir_ / "s.json") + " --times " + quoted(outside));
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");  // the gap's ends are measurements

  const ToolRun info = run("info " + quoted(dir_ / "s.json") + " --json");
  ASSERT_EQ(info.status, 0) << info.err;
  const nlohmann::json j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["measurement_gaps"]["count"], 1);
  EXPECT_NEAR(j["measurement_gaps"]["longest_s"].get<double>(), 1e-9 * double(gap.end_ns - gap.begin_ns), 1e-12);
}

TEST_F(Fit, BadOptions) {
  std::string text;
  for (int i = 0; i < 100; ++i) text += std::to_string(1 + i / 50.0) + " " + std::to_string(0.01 * i) + " 0 0 0 0 0 1\n";
  const std::string poses = "--poses " + quoted(file("p.txt", text));
  const auto expect_rejected = [&](const std::string& args, int status, const std::string& fragment) {
    const ToolRun r = run("fit " + poses + " --out " + quoted(dir_ / "o.json") + " " + args);
    EXPECT_EQ(r.status, status) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\nstderr: " << r.err << "\nlacks: " << fragment;
    EXPECT_FALSE(fs::exists(dir_ / "o.json"));
  };
  expect_rejected("--model quaternion", 2, "quaternion");
  expect_rejected("--pose-format kitti", 2, "kitti");
  expect_rejected("--loss l1", 2, "l1");
  expect_rejected("--jacobians numeric", 2, "numeric");
  expect_rejected("--residual-blocks per-sensor", 2, "per-sensor");
  expect_rejected("--bias-model spline", 2, "spline");  // the name is random-walk-spline
  expect_rejected("--duplicates last", 2, "last");
  expect_rejected("--order four", 2, "four");
  expect_rejected("--imu x.csv", 2, "--imu-noise");
  expect_rejected("--imu-noise x.yaml", 2, "--imu");
  expect_rejected("--csv-time-unit s", 2, "--pose-format csv");
  expect_rejected("--csv-columns x,y,z,a,b,c,d", 2, "--pose-format csv");
  expect_rejected("--pose-format csv --csv-time-unit ms", 2, "ms");
  // Option values out of range are usage errors (status 2), named before any file is read.
  expect_rejected("--order 12", 2, "--order: 12 is invalid; it must be in [" + std::to_string(kMinFitOrder) + ", " +
                                       std::to_string(kMaxFitOrder) + "]");
  if (kMaxFitOrder > kMaxAutodiffFitOrder) {  // an order compiled without its autodiff check
    expect_rejected("--order " + std::to_string(kMaxFitOrder) + " --jacobians autodiff", 2,
                    "supported orders are [" + std::to_string(kMinAutodiffFitOrder) + ", " +
                        std::to_string(kMaxAutodiffFitOrder) + "]");
  }
  expect_rejected("--knot-spacing 0", 2, "--knot-spacing: 0 is invalid; it must be finite and > 0");
  expect_rejected("--knot-spacing -0.1", 2, "--knot-spacing: -0.1 is invalid");
  expect_rejected("--knot-spacing automatic", 2, "--knot-spacing: 'automatic' is not a number");
  expect_rejected("--threads 0", 2, "--threads: 0 is invalid; it must be in [1, 1024]");
  expect_rejected("--max-iterations 0", 2, "--max-iterations: 0 is invalid");
  expect_rejected("--position-sigma 0", 2, "--position-sigma: 0 is invalid");
  expect_rejected("--rotation-sigma nan", 2, "--rotation-sigma: nan is invalid");
  expect_rejected("--loss-scale -1", 2, "--loss-scale: -1 is invalid");
  expect_rejected("--imu-noise-scale 1,0", 2, "--imu-noise-scale: 0 is invalid");
  expect_rejected("--duration 0", 2, "--duration: 0 is invalid");
  expect_rejected("--from -1", 2, "--from: -1 is invalid; it must be finite and >= 0");
  expect_rejected("--from 100", 1, "0 poses in the window");
  EXPECT_EQ(run("fit --out x.json").status, 2);  // no --poses
  const ToolRun help = run("fit --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("SECONDS"), std::string::npos);
}

}  // namespace
}  // namespace liespline
