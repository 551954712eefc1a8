#pragma once
// Kalibr camera chains: camchain.yaml (kalibr_calibrate_cameras) and camchain-imucam.yaml
// (kalibr_calibrate_imu_camera), read with yaml-cpp and written as Kalibr writes them.
//
//   cam0:
//     camera_model: pinhole            # pinhole, omni, ds, eucm
//     intrinsics: [fu, fv, pu, pv]     # the model's intrinsics in Kalibr's order (camera_model.hpp)
//     distortion_model: radtan         # none, radtan, equidistant (the valid pairs: camera_models.hpp)
//     distortion_coeffs: [k1, k2, r1, r2]
//     resolution: [width, height]
//     rostopic: /cam0/image_raw        # optional
//     cam_overlaps: [1]                # optional
//     T_cam_imu: [[...], [...], [...], [0, 0, 0, 1]]   # optional: maps IMU-frame points into the camera frame
//     timeshift_cam_imu: 0.0           # optional, seconds: t_imu = t_cam + timeshift_cam_imu
//   cam1:
//     ...
//     T_cn_cnm1: [[...] x 4]           # optional: maps cam0-frame points into the cam1 frame
//
// Cameras must be cam0 .. camN-1, each once. Other keys inside a camera are ignored (Kalibr adds
// none, but tools do); any other top-level key is an error.

#include <cstdint>
#include <filesystem>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liespline/camera/camera_models.hpp"
#include "liespline/core/time.hpp"
#include "liespline/groups/se3.hpp"

namespace liespline::io {

/// A rigid transform as a Kalibr file gives it: the 4×4 matrix exactly as read (so that writing it
/// back reproduces the file's numbers; a quaternion round trip would not) and the same transform
/// as an SE3d (its rotation re-orthonormalised through the quaternion).
struct KalibrTransform {
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  SE3d pose;

  /// InvalidArgument unless `matrix` is finite with bottom row (0, 0, 0, 1) and an orthonormal
  /// rotation block (|RᵀR − 𝟙| ≤ 1e-6, det +1); `name` names it in the message.
  static KalibrTransform from_matrix(const Eigen::Matrix4d& matrix, const std::string& name = "transform");
  static KalibrTransform from_pose(const SE3d& pose);
};

/// One camera of a chain.
struct KalibrCamera {
  CameraIntrinsics intrinsics;
  std::optional<std::string> rostopic;
  std::optional<std::vector<int>> cam_overlaps;
  std::optional<KalibrTransform> T_cam_imu;   ///< IMU frame → this camera's frame
  /// timeshift_cam_imu in nanoseconds: t_imu = t_cam + shift. The file's seconds are rounded to
  /// the nearest nanosecond (seconds_to_ns) and written back as ns · 1e-9 s.
  std::optional<TimeNs> timeshift_cam_imu_ns;
  std::optional<KalibrTransform> T_cn_cnm1;   ///< previous camera's frame → this camera's frame
};

struct KalibrCamchain {
  std::vector<KalibrCamera> cameras;  ///< cameras[i] is "cam<i>"
};

/// Reads a camchain.yaml or camchain-imucam.yaml. TextFormatError (source:line:column, naming the
/// camera, the key and the valid values) for invalid YAML, a key given twice, a top-level key that
/// is not cam0..camN-1 in sequence, a missing key, an unknown camera_model / distortion_model pair
/// (listing the valid ones), the wrong number of intrinsics or distortion_coeffs (saying how many
/// the model wants), a non-finite number, a resolution ≤ 0, a transform that is not 4×4 rigid
/// (see KalibrTransform), or a time shift outside int64 nanoseconds (|t| < 9.2e9 s). FileError if
/// the file cannot be read.
KalibrCamchain read_kalibr_camchain(std::istream& in, const std::string& source);
KalibrCamchain read_kalibr_camchain(const std::filesystem::path& path);

/// Writes `chain` in Kalibr's layout, doubles with 17 significant digits, so that reading the
/// result gives `chain` back bit for bit. InvalidArgument for a camera read_kalibr_camchain would
/// reject (CameraIntrinsics::check, non-rigid transforms).
void write_kalibr_camchain(std::ostream& out, const KalibrCamchain& chain);

/// The result of a camera–IMU calibration for one camera.
struct CameraImuCalibration {
  SE3d T_cam_imu;                  ///< IMU frame → camera frame
  TimeNs timeshift_cam_imu_ns = 0; ///< t_imu = t_cam + shift
};

/// The camchain-imucam.yaml content: `chain` with each camera's T_cam_imu and timeshift_cam_imu
/// from `calibrations` (one per camera, in order), and, for every camera after the first,
/// T_cn_cnm1 = T_cn_imu · T_cnm1_imu⁻¹. InvalidArgument if the counts differ.
KalibrCamchain with_imu_calibration(const KalibrCamchain& chain, const std::vector<CameraImuCalibration>& calibrations);

/// write_kalibr_camchain(out, with_imu_calibration(chain, calibrations)).
void write_kalibr_camchain_imucam(std::ostream& out, const KalibrCamchain& chain,
                                  const std::vector<CameraImuCalibration>& calibrations);

}  // namespace liespline::io
