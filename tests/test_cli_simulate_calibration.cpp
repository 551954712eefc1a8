// End-to-end tests of `liespline simulate --calibration`: every file read back through the
// library's readers and compared with the simulator run directly with the same options, byte
// identity per seed, the option checks of each mode, and all-or-none output.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "liespline/io/corner_observations.hpp"
#include "liespline/io/euroc.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/io/kalibr_target.hpp"
#include "liespline/io/spline_io.hpp"
#include "liespline/simulation/calibration_simulator.hpp"
#include "test_support/cli_fixture.hpp"

namespace liespline {
namespace {

namespace fs = std::filesystem;
using test::quoted;

using SimulateCalibration = test::CliTest;

const std::vector<std::string> kFiles = {"corners.csv",   "imu0.csv",   "imu.yaml",
                                         "camchain.yaml", "aprilgrid.yaml", "truth-camchain-imucam.yaml",
                                         "truth.json",    "truth-trajectory.json"};

// What the tool runs for `--calibration --duration 4 --seed SEED` with its other defaults.
simulation::CalibrationSimulationOptions tool_defaults(std::uint64_t seed) {
  simulation::CalibrationSimulationOptions options;
  options.motion.duration_s = 4.0;
  options.motion.seed = seed;
  options.imu.initial_gyroscope_bias = Eigen::Vector3d(-0.0022, 0.0207, 0.0758);
  options.imu.initial_accelerometer_bias = Eigen::Vector3d(-0.014, 0.104, 0.093);
  options.imu.seed = seed;
  options.seed = seed;
  return options;
}

TEST_F(SimulateCalibration, FilesReadBackAsTheSimulatorsRun) {
  const fs::path out = dir_ / "rec";
  const test::ToolRun r = run("simulate --calibration --duration 4 --seed 7 --out-dir " + quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const std::string& name : kFiles) EXPECT_TRUE(fs::is_regular_file(out / name)) << name;

  const auto expected = simulation::simulate_calibration<4>(tool_defaults(7));
  const std::vector<simulation::SimulatedCamera> rig = simulation::tum_vi_like_rig();

  // corners.csv: the same frames, corner ids and pixels (the writer round-trips bit for bit).
  const std::vector<io::CornerFrame> frames = io::read_corner_observations(out / "corners.csv");
  ASSERT_EQ(frames.size(), expected.frames.size());
  ASSERT_GT(frames.size(), 40u);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ(frames[f].t_ns, expected.frames[f].t_ns);
    EXPECT_EQ(frames[f].camera, expected.frames[f].camera);
    ASSERT_EQ(frames[f].corners.size(), expected.frames[f].corners.size()) << f;
    for (std::size_t j = 0; j < frames[f].corners.size(); ++j) {
      EXPECT_EQ(frames[f].corners[j].corner_id, expected.frames[f].corners[j].corner_id);
      EXPECT_EQ(frames[f].corners[j].pixel, expected.frames[f].corners[j].pixel);
    }
  }

  // imu0.csv through the EuRoC reader.
  const auto imu = io::read_euroc_imu(out / "imu0.csv");
  ASSERT_EQ(imu.samples.size(), expected.imu.measurements.size());
  EXPECT_EQ(imu.samples.front().t_ns, expected.imu.measurements.front().t_ns);
  EXPECT_EQ(imu.samples.back().t_ns, expected.imu.measurements.back().t_ns);

  // imu.yaml through our IMU noise reader: the ADIS16448 densities at 200 Hz, no T_BS.
  const io::ImuNoise noise = io::read_imu_noise(out / "imu.yaml");
  EXPECT_EQ(noise.gyroscope_noise_density, simulation::kAdis16448Noise.gyroscope_noise_density);
  EXPECT_EQ(noise.gyroscope_random_walk, simulation::kAdis16448Noise.gyroscope_random_walk);
  EXPECT_EQ(noise.accelerometer_noise_density, simulation::kAdis16448Noise.accelerometer_noise_density);
  EXPECT_EQ(noise.accelerometer_random_walk, simulation::kAdis16448Noise.accelerometer_random_walk);
  EXPECT_EQ(noise.rate_hz, 200.0);
  EXPECT_FALSE(noise.T_BS);
  EXPECT_NE(test::read_text(out / "imu.yaml").find("update_rate: 200"), std::string::npos);

