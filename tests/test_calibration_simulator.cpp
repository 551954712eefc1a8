// The calibration recording simulator (simulation/calibration_simulator.hpp): noise-free corners
// against the truth recomputed here from the pieces, the sign of τ_c, the visibility rules, the
// default TUM-VI-like rig's coverage and excitation, the pixel-noise statistics, and bad input.

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/io/corner_observations.hpp"
#include "liespline/simulation/calibration_simulator.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "liespline/spline/uniform_spline.hpp"
#include "test_support/exception_message.hpp"

namespace liespline::simulation {
namespace {

using test::message_of;

CalibrationSimulationOptions options_for(double duration_s, double sigma_px) {
  CalibrationSimulationOptions o;
  o.motion.duration_s = duration_s;
  o.motion.seed = 3;
  o.pixel_sigma_px = sigma_px;
  o.seed = 11;
  return o;
}

// T_w_i at the IMU time of a frame, from the trajectory alone.
SE3d imu_pose(const SplitSpline<4>& trajectory, TimeNs t_imu) {
  const PoseKinematics<double> k = pose_kinematics<kValue>(trajectory, t_imu);
  return SE3d(k.rotation, k.position);
}

TEST(CalibrationSimulator, NoiseFreeCornersReprojectWithTheTruth) {
  CalibrationSimulationOptions o = options_for(8.0, 0.0);
  // A third camera of another model with a rolling shutter: pinhole-radtan 640 × 480 looking along
  // the IMU's z, 25 µs per row (12 ms readout).
  SimulatedCamera pinhole;
  pinhole.intrinsics = {CameraModelKind::kPinholeRadtan, {420.0, 421.0, 319.5, 239.5, -0.1, 0.02, 1e-4, -2e-4}, 640, 480};
  pinhole.T_c_i = SE3d(SO3d::exp(Eigen::Vector3d(0.01, 0.02, -0.03)), Eigen::Vector3d(0.1, 0.02, 0.0));
  pinhole.time_offset_ns = -1'500'000;
  pinhole.line_delay_s = 25e-6;
  o.cameras.push_back(pinhole);
  const auto sim = simulate_calibration<4>(o);
  ASSERT_EQ(sim.frames.size(), sim.ideal_frames.size());
  ASSERT_GT(sim.frames.size(), 100u);
  std::size_t corners = 0;
  std::vector<std::size_t> frames_per_camera(o.cameras.size(), 0);
  double worst = 0.0;
  for (std::size_t f = 0; f < sim.frames.size(); ++f) {
    const io::CornerFrame& frame = sim.frames[f];
    if (f > 0) {  // strictly sorted by (time, camera)
      const io::CornerFrame& previous = sim.frames[f - 1];
      EXPECT_TRUE(previous.t_ns < frame.t_ns || (previous.t_ns == frame.t_ns && previous.camera < frame.camera)) << f;
    }
    const SimulatedCamera& camera = o.cameras[std::size_t(frame.camera)];
    ++frames_per_camera[std::size_t(frame.camera)];
    const TimeNs t_imu = frame.t_ns + camera.time_offset_ns;  // Kalibr: t_imu = t_cam + τ_c
    ASSERT_GE(t_imu, sim.trajectory.t_min_ns() + o.frame_margin_ns);
    ASSERT_LE(t_imu, sim.trajectory.t_max_ns() - o.frame_margin_ns);
    ASSERT_EQ(frame.corners.size(), sim.ideal_frames[f].corners.size());
    for (std::size_t j = 0; j < frame.corners.size(); ++j) {
      const io::CornerPixel& corner = frame.corners[j];
      // The row's time: t_image + τ_c + v·δ, in whole nanoseconds.
      const TimeNs t_row = t_imu + std::llround(corner.pixel.y() * camera.line_delay_s * 1e9);
      const SE3d T_c_w = camera.T_c_i * imu_pose(sim.trajectory, t_row).inverse();
      EXPECT_EQ(corner.corner_id, sim.ideal_frames[f].corners[j].corner_id);
      EXPECT_EQ(corner.pixel, sim.ideal_frames[f].corners[j].pixel);  // σ = 0
      Eigen::Vector2d expected;
      ASSERT_TRUE(camera.intrinsics.project(T_c_w * o.target.corner_position(corner.corner_id), &expected));
      worst = std::max(worst, (corner.pixel - expected).norm());
      ++corners;
    }
  }
  EXPECT_LT(worst, 1e-9);
  for (std::size_t c = 0; c < frames_per_camera.size(); ++c) EXPECT_GT(frames_per_camera[c], 50u) << "camera " << c;
  std::printf("noise-free: %zu frames, %zu corners, worst reprojection %.3g px\n", sim.frames.size(), corners, worst);

  // The CSV writer takes the frames as they are and the reader gives them back.
  std::stringstream csv;
  io::write_corner_observations(csv, sim.frames);
  const std::vector<io::CornerFrame> read = io::read_corner_observations(csv, "simulated");
  ASSERT_EQ(read.size(), sim.frames.size());
  for (std::size_t f = 0; f < read.size(); ++f) {
    EXPECT_EQ(read[f].t_ns, sim.frames[f].t_ns);
    EXPECT_EQ(read[f].camera, sim.frames[f].camera);
    ASSERT_EQ(read[f].corners.size(), sim.frames[f].corners.size());
  }

  // The truth as a camchain-imucam would carry it.
  const std::vector<io::CameraImuCalibration> truth = sim.camera_imu_calibrations();
  ASSERT_EQ(truth.size(), o.cameras.size());
  EXPECT_EQ(truth[2].timeshift_cam_imu_ns, -1'500'000);
  EXPECT_EQ(sim.gravity, Eigen::Vector3d(0.0, 0.0, -9.81));
}

TEST(CalibrationSimulator, RollingShutterMovesTheLaterRows) {
  CalibrationSimulationOptions o = options_for(4.0, 0.0);
  o.cameras.resize(1);
  const auto global = simulate_calibration<4>(o);
  o.cameras[0].line_delay_s = 30e-6;  // 15 ms readout of 512 rows
  const auto rolling = simulate_calibration<4>(o);
  // The readout (15 ms) leaves the last exposure out: the trajectory must cover its last row.
  ASSERT_EQ(rolling.exposure_times_ns.size() + 1, global.exposure_times_ns.size());
  ASSERT_LE(rolling.exposure_times_ns.back() + 15'330'000 + o.frame_margin_ns, rolling.trajectory.t_max_ns());
  ASSERT_GT(rolling.frames.size(), 50u);
  double largest = 0.0, largest_top = 0.0;  // over all rows, and over the top 10 rows
  for (std::size_t f = 0; f < rolling.frames.size(); ++f) {
    ASSERT_EQ(global.frames[f].t_ns, rolling.frames[f].t_ns);
    for (const io::CornerPixel& r : rolling.frames[f].corners) {
      for (const io::CornerPixel& g : global.frames[f].corners) {
        if (g.corner_id != r.corner_id) continue;
        const double moved = (r.pixel - g.pixel).norm();
        largest = std::max(largest, moved);
        if (r.pixel.y() < 10.0) largest_top = std::max(largest_top, moved);
      }
    }
  }
  EXPECT_GT(largest, 1.0);
  EXPECT_LT(largest_top, 0.1 * largest);
  std::printf("rolling shutter 30 us/row: rows move by up to %.2f px (%.3f px in the top 10 rows)\n", largest,
              largest_top);
}

TEST(CalibrationSimulator, ShiftingTauShiftsTheCameraTimeStampsTheOtherWay) {
  const CalibrationSimulationOptions a = options_for(4.0, 0.5);
  CalibrationSimulationOptions b = a;
  for (SimulatedCamera& camera : b.cameras) camera.time_offset_ns += 5'000'000;
  const auto sim_a = simulate_calibration<4>(a);
  const auto sim_b = simulate_calibration<4>(b);
  ASSERT_EQ(sim_a.frames.size(), sim_b.frames.size());
  ASSERT_GT(sim_a.frames.size(), 20u);
  for (std::size_t f = 0; f < sim_a.frames.size(); ++f) {
    EXPECT_EQ(sim_b.frames[f].t_ns, sim_a.frames[f].t_ns - 5'000'000) << f;  // t_cam = t_imu − τ_c
    EXPECT_EQ(sim_b.frames[f].camera, sim_a.frames[f].camera);
    ASSERT_EQ(sim_b.frames[f].corners.size(), sim_a.frames[f].corners.size());
    for (std::size_t j = 0; j < sim_a.frames[f].corners.size(); ++j) {  // the same physical poses
      EXPECT_EQ(sim_b.frames[f].corners[j].corner_id, sim_a.frames[f].corners[j].corner_id);
      EXPECT_EQ(sim_b.frames[f].corners[j].pixel, sim_a.frames[f].corners[j].pixel);
    }
  }
  // A later stamp in the camera's clock is an earlier one by the IMU's: with τ_c larger the same
  // exposure carries a smaller t_cam; t_cam + τ_c is the exposure's IMU time either way.
  EXPECT_EQ(sim_a.frames.front().t_ns + a.cameras[std::size_t(sim_a.frames.front().camera)].time_offset_ns,
            sim_b.frames.front().t_ns + b.cameras[std::size_t(sim_b.frames.front().camera)].time_offset_ns);
}

// The angle between a camera's optical axis and the board normal facing it (−z), and whether the
// camera is above the board, from the trajectory and T_c_i.
struct ViewGeometry {
  double angle_rad;
  bool above_board;
};
ViewGeometry view_geometry(const SplitSpline<4>& trajectory, const SimulatedCamera& camera, TimeNs t_imu) {
  const SE3d T_w_c = imu_pose(trajectory, t_imu) * camera.T_c_i.inverse();
  const Eigen::Vector3d axis_w = T_w_c.rotation().act(Eigen::Vector3d::UnitZ());
  return {std::acos(std::clamp(-axis_w.z(), -1.0, 1.0)), T_w_c.translation().z() > 0.0};
}

TEST(CalibrationSimulator, DefaultRigSeesTheBoardInMostFramesAndExcitesEveryAxis) {
  const CalibrationSimulationOptions o = options_for(20.0, 0.5);
  const auto sim = simulate_calibration<4>(o);
  const int corner_count = o.target.corner_count();
  const auto needed = std::size_t(std::ceil(o.min_visible_fraction * corner_count));
  double max_angle = 0.0;
  for (const io::CornerFrame& frame : sim.frames) {
    const SimulatedCamera& camera = o.cameras[std::size_t(frame.camera)];
    const ViewGeometry view = view_geometry(sim.trajectory, camera, frame.t_ns + camera.time_offset_ns);
    EXPECT_LE(view.angle_rad, o.max_view_angle_rad) << frame.t_ns;
    EXPECT_TRUE(view.above_board) << frame.t_ns;
    max_angle = std::max(max_angle, view.angle_rad);
    EXPECT_GE(frame.corners.size(), needed) << frame.t_ns;
    for (const io::CornerPixel& corner : frame.corners) {
      EXPECT_GE(corner.pixel.x(), 0.0);
      EXPECT_LE(corner.pixel.x(), camera.intrinsics.width - 1.0);
      EXPECT_GE(corner.pixel.y(), 0.0);
      EXPECT_LE(corner.pixel.y(), camera.intrinsics.height - 1.0);
    }
  }
  const double possible = double(sim.exposure_times_ns.size() * o.cameras.size());
  const double kept_fraction = double(sim.frames.size()) / possible;
  EXPECT_GT(kept_fraction, 0.8);
  double mean_corners = 0.0;
  for (const io::CornerFrame& frame : sim.frames) mean_corners += double(frame.corners.size());
  mean_corners /= double(sim.frames.size());

  // Gyro RMS per axis (ideal readings, IMU frame): the calibration needs every axis turned.
  Eigen::Vector3d sum_squares = Eigen::Vector3d::Zero();
  for (const ImuSample& s : sim.imu.ideal) sum_squares += s.gyro.cwiseAbs2();
  const Eigen::Vector3d gyro_rms = (sum_squares / double(sim.imu.ideal.size())).cwiseSqrt();
  for (int axis = 0; axis < 3; ++axis) EXPECT_GT(gyro_rms(axis), 0.3) << "axis " << axis;
  std::printf("default rig, 20 s: %zu of %.0f frames kept (%.1f %%), %.1f of %d corners per frame, largest view "
              "angle %.1f deg, gyro RMS (%.3f, %.3f, %.3f) rad/s\n",
              sim.frames.size(), possible, 100.0 * kept_fraction, mean_corners, corner_count,
              max_angle * 180.0 / std::numbers::pi, gyro_rms.x(), gyro_rms.y(), gyro_rms.z());
}

TEST(CalibrationSimulator, TighterLimitsRejectFramesByTheirRules) {
  CalibrationSimulationOptions o = options_for(10.0, 0.0);
  // A narrow pinhole camera (±22° × ±17°), which often sees only part of the board, beside the rig.
  SimulatedCamera narrow;
  narrow.intrinsics = {CameraModelKind::kPinhole, {800.0, 800.0, 319.5, 239.5}, 640, 480};
  narrow.T_c_i = SE3d(SO3d::exp(Eigen::Vector3d(0.0, 0.0, 0.5)), Eigen::Vector3d(0.05, 0.0, 0.0));
  o.cameras.push_back(narrow);
  o.max_view_angle_rad = 25.0 * std::numbers::pi / 180.0;
  o.min_visible_fraction = 0.9;
  const auto sim = simulate_calibration<4>(o);
  CalibrationSimulationOptions loose = o;
  loose.max_view_angle_rad = 0.5 * std::numbers::pi;
  loose.min_visible_fraction = 0.0;
  const auto all = simulate_calibration<4>(loose);
  ASSERT_GT(sim.frames.size(), 0u);
  ASSERT_LT(sim.frames.size(), all.frames.size());
  // Every frame of the loose run is kept by the tight one exactly when both rules allow it.
  std::size_t next = 0, rejected_by_angle = 0, rejected_by_count = 0;
  const auto needed = std::size_t(std::ceil(0.9 * o.target.corner_count()));
  for (const io::CornerFrame& frame : all.frames) {
    const SimulatedCamera& camera = o.cameras[std::size_t(frame.camera)];
    const double angle = view_geometry(all.trajectory, camera, frame.t_ns + camera.time_offset_ns).angle_rad;
    const bool angle_ok = angle <= o.max_view_angle_rad, count_ok = frame.corners.size() >= needed;
    rejected_by_angle += !angle_ok;
    rejected_by_count += angle_ok && !count_ok;
    const bool kept = next < sim.frames.size() && sim.frames[next].t_ns == frame.t_ns &&
                      sim.frames[next].camera == frame.camera;
    EXPECT_EQ(kept, angle_ok && count_ok) << frame.t_ns << " camera " << frame.camera;
    if (kept) ++next;
  }
  EXPECT_EQ(next, sim.frames.size());
  EXPECT_GT(rejected_by_angle, 0u);
  EXPECT_GT(rejected_by_count, 0u);
  std::size_t partial = 0;  // the image border drops corners
  for (const io::CornerFrame& frame : all.frames) partial += int(frame.corners.size()) < o.target.corner_count();
  EXPECT_GT(partial, 0u);
  std::printf("25 deg, 90 %% of corners: %zu of %zu frames kept (%zu over the angle, %zu too few corners; %zu "
              "frames with corners outside the image)\n",
              sim.frames.size(), all.frames.size(), rejected_by_angle, rejected_by_count, partial);
}

// A camera just below the board's plane, beside it, looking down at 60° from the normal towards
// the board: the corners project into the image and the view angle is allowed, but it sees the
// board's back. Along an SE(3) spline (the other pose model), standing still.
TEST(CalibrationSimulator, TheBoardsBackIsNotSeen) {
  CalibrationSimulationOptions o = options_for(1.0, 0.0);
  o.cameras.resize(1);
  const double s = std::sin(std::numbers::pi / 3), c = std::cos(std::numbers::pi / 3);
  Eigen::Matrix3d R_w_c;
  R_w_c.col(0) = Eigen::Vector3d(-c, 0.0, -s);
  R_w_c.col(1) = Eigen::Vector3d::UnitY();
  R_w_c.col(2) = Eigen::Vector3d(s, 0.0, -c);  // the optical axis
  const auto stand_at = [&](double z) {
    const SE3d T_w_c(SO3d::from_matrix(R_w_c), Eigen::Vector3d(-0.4, 0.33, z));
    return UniformSpline<SE3d, 4>(o.motion.t0_ns, 100'000'000, std::vector<SE3d>(8, T_w_c * o.cameras[0].T_c_i));
  };
  const UniformSpline<SE3d, 4> below = stand_at(-0.05);
  const SE3d T_c_w = o.cameras[0].T_c_i * below.evaluate(below.t_min_ns()).value.inverse();
  std::size_t in_image = 0;
  for (int j = 0; j < o.target.corner_count(); ++j) {
    Eigen::Vector2d pixel;
    in_image += o.cameras[0].intrinsics.project(T_c_w * o.target.corner_position(j), &pixel) && pixel.x() >= 0.0 &&
                pixel.y() >= 0.0 && pixel.x() <= 511.0 && pixel.y() <= 511.0;
  }
  EXPECT_EQ(in_image, std::size_t(o.target.corner_count()));
  const auto sim = simulate_calibration(o, below);
  EXPECT_EQ(sim.exposure_times_ns.size(), 7u);
  EXPECT_TRUE(sim.frames.empty());
  // The same view from just above the plane sees the board's front.
  const auto above = simulate_calibration(o, stand_at(0.05));
  EXPECT_EQ(above.frames.size(), 7u);
}

TEST(CalibrationSimulator, PixelNoiseHasItsSigma) {
  constexpr double kSigma = 0.8;
  const auto sim = simulate_calibration<4>(options_for(20.0, kSigma));
  const auto clean = simulate_calibration<4>(options_for(20.0, 0.0));
  // The noisy run's ideal pixels are the noise-free run's (corners near the border may be dropped
  // in one run only; match by frame and corner id).
  std::vector<double> du, dv;
  std::size_t c = 0;
  for (std::size_t f = 0; f < sim.frames.size(); ++f) {
    while (c < clean.frames.size() && (clean.frames[c].t_ns < sim.frames[f].t_ns ||
                                       (clean.frames[c].t_ns == sim.frames[f].t_ns &&
                                        clean.frames[c].camera < sim.frames[f].camera))) {
      ++c;
    }
    ASSERT_LT(c, clean.frames.size());
    ASSERT_EQ(clean.frames[c].t_ns, sim.frames[f].t_ns);
    ASSERT_EQ(clean.frames[c].camera, sim.frames[f].camera);
    std::size_t k = 0;
    for (const io::CornerPixel& corner : sim.frames[f].corners) {
      while (k < clean.frames[c].corners.size() && clean.frames[c].corners[k].corner_id < corner.corner_id) ++k;
      if (k == clean.frames[c].corners.size() || clean.frames[c].corners[k].corner_id != corner.corner_id) continue;
      const Eigen::Vector2d residual = corner.pixel - clean.frames[c].corners[k].pixel;
      du.push_back(residual.x());
      dv.push_back(residual.y());
    }
  }
  const std::size_t n = du.size();
  // The sample std of n N(0, σ²) deviates has a relative standard deviation of 1/√(2n); 5 of those
  // must fit in the 3 % the simulator promises, i.e. n ≥ 13 900.
  const double tolerance = 5.0 / std::sqrt(2.0 * double(n));
  ASSERT_LT(tolerance, 0.03) << n << " corners";
  const auto stats = [&](const std::vector<double>& v) {
    double sum = 0.0, squares = 0.0;
    for (const double x : v) sum += x, squares += x * x;
    return std::pair<double, double>(sum / double(v.size()), std::sqrt(squares / double(v.size())));
  };
  const auto [mean_u, std_u] = stats(du);
  const auto [mean_v, std_v] = stats(dv);
  EXPECT_NEAR(std_u / kSigma, 1.0, tolerance);
  EXPECT_NEAR(std_v / kSigma, 1.0, tolerance);
  EXPECT_NEAR(mean_u, 0.0, 5.0 * kSigma / std::sqrt(double(n)));
  EXPECT_NEAR(mean_v, 0.0, 5.0 * kSigma / std::sqrt(double(n)));
  std::printf("pixel noise sigma %.2f px over %zu corners: std (%.4f, %.4f) px, ratio (%.4f, %.4f), tolerance %.4f, "
              "mean (%.2g, %.2g) px\n",
              kSigma, n, std_u, std_v, std_u / kSigma, std_v / kSigma, tolerance, mean_u, mean_v);
}

TEST(CalibrationSimulator, BadInputNamesTheValue) {
  const auto error = [](const CalibrationSimulationOptions& o) {
    return message_of<InvalidArgument>([&] { simulate_calibration<4>(o); });
  };
  CalibrationSimulationOptions o = options_for(2.0, 0.5);
  o.camera_rate_hz = 0.0;
  EXPECT_NE(error(o).find("camera rate = 0 Hz"), std::string::npos) << error(o);
  o.camera_rate_hz = -20.0;
  EXPECT_NE(error(o).find("camera rate = -20 Hz"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.imu.rate_hz = 0.0;
  EXPECT_NE(error(o).find("IMU rate = 0 Hz"), std::string::npos) << error(o);
  o.imu.rate_hz = -200.0;
  EXPECT_NE(error(o).find("IMU rate = -200 Hz"), std::string::npos) << error(o);
  o = options_for(2.0, -0.1);
  EXPECT_NE(error(o).find("pixel sigma [px] = -0.10000000000000001"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.cameras.clear();
  EXPECT_NE(error(o).find("no cameras"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.cameras[1].intrinsics.parameters.pop_back();
  EXPECT_NE(error(o).find("camera 1: camera parameters of ds-none: 5 given; the model wants 6"), std::string::npos)
      << error(o);
  o = options_for(2.0, 0.5);
  o.cameras[0].intrinsics.kind = CameraModelKind::kPinholeRadtan;  // 6 parameters for 8
  EXPECT_NE(error(o).find("camera 0: camera parameters of pinhole-radtan: 6 given; the model wants 8"), std::string::npos)
      << error(o);
  o = options_for(2.0, 0.5);
  o.cameras[0].intrinsics.width = 0;
  EXPECT_NE(error(o).find("camera 0: camera resolution 0 x 512"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.cameras[1].time_offset_ns = 20 * kNanosecondsPerSecond;
  EXPECT_NE(error(o).find("camera 1: time offset tau_c = 20000000000 ns"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.min_visible_fraction = 1.5;
  EXPECT_NE(error(o).find("min_visible_fraction = 1.5"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.max_view_angle_rad = 0.0;
  EXPECT_NE(error(o).find("max_view_angle_rad = 0 rad"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.frame_margin_ns = -1;
  EXPECT_NE(error(o).find("frame_margin_ns = -1 ns"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.frame_margin_ns = 2 * kNanosecondsPerSecond;
  EXPECT_NE(error(o).find("shorter than twice frame_margin_ns = 2000000000 ns"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.imu.noise.gyroscope_noise_density = -1.0;
  EXPECT_NE(error(o).find("gyroscope_noise_density = -1"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.imu.imu_to_body = SO3d::exp(Eigen::Vector3d(0.0, 0.1, 0.0));
  EXPECT_NE(error(o).find("imu.imu_to_body must be the identity"), std::string::npos) << error(o);
  o = options_for(2.0, 0.5);
  o.cameras[0].line_delay_s = -1e-6;
  EXPECT_NE(error(o).find("camera 0: line delay -9.9999999999999995e-07 s/row is invalid"), std::string::npos)
      << error(o);
  o.cameras[0].line_delay_s = 1e-3;  // 0.511 s readout at 20 Hz
  EXPECT_NE(error(o).find("camera 0: line delay 0.001 s/row is invalid"), std::string::npos) << error(o);
}

}  // namespace
}  // namespace liespline::simulation
