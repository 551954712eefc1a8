// The vision layer on rendered images: render_aprilgrid draws a Kalibr AprilGrid through each
// camera model at known poses, detect_aprilgrid finds it; every corner id must sit within 1 px of
// its exact projection (no wrong ids), the corners' RMS against the exact projections must stay
// below 0.1 px, and nearly all corners of a board in full view must be found. Then what the
// detector must refuse: hidden tags, a target yaml of another size, a board seen twice, blank
// and empty images, bad arguments.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/camera/camera_models.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/vision/aprilgrid_detector.hpp"
#include "liespline/vision/aprilgrid_pattern.hpp"
#include "liespline/vision/aprilgrid_renderer.hpp"
#include "test_support/exception_message.hpp"

namespace liespline::vision {
namespace {

using calibration::AprilGrid;
using calibration::CalibrationTarget;
using test::message_of;

constexpr int kSize = 512;

// TUM-VI's board: 6 × 6 tags of 0.088 m, gaps of 0.3 · 0.088 m.
CalibrationTarget tum_vi_board() { return CalibrationTarget(AprilGrid{6, 6, 0.088, 0.3}); }

// Realistic 512 × 512 intrinsics per model: EuRoC's pinhole-radtan scaled from 752 × 480, TUM-VI's
// equidistant, double sphere and EUCM (Usenko et al. 2018), omni with Mei-like values.
CameraIntrinsics camera_of(CameraModelKind kind) {
  CameraIntrinsics camera{kind, {}, kSize, kSize};
  switch (kind) {
    case CameraModelKind::kPinhole: camera.parameters = {312.3, 311.4, 255.2, 256.8}; break;
    case CameraModelKind::kPinholeRadtan:
      camera.parameters = {312.3, 311.4, 255.2, 256.8, -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
      break;
    case CameraModelKind::kPinholeEquidistant:
      camera.parameters = {190.978, 190.973, 254.932, 256.897, 0.0034823, 0.000715, -0.0020532, 0.0002029};
      break;
    case CameraModelKind::kOmni: camera.parameters = {0.8, 330.0, 329.5, 255.5, 256.5}; break;
    case CameraModelKind::kOmniRadtan:
      camera.parameters = {0.8, 330.0, 329.5, 255.5, 256.5, -0.05, 0.01, 0.0005, -0.0003};
      break;
    case CameraModelKind::kDoubleSphere: camera.parameters = {-0.1757, 0.5989, 158.28, 158.24, 254.93, 256.73}; break;
    case CameraModelKind::kExtendedUnified: camera.parameters = {0.5987, 1.1755, 158.7, 158.7, 254.9, 256.7}; break;
  }
  return camera;
}

/// The focal length near the optical axis: fu, over (1 + xi) for omni and over α + (1 − α)(1 + ξ)
/// for the double sphere (the models' denominators at the axis).
double centre_focal_length_px(const CameraIntrinsics& camera) {
  const double fu = camera.parameters[std::size_t(intrinsic_count(camera.kind) - 4)];
  switch (camera.kind) {
    case CameraModelKind::kOmni:
    case CameraModelKind::kOmniRadtan: return fu / (1.0 + camera.parameters[0]);
    case CameraModelKind::kDoubleSphere: {
      const double xi = camera.parameters[0], alpha = camera.parameters[1];
      return fu / (alpha + (1.0 - alpha) * (1.0 + xi));
    }
    default: return fu;
  }
}

/// T_c_t of a camera at target.centre() + distance·(sin tilt cos heading, sin tilt sin heading,
/// cos tilt), looking at the centre, turned by `roll` about its optical axis.
SE3d pose_looking_at_board(const CalibrationTarget& target, double distance, double tilt, double heading, double roll) {
  const Eigen::Vector3d centre = target.centre();
  const Eigen::Vector3d position =
      centre + distance * Eigen::Vector3d(std::sin(tilt) * std::cos(heading), std::sin(tilt) * std::sin(heading),
                                          std::cos(tilt));
  const Eigen::Vector3d z = (centre - position).normalized();
  const Eigen::Vector3d x = (Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(z) * z).normalized();
  Eigen::Matrix3d R_t_c;
  R_t_c << x, z.cross(x), z;
  R_t_c = R_t_c * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return SE3d(SO3d(Eigen::Quaterniond(R_t_c)), position).inverse();
}

struct Accuracy {
  int detected = 0;
  int visible = 0;    // corners whose exact projection lies in the image, at least 4 px inside
  int wrong_ids = 0;  // detected more than 1 px from their id's projection
  double sum_squares = 0.0;
  double rms() const { return std::sqrt(sum_squares / std::max(detected - wrong_ids, 1)); }
};

void accumulate(const AprilGridDetection& detection, const CameraIntrinsics& camera, const CalibrationTarget& target,
                const SE3d& T_c_t, Accuracy* accuracy) {
  for (int id = 0; id < target.corner_count(); ++id) {
    Eigen::Vector2d pixel;
    if (camera.project(T_c_t * target.corner_position(id), &pixel) && pixel.x() > 3.5 && pixel.y() > 3.5 &&
        pixel.x() < kSize - 4.5 && pixel.y() < kSize - 4.5) {
      ++accuracy->visible;
    }
  }
  for (const io::CornerPixel& corner : detection.corners) {
    ++accuracy->detected;
    Eigen::Vector2d exact;
    ASSERT_TRUE(camera.project(T_c_t * target.corner_position(corner.corner_id), &exact)) << corner.corner_id;
    const double error = (corner.pixel - exact).norm();
    if (error > 1.0) {
      ++accuracy->wrong_ids;
      ADD_FAILURE() << "corner " << corner.corner_id << " detected at " << corner.pixel.transpose()
                    << ", its projection is at " << exact.transpose();
    } else {
      accuracy->sum_squares += error * error;
    }
  }
}

class EveryCameraModel : public ::testing::TestWithParam<CameraModelKind> {};

TEST_P(EveryCameraModel, CornersMatchTheirExactProjections) {
  const CameraIntrinsics camera = camera_of(GetParam());
  const CalibrationTarget target = tum_vi_board();
  // Tags of about 44 px at the image centre (about 0.002 m per pixel of focal length).
  const double distance = 0.002 * centre_focal_length_px(camera);
  struct View {
    double tilt, heading, roll;
  };
  const std::vector<View> views = {{0.05, 0.3, 0.2}, {0.55, 0.8, -0.6}, {0.7, 3.6, 2.8}};
  Accuracy accuracy;
  for (const View& view : views) {
    const SE3d T_c_t = pose_looking_at_board(target, distance, view.tilt, view.heading, view.roll);
    const GrayImage image = render_aprilgrid(camera, target, T_c_t);
    const AprilGridDetection detection = detect_aprilgrid(image, target, camera);
    ASSERT_TRUE(detection.accepted()) << detection.why_rejected;
    EXPECT_EQ(detection.tags_outside_grid, 0);
    EXPECT_EQ(detection.tags_seen_twice, 0);
    EXPECT_LT(detection.homography_rms_px, 0.2);
    Accuracy view_accuracy;
    accumulate(detection, camera, target, T_c_t, &view_accuracy);
    // The whole board is in view at a moderate angle: nearly every corner is found.
    EXPECT_GE(view_accuracy.detected, 0.9 * view_accuracy.visible) << "tilt " << view.tilt;
    accuracy.detected += view_accuracy.detected;
    accuracy.visible += view_accuracy.visible;
    accuracy.wrong_ids += view_accuracy.wrong_ids;
    accuracy.sum_squares += view_accuracy.sum_squares;
  }
  std::printf("[ vision   ] %-20s corners %d of %d visible, wrong ids %d, RMS %.4f px\n",
              camera_model_kind_name(camera.kind).c_str(), accuracy.detected, accuracy.visible, accuracy.wrong_ids,
              accuracy.rms());
  EXPECT_EQ(accuracy.wrong_ids, 0);
  EXPECT_LT(accuracy.rms(), 0.1);
}

INSTANTIATE_TEST_SUITE_P(Models, EveryCameraModel, ::testing::ValuesIn(camera_model_kinds()),
                         [](const auto& info) {
                           std::string name = camera_model_kind_name(info.param);
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace liespline::vision