  // camchain.yaml: the rig's intrinsics, no extrinsics.
  const io::KalibrCamchain chain = io::read_kalibr_camchain(out / "camchain.yaml");
  ASSERT_EQ(chain.cameras.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(chain.cameras[c].intrinsics.kind, rig[c].intrinsics.kind);
    EXPECT_EQ(chain.cameras[c].intrinsics.parameters, rig[c].intrinsics.parameters);
    EXPECT_EQ(chain.cameras[c].intrinsics.width, 512);
    EXPECT_FALSE(chain.cameras[c].T_cam_imu);
    EXPECT_FALSE(chain.cameras[c].timeshift_cam_imu_ns);
    EXPECT_FALSE(chain.cameras[c].T_cn_cnm1);
  }

  // aprilgrid.yaml: the default board.
  const calibration::CalibrationTarget target = io::read_kalibr_target(out / "aprilgrid.yaml");
  const auto* grid = std::get_if<calibration::AprilGrid>(&target.geometry());
  ASSERT_NE(grid, nullptr);
  EXPECT_EQ(grid->tag_cols, 6);
  EXPECT_EQ(grid->tag_rows, 6);
  EXPECT_EQ(grid->tag_size_m, 0.088);
  EXPECT_EQ(grid->tag_spacing, 0.3);

  // The truth chain: T_cam_imu's matrix and the time shift exactly the rig's, T_cn_cnm1 for cam1.
  const io::KalibrCamchain truth_chain = io::read_kalibr_camchain(out / "truth-camchain-imucam.yaml");
  ASSERT_EQ(truth_chain.cameras.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    ASSERT_TRUE(truth_chain.cameras[c].T_cam_imu);
    EXPECT_EQ(truth_chain.cameras[c].T_cam_imu->matrix, rig[c].T_c_i.matrix()) << c;
    EXPECT_EQ(truth_chain.cameras[c].timeshift_cam_imu_ns, rig[c].time_offset_ns);
    EXPECT_EQ(truth_chain.cameras[c].intrinsics.parameters, rig[c].intrinsics.parameters);
  }
  EXPECT_FALSE(truth_chain.cameras[0].T_cn_cnm1);
  ASSERT_TRUE(truth_chain.cameras[1].T_cn_cnm1);
  EXPECT_TRUE(truth_chain.cameras[1].T_cn_cnm1->matrix.isApprox((rig[1].T_c_i * rig[0].T_c_i.inverse()).matrix(),
                                                                1e-12));

  // truth.json and the trajectory it names.
  const auto truth = nlohmann::json::parse(test::read_text(out / "truth.json"));
  EXPECT_EQ(truth["gravity_w"], nlohmann::json({0.0, 0.0, -9.81}));
  EXPECT_EQ(truth["biases"]["first"]["gyroscope"][2].get<double>(), expected.imu.biases.front().gyroscope.z());
  EXPECT_EQ(truth["biases"]["last"]["accelerometer"][0].get<double>(), expected.imu.biases.back().accelerometer.x());
  ASSERT_EQ(truth["cameras"].size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const Eigen::Matrix4d T = rig[c].T_c_i.matrix();
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) EXPECT_EQ(truth["cameras"][c]["T_c_i"][i][j].get<double>(), T(i, j));
    }
    EXPECT_EQ(truth["cameras"][c]["timeshift_cam_imu_ns"].get<TimeNs>(), rig[c].time_offset_ns);
  }
  ASSERT_EQ(truth["imu_trajectory"], "truth-trajectory.json");
  const auto trajectory = io::load_spline<SplitSpline<4>>(out / truth["imu_trajectory"].get<std::string>());
  EXPECT_EQ(trajectory.t_min_ns(), expected.trajectory.t_min_ns());
  EXPECT_EQ(trajectory.t_max_ns(), expected.trajectory.t_max_ns());
}

TEST_F(SimulateCalibration, SameSeedSameBytes) {
  const std::string options = "simulate --calibration --duration 2 --quiet --out-dir ";
  ASSERT_EQ(run(options + quoted(dir_ / "a") + " --seed 3").status, 0);
  ASSERT_EQ(run(options + quoted(dir_ / "b") + " --seed 3").status, 0);
  ASSERT_EQ(run(options + quoted(dir_ / "c") + " --seed 4").status, 0);
  for (const std::string& name : kFiles) {
    EXPECT_EQ(test::read_text(dir_ / "a" / name), test::read_text(dir_ / "b" / name)) << name;
  }
  EXPECT_NE(test::read_text(dir_ / "a" / "corners.csv"), test::read_text(dir_ / "c" / "corners.csv"));
  EXPECT_NE(test::read_text(dir_ / "a" / "imu0.csv"), test::read_text(dir_ / "c" / "imu0.csv"));
}

