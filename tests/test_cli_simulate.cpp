// End-to-end tests of `liespline info` and `liespline simulate`: the summary against the
// library's own evaluation, the simulated files through the library's readers (formats, rates,
// noise statistics, ground truth), reproducibility per seed, and every bad option.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "liespline/io/euroc.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/spline_io.hpp"
#include "liespline/io/tum.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "test_support/cli_fixture.hpp"

namespace liespline {
namespace {

using test::quoted;
using test::read_text;
using test::split;
using test::ToolRun;
namespace fs = std::filesystem;

using Info = test::CliTest;
using Simulate = test::CliTest;

fs::path examples(const std::string& name) { return fs::path(LIESPLINE_SOURCE_DIR) / "examples" / "data" / name; }

// Constant velocity and constant body rate: a B-spline reproduces control points on a line and
// a cumulative spline reproduces a geodesic, so every sampled speed equals the step per Δt.
TEST_F(Info, ConstantMotionGivesItsExactSpeedsAndTheStructure) {
  const Eigen::Vector3d step(0.03, -0.04, 0.12), turn(0.02, 0.05, -0.01);  // per knot
  std::vector<SO3d> rotations;
  std::vector<Eigen::Vector3d> positions;
  for (int m = 0; m < 12; ++m) {
    rotations.push_back(SO3d::exp(static_cast<double>(m) * turn));
    positions.push_back(static_cast<double>(m) * step);
  }
  const SplitSpline<4> spline(5'000, 20'000'000, rotations, positions);  // Δt = 20 ms, 9 segments
  const fs::path path = save(spline, "constant.json");
  const ToolRun r = run("info --json " + quoted(path));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["group"], "R3xSO3");
  EXPECT_EQ(j["order"], 4);
  EXPECT_EQ(j["t0_ns"], 5000);
  EXPECT_EQ(j["dt_ns"], 20'000'000);
  EXPECT_EQ(j["t_min_ns"], 5000);
  EXPECT_EQ(j["t_max_ns"], 5000 + 9 * 20'000'000);
  EXPECT_EQ(j["num_control_points"], 12);
  EXPECT_EQ(j["num_segments"], 9);
  EXPECT_EQ(j["num_knots"], 10);
  EXPECT_EQ(j["evaluations"], 9 * 32 + 1);
  const auto& maxima = j["maxima"];
  EXPECT_NEAR(maxima["max_linear_speed"]["value"].get<double>(), step.norm() / 0.02, 1e-12);
  EXPECT_NEAR(maxima["max_angular_speed"]["value"].get<double>(), turn.norm() / 0.02, 1e-12);
  EXPECT_LT(maxima["max_linear_acceleration"]["value"].get<double>(), 1e-11);
  EXPECT_LT(maxima["max_angular_acceleration"]["value"].get<double>(), 1e-11);
  EXPECT_EQ(maxima["max_linear_speed"]["unit"], "m/s");
  const ToolRun text = run("info " + quoted(path));
  ASSERT_EQ(text.status, 0) << text.err;
  for (const std::string line : {"group           R3xSO3", "order           4 (degree 3)",
                                 "knot spacing    20000000 ns = 0.02 s", "control points  12 (9 segments)",
                                 "interval        [5000, 180005000] ns"}) {
    EXPECT_NE(text.out.find(line), std::string::npos) << "lacks: " << line << "\n" << text.out;
  }
}

// The maxima are those of the documented sample set t_i + floor(j·Δt/S), j < S, and t_max.
TEST_F(Info, MaximaAreThoseOfTheDocumentedSamples) {
  const auto spline = io::load_spline<UniformSpline<SE3d, 4>>(examples("se3_handheld.json"));
  for (const int per_knot : {32, 5}) {
    SCOPED_TRACE(per_knot);
    double speed = 0, accel = 0, rate = 0, angular_accel = 0;
    TimeNs speed_at = 0;
    std::vector<TimeNs> times;
    for (std::size_t i = 0; i < spline.num_segments(); ++i) {
      for (int j = 0; j < per_knot; ++j) times.push_back(spline.knot_ns(i) + j * spline.dt_ns() / per_knot);
    }
    times.push_back(spline.t_max_ns());
    for (const TimeNs t : times) {
      const auto k = pose_kinematics<kAcceleration>(spline, t);
      if (k.world_linear_velocity.norm() > speed) {
        speed = k.world_linear_velocity.norm();
        speed_at = t;
      }
      accel = std::max(accel, k.world_linear_acceleration.norm());
      rate = std::max(rate, k.body_angular_velocity.norm());
      angular_accel = std::max(angular_accel, k.body_angular_acceleration.norm());
    }
    const ToolRun r = run("info --json --samples-per-knot " + std::to_string(per_knot) + " " +
                          quoted(examples("se3_handheld.json")));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto maxima = nlohmann::json::parse(r.out)["maxima"];
    EXPECT_DOUBLE_EQ(maxima["max_linear_speed"]["value"].get<double>(), speed);
    EXPECT_EQ(maxima["max_linear_speed"]["t_ns"].get<TimeNs>(), speed_at);
    EXPECT_DOUBLE_EQ(maxima["max_linear_acceleration"]["value"].get<double>(), accel);
    EXPECT_DOUBLE_EQ(maxima["max_angular_speed"]["value"].get<double>(), rate);
    EXPECT_DOUBLE_EQ(maxima["max_angular_acceleration"]["value"].get<double>(), angular_accel);
  }
}

TEST_F(Info, EveryGroupAndBadInput) {
  const ToolRun so3 = run("info --json " + quoted(examples("so3_handheld.json")));
  ASSERT_EQ(so3.status, 0) << so3.err;
  EXPECT_FALSE(nlohmann::json::parse(so3.out)["maxima"].contains("max_linear_speed"));  // no position
  const ToolRun rn = run("info --json " + quoted(examples("r3_handheld.json")));
  ASSERT_EQ(rn.status, 0) << rn.err;
  EXPECT_EQ(nlohmann::json::parse(rn.out)["dim"], 3);
  EXPECT_TRUE(nlohmann::json::parse(rn.out)["maxima"].contains("max_speed"));
  const ToolRun missing = run("info " + quoted(dir_ / "none.json"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("cannot open spline file"), std::string::npos) << missing.err;
  const fs::path nan = file("nan.json", R"({"format": "liespline-spline/1", "group": "SO3", "order": 2, "t0_ns": 0,
      "dt_ns": 10, "control_points": [[0, 0, 0, 1], [0, 0, "nan", 1]]})");
  const ToolRun bad = run("info " + quoted(nan));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("nan.json"), std::string::npos) << bad.err;
  EXPECT_EQ(run("info --samples-per-knot 0 " + quoted(examples("so3_handheld.json"))).status, 2);
  EXPECT_EQ(run("info").status, 2);
}

// ---- simulate ----

std::vector<std::string> kFiles = {"imu0/data.csv", "imu0/sensor.yaml", "poses_tum.txt",
                                   "state_groundtruth_estimate0/data.csv", "ground_truth.json"};

TEST_F(Simulate, SameSeedSameBytesOtherSeedOtherNoise) {
  const auto simulate = [&](const std::string& out, const std::string& args) {
    const ToolRun r = run("simulate --quiet --out-dir " + quoted(dir_ / out) + " " + args);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");  // --quiet
  };
  simulate("a", "--trajectory drone --duration 4 --seed 5");
  simulate("b", "--trajectory drone --duration 4 --seed 5");
  simulate("c", "--trajectory drone --duration 4 --seed 6");
  for (const std::string& f : kFiles) {
    SCOPED_TRACE(f);
    const std::string a = read_text(dir_ / "a" / f);
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, read_text(dir_ / "b" / f));
    if (f != "imu0/sensor.yaml") EXPECT_NE(a, read_text(dir_ / "c" / f));  // the motion's phases change too
  }
  // From a spline file the truth is that spline whatever the seed; the noise still changes.
  simulate("d", "--spline " + quoted(examples("se3_handheld.json")) + " --seed 1");
  simulate("e", "--spline " + quoted(examples("se3_handheld.json")) + " --seed 2");
  EXPECT_EQ(read_text(dir_ / "d" / "ground_truth.json"), read_text(examples("se3_handheld.json")));
  EXPECT_EQ(read_text(dir_ / "e" / "ground_truth.json"), read_text(examples("se3_handheld.json")));
  EXPECT_NE(read_text(dir_ / "d" / "imu0/data.csv"), read_text(dir_ / "e" / "imu0/data.csv"));
  EXPECT_NE(read_text(dir_ / "d" / "poses_tum.txt"), read_text(dir_ / "e" / "poses_tum.txt"));
}

