// Calibration targets (Kalibr's AprilGrid and checkerboard corner numbering, hand-computed
// positions, tag ownership, validation) and the calibration motion of the simulator (smooth,
// looking at the board, every axis excited).

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/simulation/calibration_motion.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "test_support/exception_message.hpp"

namespace liespline::calibration {
namespace {

using test::message_of;

void expect_position(const CalibrationTarget& target, int id, double x, double y) {
  const Eigen::Vector3d p = target.corner_position(id);
  EXPECT_NEAR(p.x(), x, 1e-15) << "corner " << id;
  EXPECT_NEAR(p.y(), y, 1e-15) << "corner " << id;
  EXPECT_EQ(p.z(), 0.0) << "corner " << id;
}

// TUM-VI's aprilgrid.yaml: 6 × 6 tags of 0.088 m, gaps of 0.3 · 0.088 = 0.0264 m, so a tag
// column starts every 0.1144 m.
TEST(AprilGrid, CornerPositionsFollowKalibrsNumbering) {
  const CalibrationTarget target(AprilGrid{6, 6, 0.088, 0.3});
  EXPECT_EQ(target.type(), TargetType::kAprilGrid);
  EXPECT_EQ(target.corner_rows(), 12);
  EXPECT_EQ(target.corner_cols(), 12);
  EXPECT_EQ(target.corner_count(), 144);
  EXPECT_EQ(target.tag_count(), 36);
  expect_position(target, 0, 0.0, 0.0);       // row 0, col 0: tag 0's first corner
  expect_position(target, 1, 0.088, 0.0);     // col 1: the far edge of tag column 0
  expect_position(target, 2, 0.1144, 0.0);    // col 2: tag column 1 starts after the gap
  expect_position(target, 3, 0.2024, 0.0);    // 0.1144 + 0.088
  expect_position(target, 11, 0.66, 0.0);     // col 11: 5 · 0.1144 + 0.088
  expect_position(target, 12, 0.0, 0.088);    // row 1, col 0
  expect_position(target, 26, 0.1144, 0.1144);  // row 2, col 2
  expect_position(target, 143, 0.66, 0.66);   // row 11, col 11: the last corner
  EXPECT_NEAR((target.centre() - Eigen::Vector3d(0.33, 0.33, 0.0)).norm(), 0.0, 1e-15);
}

TEST(AprilGrid, TagsOwnTheirFourCornersInKalibrsOrder) {
  const CalibrationTarget target(AprilGrid{6, 6, 0.088, 0.3});
  EXPECT_EQ(target.tag_corners(0), (std::array<int, 4>{0, 1, 13, 12}));
  EXPECT_EQ(target.tag_corners(7), (std::array<int, 4>{26, 27, 39, 38}));  // tag (1, 1)
  EXPECT_EQ(target.tag_corners(35), (std::array<int, 4>{130, 131, 143, 142}));
  // Every corner belongs to exactly one tag, and tag_of_corner agrees with tag_corners.
  std::set<int> seen;
  for (int tag = 0; tag < target.tag_count(); ++tag) {
    for (const int corner : target.tag_corners(tag)) {
      EXPECT_TRUE(seen.insert(corner).second) << "corner " << corner;
      EXPECT_EQ(target.tag_of_corner(corner), tag) << "corner " << corner;
    }
  }
  EXPECT_EQ(seen.size(), 144u);
  // A tag's corners span a tag_size square: first to second along x, second to third along y.
  const auto corners = target.tag_corners(14);
  EXPECT_NEAR((target.corner_position(corners[1]) - target.corner_position(corners[0])).x(), 0.088, 1e-15);
  EXPECT_NEAR((target.corner_position(corners[2]) - target.corner_position(corners[1])).y(), 0.088, 1e-15);
}

TEST(AprilGrid, NonSquareGridCountsRowsAndColumnsSeparately) {
  const CalibrationTarget target(AprilGrid{4, 3, 0.05, 0.25});
  EXPECT_EQ(target.corner_cols(), 8);
  EXPECT_EQ(target.corner_rows(), 6);
  EXPECT_EQ(target.corner_count(), 48);
  EXPECT_EQ(target.tag_count(), 12);
  EXPECT_EQ(target.tag_corners(5), (std::array<int, 4>{18, 19, 27, 26}));  // tag (1, 1)
  expect_position(target, 47, 3 * 0.0625 + 0.05, 2 * 0.0625 + 0.05);
}

TEST(Checkerboard, CornerPositionsFollowKalibrsNumbering) {
  const CalibrationTarget target(Checkerboard{6, 7, 0.05, 0.04});  // 6 cols (x), 7 rows (y)
  EXPECT_EQ(target.type(), TargetType::kCheckerboard);
  EXPECT_EQ(target.corner_count(), 42);
  expect_position(target, 0, 0.0, 0.0);
  expect_position(target, 1, 0.04, 0.0);     // col 1: col spacing along x
  expect_position(target, 5, 0.2, 0.0);      // the last corner of row 0
  expect_position(target, 6, 0.0, 0.05);     // row 1: row spacing along y
  expect_position(target, 13, 0.04, 0.10);   // row 2, col 1
  expect_position(target, 41, 0.2, 0.3);     // row 6, col 5
  EXPECT_NE(message_of<InvalidArgument>([&] { (void)target.tag_count(); }).find("needs an aprilgrid"),
            std::string::npos);
}

TEST(CalibrationTarget, CornerIdsOutsideTheGridAreRejected) {
  const CalibrationTarget target(AprilGrid{6, 6, 0.088, 0.3});
  EXPECT_TRUE(target.is_valid_corner(0));
  EXPECT_TRUE(target.is_valid_corner(143));
  EXPECT_FALSE(target.is_valid_corner(144));
  EXPECT_FALSE(target.is_valid_corner(-1));
  const std::string message = message_of<InvalidArgument>([&] { (void)target.corner_position(144); });
  EXPECT_NE(message.find("corner id 144"), std::string::npos) << message;
  EXPECT_NE(message.find("[0, 143]"), std::string::npos) << message;
  EXPECT_NE(message_of<InvalidArgument>([&] { (void)target.tag_corners(36); }).find("[0, 35]"), std::string::npos);
}

TEST(CalibrationTarget, InvalidGeometryNamesTheValueAndTheRange) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto april = [](AprilGrid g) { return message_of<InvalidArgument>([&] { CalibrationTarget target(g); }); };
  const auto board = [](Checkerboard b) { return message_of<InvalidArgument>([&] { CalibrationTarget target(b); }); };
  const auto expect_has = [](const std::string& message, const std::string& part) {
    EXPECT_NE(message.find(part), std::string::npos) << "'" << message << "' lacks '" << part << "'";
  };
  expect_has(april({0, 6, 0.088, 0.3}), "tagCols) = 0 is invalid; it must be in [1, 10000]");
  expect_has(april({6, -2, 0.088, 0.3}), "tagRows) = -2");
  expect_has(april({6, 6, 0.0, 0.3}), "tagSize) = 0 m is invalid; it must be finite and > 0");
  expect_has(april({6, 6, nan, 0.3}), "tagSize) = nan");
  expect_has(april({6, 6, 0.088, -0.1}), "tagSpacing) = -0.1 is invalid; it must be finite and >= 0");
  expect_has(april({6, 6, 0.088, std::numeric_limits<double>::infinity()}), "tagSpacing) = inf");
  expect_has(board({1, 7, 0.05, 0.05}), "targetCols) = 1 is invalid; it must be in [2, 10000]");
  expect_has(board({6, 10001, 0.05, 0.05}), "targetRows) = 10001");
  expect_has(board({6, 7, -0.05, 0.05}), "rowSpacingMeters) = -0.05 m");
  expect_has(board({6, 7, 0.05, nan}), "colSpacingMeters) = nan m");
  EXPECT_NO_THROW(CalibrationTarget(AprilGrid{1, 1, 0.1, 0.0}));  // one tag, no gap
}

}  // namespace
}  // namespace liespline::calibration