// --cams gives the intrinsics and, where it has them, the extrinsics; --target the board.
TEST_F(SimulateCalibration, GivenCamchainAndTarget) {
  const fs::path cams = file("cams.yaml",
                             "cam0:\n"
                             "  camera_model: pinhole\n"
                             "  intrinsics: [300.0, 301.0, 320.0, 240.0]\n"
                             "  distortion_model: radtan\n"
                             "  distortion_coeffs: [0.01, -0.002, 0.0001, 0.0002]\n"
                             "  resolution: [640, 480]\n"
                             "  rostopic: /left\n"
                             "  T_cam_imu:\n"
                             "  - [-1.0, 0.0, 0.0, 0.05]\n"
                             "  - [0.0, -1.0, 0.0, 0.01]\n"
                             "  - [0.0, 0.0, 1.0, -0.02]\n"
                             "  - [0.0, 0.0, 0.0, 1.0]\n"
                             "  timeshift_cam_imu: 0.0015\n"
                             "cam1:\n"
                             "  camera_model: pinhole\n"
                             "  intrinsics: [300.0, 300.0, 320.0, 240.0]\n"
                             "  distortion_model: radtan\n"
                             "  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]\n"
                             "  resolution: [640, 480]\n");
  const fs::path board = file("board.yaml",
                              "target_type: 'checkerboard'\ntargetCols: 7\ntargetRows: 6\n"
                              "rowSpacingMeters: 0.05\ncolSpacingMeters: 0.05\n");
  const fs::path out = dir_ / "rec";
  const test::ToolRun r = run("simulate --calibration --duration 3 --camera-rate 10 --pixel-sigma 0 --cams " +
                              quoted(cams) + " --target " + quoted(board) + " --out-dir " + quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out / "checkerboard.yaml"));
  EXPECT_FALSE(fs::exists(out / "aprilgrid.yaml"));
  const calibration::CalibrationTarget target = io::read_kalibr_target(out / "checkerboard.yaml");
  ASSERT_EQ(target.type(), calibration::TargetType::kCheckerboard);
  EXPECT_EQ(target.corner_count(), 42);

  const io::KalibrCamchain chain = io::read_kalibr_camchain(out / "camchain.yaml");
  ASSERT_EQ(chain.cameras.size(), 2u);
  EXPECT_EQ(chain.cameras[0].intrinsics.width, 640);
  EXPECT_EQ(chain.cameras[0].rostopic, "/left");
  EXPECT_FALSE(chain.cameras[0].T_cam_imu);

  const io::KalibrCamchain truth = io::read_kalibr_camchain(out / "truth-camchain-imucam.yaml");
  const std::vector<simulation::SimulatedCamera> rig = simulation::tum_vi_like_rig();
  ASSERT_TRUE(truth.cameras[0].T_cam_imu);
  EXPECT_EQ(truth.cameras[0].T_cam_imu->matrix(0, 0), -1.0);
  EXPECT_EQ(truth.cameras[0].T_cam_imu->matrix(0, 3), 0.05);
  EXPECT_EQ(truth.cameras[0].timeshift_cam_imu_ns, 1'500'000);
  // cam1 has no extrinsics in the file: the default rig's.
  ASSERT_TRUE(truth.cameras[1].T_cam_imu);
  EXPECT_EQ(truth.cameras[1].T_cam_imu->matrix, rig[1].T_c_i.matrix());
  EXPECT_EQ(truth.cameras[1].timeshift_cam_imu_ns, rig[1].time_offset_ns);

  // Noise-free corners at 10 Hz, ids inside the checkerboard, pixels inside 640 x 480.
  const std::vector<io::CornerFrame> frames = io::read_corner_observations(
      out / "corners.csv", {.corner_count = 42, .camera_count = 2, .image_sizes = {{640, 480}, {640, 480}}});
  ASSERT_FALSE(frames.empty());
  const auto json = nlohmann::json::parse(test::read_text(out / "truth.json"));
  EXPECT_EQ(json["camera_rate_hz"].get<double>(), 10.0);
  EXPECT_EQ(json["pixel_sigma_px"].get<double>(), 0.0);
}