double component_rms(const std::vector<Eigen::Vector3d>& v) {
  double sum = 0;
  for (const auto& x : v) sum += x.squaredNorm();
  return std::sqrt(sum / (3.0 * static_cast<double>(v.size())));
}

// The files read back with the library's readers and agree with the ground truth: the IMU minus
// the true biases and the truth's ideal readings is white noise of σ_c·√rate, the poses scatter
// with the chosen σ, and the EuRoC ground truth holds the truth's pose and velocity.
TEST_F(Simulate, FilesAreDatasetFormatsWithTheChosenNoise) {
  const fs::path noise = file("noise.yaml",
                              "%YAML:1.0\nrate_hz: 400\ngyroscope_noise_density: 2.0e-4\ngyroscope_random_walk: 1.0e-5\n"
                              "accelerometer_noise_density: 3.0e-3\naccelerometer_random_walk: 2.0e-3\n");
  const ToolRun r = run("simulate --out-dir " + quoted(dir_ / "sim") + " --trajectory handheld --duration 20 --imu-noise " +
                        quoted(noise) + " --pose-rate 50 --position-sigma 0.004 --rotation-sigma 0.006 --seed 3 "
                        "--gravity 0,0,-9.80665 --gyro-bias 0.01,0.02,0.03 --accel-bias -0.1,0.2,0.05 --start-ns 12345");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("8001 IMU samples at 400 Hz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1001 noisy poses at 50 Hz"), std::string::npos) << r.out;
  const fs::path sim = dir_ / "sim";
  const auto truth = io::load_spline<SplitSpline<4>>(sim / "ground_truth.json");
  EXPECT_EQ(truth.t_min_ns(), 12345);
  EXPECT_EQ(truth.t_max_ns(), 12345 + 20 * kNanosecondsPerSecond);
  const auto imu = io::read_euroc_imu(sim / "imu0/data.csv").samples;
  const auto gt = io::read_euroc_ground_truth(sim / "state_groundtruth_estimate0/data.csv").samples;
  const auto poses = io::read_tum_trajectory(sim / "poses_tum.txt").samples;
  const io::ImuNoise used = io::read_imu_noise(sim / "imu0/sensor.yaml");
  EXPECT_EQ(used.rate_hz, 400.0);
  EXPECT_EQ(used.accelerometer_noise_density, 3.0e-3);
  ASSERT_EQ(imu.size(), 8001u);
  ASSERT_EQ(gt.size(), imu.size());
  ASSERT_EQ(poses.size(), 1001u);
  EXPECT_EQ(gt.front().gyro_bias, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(gt.front().accel_bias, Eigen::Vector3d(-0.1, 0.2, 0.05));
  const Eigen::Vector3d g(0, 0, -9.80665);
  std::vector<Eigen::Vector3d> gyro_noise, accel_noise, bias_steps;
  for (std::size_t k = 0; k < imu.size(); ++k) {
    EXPECT_EQ(imu[k].t_ns, 12345 + static_cast<TimeNs>(k) * 2'500'000);
    EXPECT_EQ(gt[k].t_ns, imu[k].t_ns);
    const auto kin = pose_kinematics<kAcceleration>(truth, imu[k].t_ns);
    EXPECT_LT((gt[k].position - kin.position).norm(), 1e-12);
    EXPECT_LT((gt[k].velocity - kin.world_linear_velocity).norm(), 1e-12);
    EXPECT_LT((gt[k].rotation.inverse() * kin.rotation).log().norm(), 1e-12);
    gyro_noise.push_back(imu[k].gyro - gt[k].gyro_bias - kin.body_angular_velocity);
    accel_noise.push_back(imu[k].accel - gt[k].accel_bias - kin.specific_force(g));
    if (k > 0) bias_steps.push_back(gt[k].accel_bias - gt[k - 1].accel_bias);
  }
  // 5 standard errors of the sample RMS (relative 1/√(6N)): fails a correct simulator with p < 1e-6.
  const auto tolerance = [](std::size_t n) { return 5.0 / std::sqrt(6.0 * static_cast<double>(n)); };
  EXPECT_NEAR(component_rms(gyro_noise) / (2.0e-4 * std::sqrt(400.0)), 1.0, tolerance(gyro_noise.size()));
  EXPECT_NEAR(component_rms(accel_noise) / (3.0e-3 * std::sqrt(400.0)), 1.0, tolerance(accel_noise.size()));
  EXPECT_NEAR(component_rms(bias_steps) / (2.0e-3 * std::sqrt(0.0025)), 1.0, tolerance(bias_steps.size()));
  std::vector<Eigen::Vector3d> dp, dr;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].t_ns, 12345 + static_cast<TimeNs>(i) * 20'000'000);
    const auto kin = pose_kinematics<kValue>(truth, poses[i].t_ns);
    dp.push_back(poses[i].position - kin.position);
    dr.push_back((kin.rotation.inverse() * poses[i].rotation).log());
  }
  EXPECT_NEAR(component_rms(dp) / 0.004, 1.0, tolerance(dp.size()));
  EXPECT_NEAR(component_rms(dr) / 0.006, 1.0, tolerance(dr.size()));
}