namespace liespline::simulation {
namespace {

using test::message_of;

detail::Pose pose_at(const detail::CalibrationMotion& motion, double t) { return motion(t); }

// The closed form is C-infinity: a central difference of the position and of the rotation agrees
// with one of half the step (to the step's second order), and the second differences stay below
// the waves' largest acceleration.
TEST(CalibrationMotion, ClosedFormIsSmooth) {
  const Eigen::Vector3d centre(0.33, 0.33, 0.0);
  const detail::CalibrationMotion motion(7, centre);
  constexpr double h = 1e-3;
  for (double t = 0.0; t < 20.0; t += 0.137) {
    const auto velocity = [&](double step) {
      return Eigen::Vector3d((pose_at(motion, t + step).position - pose_at(motion, t - step).position) / (2 * step));
    };
    const auto angular_velocity = [&](double step) {
      return Eigen::Vector3d((pose_at(motion, t - step).rotation.inverse() * pose_at(motion, t + step).rotation).log() /
                             (2 * step));
    };
    EXPECT_LT((velocity(h) - velocity(h / 2)).norm(), 1e-5) << "t = " << t;
    EXPECT_LT((angular_velocity(h) - angular_velocity(h / 2)).norm(), 1e-4) << "t = " << t;
    const Eigen::Vector3d second_difference =
        (pose_at(motion, t + h).position - 2 * pose_at(motion, t).position + pose_at(motion, t - h).position) / (h * h);
    EXPECT_LT(second_difference.norm(), 10.0) << "t = " << t;  // Σ a·(2πf)²: 2.9, 4.7, 3.4 m/s² per axis
  }
}

TEST(CalibrationMotion, StaysAboveTheBoardLookingAtItsCentre) {
  CalibrationMotionOptions options;
  options.duration_s = 60.0;
  options.board_centre_w = Eigen::Vector3d(0.33, 0.33, 0.0);
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    options.seed = seed;
    const SplitSpline<4> truth = calibration_trajectory<4>(options);
    double largest_angle = 0.0, nearest = 1e9, farthest = 0.0;
    Eigen::Array2d offset_peak = Eigen::Array2d::Zero();
    Eigen::Array3d turn_peak = Eigen::Array3d::Zero();
    const SO3d facing_down = SO3d::from_matrix(Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal().toDenseMatrix());
    for (TimeNs t = truth.t_min_ns(); t <= truth.t_max_ns(); t += 10'000'000) {
      const auto k = pose_kinematics<kValue>(truth, t);
      const Eigen::Vector3d to_centre = options.board_centre_w - k.position;
      const Eigen::Vector3d optical_axis = k.rotation.matrix().col(2);
      largest_angle = std::max(largest_angle, std::acos(std::clamp(optical_axis.dot(to_centre.normalized()), -1.0, 1.0)));
      nearest = std::min(nearest, k.position.z());
      farthest = std::max(farthest, k.position.z());
      offset_peak = offset_peak.max((k.position - options.board_centre_w).head<2>().array().abs());
      // The rig's rotation from facing straight down (camera z along world −z).
      const Eigen::Vector3d turn = (facing_down.inverse() * k.rotation).log();
      turn_peak = turn_peak.max(turn.array().abs());
    }
    // The tilts bound the angle by acos(cos 0.44 · cos 0.44) = 35.0°; the spline rounds a little.
    EXPECT_LT(largest_angle * 180.0 / std::numbers::pi, 36.0) << "seed " << seed;
    EXPECT_GT(nearest, 0.6) << "seed " << seed;
    EXPECT_LT(farthest, 1.2) << "seed " << seed;
    EXPECT_GT(farthest - nearest, 0.3) << "seed " << seed;  // the distance varies, too
    for (int axis = 0; axis < 2; ++axis) {  // sways of ±0.23 m along x and y
      EXPECT_GT(offset_peak(axis), 0.2) << "seed " << seed << " axis " << axis;
      EXPECT_LT(offset_peak(axis), 0.3) << "seed " << seed << " axis " << axis;
    }
    for (int axis = 0; axis < 3; ++axis) {  // about ±37–43° per axis
      EXPECT_GT(turn_peak(axis), 0.55) << "seed " << seed << " axis " << axis;
      EXPECT_LT(turn_peak(axis), 0.8) << "seed " << seed << " axis " << axis;
    }
  }
}

// What an IMU would see: the body angular velocity and the world acceleration of the
// ground-truth spline, per axis.
TEST(CalibrationMotion, ExcitesEveryRotationAndTranslationAxis) {
  CalibrationMotionOptions options;
  options.duration_s = 60.0;
  const SplitSpline<4> truth = calibration_trajectory<4>(options);
  Eigen::Array3d omega_sq = Eigen::Array3d::Zero(), accel_sq = Eigen::Array3d::Zero();
  Eigen::Array3d omega_peak = Eigen::Array3d::Zero();
  int n = 0;
  for (TimeNs t = truth.t_min_ns(); t <= truth.t_max_ns(); t += 5'000'000, ++n) {
    const auto k = pose_kinematics<kAcceleration>(truth, t);
    const Eigen::Array3d omega = k.body_angular_velocity.array();
    omega_sq += omega.square();
    omega_peak = omega_peak.max(omega.abs());
    accel_sq += k.world_linear_acceleration.array().square();
  }
  const Eigen::Array3d omega_rms = (omega_sq / n).sqrt();
  const Eigen::Array3d accel_rms = (accel_sq / n).sqrt();
  for (int axis = 0; axis < 3; ++axis) {
    // Waves of 0.36–0.5 rad at 0.34–0.53 Hz and 0.08 rad at 1.2–1.5 Hz: about 1 rad/s RMS.
    EXPECT_GT(omega_rms(axis), 0.7) << "axis " << axis;
    EXPECT_LT(omega_peak(axis), 6.0) << "axis " << axis;  // a hand-held sweep, not a spin
    // 0.18–0.22 m at 0.31–0.43 Hz and 0.05–0.06 m at 1–1.3 Hz: about 1.7–2.6 m/s² RMS.
    EXPECT_GT(accel_rms(axis), 0.8) << "axis " << axis;
  }
}

TEST(CalibrationMotion, DeterministicPerSeedAndValidatesOptions) {
  CalibrationMotionOptions options;
  options.duration_s = 2.0;
  const auto a = calibration_trajectory<4>(options);
  const auto b = calibration_trajectory<4>(options);
  options.seed = 2;
  const auto c = calibration_trajectory<4>(options);
  EXPECT_EQ(a.control_point_parameters(10), b.control_point_parameters(10));
  EXPECT_NE(a.control_point_parameters(10), c.control_point_parameters(10));
  options.duration_s = kMaxReferenceDurationS;
  options.knot_spacing_ns = 1'000'000'000'000;  // few knots: the limit's duration without its memory
  EXPECT_NO_THROW(calibration_trajectory<4>(options));
  options.knot_spacing_ns = 20'000'000;
  for (const double duration : {0.0, -1.0, 2e6, std::numeric_limits<double>::quiet_NaN()}) {
    options.duration_s = duration;
    EXPECT_THROW(calibration_trajectory<4>(options), InvalidArgument) << duration;
  }
  options.duration_s = 1.0;
  options.board_centre_w.x() = std::numeric_limits<double>::infinity();
  EXPECT_NE(message_of<InvalidArgument>([&] { calibration_trajectory<4>(options); }).find("board_centre_w"),
            std::string::npos);
}

}  // namespace
}  // namespace liespline::simulation