TEST_F(SimulateCalibration, BadOptionsAndInputs) {
  const fs::path out_dir = dir_ / "o";
  // Each refusal: the arguments, the exit status and what stderr must say.
  const auto expect_error = [&](const std::string& args, int status, const std::string& fragment) {
    SCOPED_TRACE(args);
    const test::ToolRun refused = run("simulate --out-dir " + quoted(out_dir) + " " + args);
    EXPECT_EQ(refused.status, status) << refused.err;
    EXPECT_TRUE(refused.err.find(fragment) != std::string::npos) << "stderr: " << refused.err << "lacks: " << fragment;
  };
  expect_error("--calibration --camera-rate 0", 2, "--camera-rate: 0 is invalid; it must be finite and > 0");
  expect_error("--calibration --camera-rate -20", 2, "--camera-rate: -20 is invalid");
  expect_error("--calibration --imu-rate 0", 2, "--imu-rate: 0 is invalid");
  expect_error("--calibration --pixel-sigma -0.5", 2, "--pixel-sigma: -0.5 is invalid; it must be finite and >= 0");
  expect_error("--calibration --duration 0", 2, "--duration: 0 is invalid");
  expect_error("--calibration --duration -3", 2, "--duration: -3 is invalid");
  expect_error("--calibration --duration 0.1", 2,
               "--duration: 0.1 is invalid with --calibration; it must be at least 0.2 s");
  // Options of the other mode.
  expect_error("--calibration --trajectory drone", 2, "--trajectory");
  expect_error("--calibration --pose-rate 50", 2, "--pose-rate");
  expect_error("--calibration --gravity 0,0,-9.8", 2, "--gravity");
  expect_error("--camera-rate 20", 2, "--camera-rate");
  expect_error("--pixel-sigma 1", 2, "--pixel-sigma");
  expect_error("--cams " + quoted(dir_ / "c.yaml"), 2, "--cams");
  // Unreadable or invalid yaml: status 1 with the reader's message.
  expect_error("--calibration --cams " + quoted(dir_ / "missing.yaml"), 1, "missing.yaml");
  expect_error("--calibration --target " + quoted(dir_ / "nothere.yaml"), 1, "nothere.yaml");
  const fs::path bad_target = file("bad_target.yaml", "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 0\n");
  expect_error("--calibration --target " + quoted(bad_target), 1, "bad_target.yaml:3:");
  const fs::path three = file("three.yaml",
                              "cam0:\n  camera_model: pinhole\n  intrinsics: [300, 300, 320, 240]\n"
                              "  distortion_model: none\n  distortion_coeffs: []\n  resolution: [640, 480]\n"
                              "cam1:\n  camera_model: pinhole\n  intrinsics: [300, 300, 320, 240]\n"
                              "  distortion_model: none\n  distortion_coeffs: []\n  resolution: [640, 480]\n"
                              "cam2:\n  camera_model: pinhole\n  intrinsics: [300, 300, 320, 240]\n"
                              "  distortion_model: none\n  distortion_coeffs: []\n  resolution: [640, 480]\n");
  expect_error("--calibration --cams " + quoted(three), 1, "cam2 has no T_cam_imu");
  EXPECT_FALSE(fs::exists(out_dir / "corners.csv"));

  const test::ToolRun help = run("simulate --help");
  EXPECT_EQ(help.status, 0);
  for (const std::string& name : kFiles) EXPECT_NE(help.out.find(name), std::string::npos) << name;
  EXPECT_NE(help.out.find("--calibration"), std::string::npos);
}

// One of the files would be a directory: nothing is written.
TEST_F(SimulateCalibration, AllOrNone) {
  const fs::path out = dir_ / "rec";
  fs::create_directories(out / "truth.json");
  const test::ToolRun r = run("simulate --calibration --duration 2 --out-dir " + quoted(out));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("truth.json"), std::string::npos) << r.err;
  for (const std::string& name : kFiles) {
    if (name != "truth.json") EXPECT_FALSE(fs::exists(out / name)) << name;
  }
  EXPECT_TRUE(fs::is_directory(out / "truth.json"));
}

}  // namespace
}  // namespace liespline