TEST_F(Simulate, FromASplineFileCoversItsInterval) {
  const ToolRun r = run("simulate --quiet --out-dir " + quoted(dir_) + " --spline " + quoted(examples("r3xso3_handheld.json")) +
                        " --imu-rate 100 --pose-rate 10 --position-sigma 0 --rotation-sigma 0");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto truth = io::load_spline<SplitSpline<4>>(examples("r3xso3_handheld.json"));
  const auto poses = io::read_tum_trajectory(dir_ / "poses_tum.txt").samples;
  ASSERT_EQ(poses.size(), 101u);  // 10 s at 10 Hz
  EXPECT_EQ(poses.back().t_ns, truth.t_max_ns());
  for (const auto& p : poses) {  // zero noise: the truth, up to the TUM file's exact 17 digits
    const auto k = pose_kinematics<kValue>(truth, p.t_ns);
    EXPECT_EQ(p.position, k.position);
  }
  EXPECT_EQ(io::read_euroc_imu(dir_ / "imu0/data.csv").samples.size(), 1001u);
}

TEST_F(Simulate, BadInputsAndOptions) {
  const std::string out = " --out-dir " + quoted(dir_ / "o");
  const auto expect_error = [&](const std::string& args, int status, const std::string& fragment) {
    const ToolRun r = run("simulate" + out + " " + args);
    EXPECT_EQ(r.status, status) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\nstderr: " << r.err << "\nlacks: " << fragment;
  };
  expect_error("--imu-noise " + quoted(dir_ / "none.yaml"), 1, "none.yaml");
  const fs::path bad_yaml = file("bad.yaml", "rate_hz: 200\ngyroscope_noise_density: abc\n");
  expect_error("--imu-noise " + quoted(bad_yaml), 1, "bad.yaml:2:");
  const fs::path negative = file("neg.yaml", "rate_hz: 200\ngyroscope_noise_density: -1\ngyroscope_random_walk: 1\n"
                                             "accelerometer_noise_density: 1\naccelerometer_random_walk: 1\n");
  expect_error("--imu-noise " + quoted(negative), 1, "neg.yaml:2:");
  // Option values out of range are usage errors (status 2).
  expect_error("--imu-rate 0", 2, "--imu-rate: 0 is invalid; it must be finite and > 0");
  expect_error("--pose-rate nan", 2, "--pose-rate: nan is invalid");
  expect_error("--position-sigma -1", 2, "--position-sigma: -1 is invalid; it must be finite and >= 0");
  expect_error("--rotation-sigma inf", 2, "--rotation-sigma: inf is invalid");
  expect_error("--duration 0", 2, "--duration: 0 is invalid");
  expect_error("--truth-knot-spacing -0.1", 2, "--truth-knot-spacing: -0.1 is invalid");
  expect_error("--seed -1", 2, "--seed: -1 is invalid");
  expect_error("--gravity 0,0,nan", 2, "--gravity: nan is invalid; it must be finite");
  expect_error("--spline " + quoted(examples("so3_handheld.json")), 1,
               "simulating an IMU needs a pose spline (group SE3 or R3xSO3); this one is SO3");
  expect_error("--spline " + quoted(dir_ / "none.json"), 1, "cannot open spline file");
  expect_error("--spline " + quoted(examples("se3_handheld.json")) + " --duration 5", 2, "excludes");
  expect_error("--trajectory boat", 2, "boat");
  expect_error("--gravity 0,0", 2, "--gravity");
  expect_error("--pose-rate fast", 2, "fast");
  EXPECT_EQ(run("simulate --trajectory drone").status, 2);  // no --out-dir
  EXPECT_FALSE(fs::exists(dir_ / "o" / "imu0" / "data.csv"));  // nothing was written by a failed run
  const ToolRun help = run("simulate --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("sqrt(rate)"), std::string::npos);
  EXPECT_NE(help.out.find("state_groundtruth_estimate0/data.csv"), std::string::npos);
}

}  // namespace
}  // namespace liespline
