#pragma once
// Rendered AprilGrid scenes shared by the vision tests and bench/bench_aprilgrid_detection.cpp:
// TUM-VI's board, a realistic 512 × 512 camera per model, and a camera pose looking at the board.

#include <cmath>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/camera/camera_models.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"

namespace liespline::test {

using calibration::AprilGrid;
using calibration::CalibrationTarget;

inline constexpr int kSize = 512;

// TUM-VI's board: 6 × 6 tags of 0.088 m, gaps of 0.3 · 0.088 m.
inline CalibrationTarget tum_vi_board() { return CalibrationTarget(AprilGrid{6, 6, 0.088, 0.3}); }

// Realistic 512 × 512 intrinsics per model: EuRoC's pinhole-radtan scaled from 752 × 480, TUM-VI's
// equidistant, double sphere and EUCM (Usenko et al. 2018), omni with Mei-like values.
inline CameraIntrinsics camera_of(CameraModelKind kind) {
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
inline double centre_focal_length_px(const CameraIntrinsics& camera) {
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
inline SE3d pose_looking_at_board(const CalibrationTarget& target, double distance, double tilt, double heading, double roll) {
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

}  // namespace liespline::test
