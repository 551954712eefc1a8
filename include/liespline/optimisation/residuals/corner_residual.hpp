#pragma once
// The reprojection residual of one calibration-target corner seen by a camera rigidly mounted on
// the IMU whose trajectory the spline carries (the paper's §5.2):
//
//   p_w = T_w_t · p_t                      the corner in the world (T_w_t = 𝟙 unless estimated)
//   p_i = T_w_i(t)⁻¹ · p_w                 in the IMU frame at t = t_image + τ_c + row·δ
//   p_c = T_c_i · p_i                      in the camera frame
//   e   = π(p_c; intrinsics) − z           [px], r = W·e
//
// T_c_i maps IMU-frame points into the camera frame (Kalibr's T_cam_imu); τ_c is the camera's
// clock offset (t_imu = t_cam + τ_c, Kalibr's timeshift_cam_imu); δ is a rolling shutter's line
// delay [s/row] and row the measured corner's image row (0 for a global shutter).
//
// Parameter blocks, in this order (CameraResidualOptions says which are estimated; the others
// take the values of CameraCalibration):
//   trajectory   the model's blocks (pose_models.hpp), rotation and position
//   T_c_i        estimate_extrinsics: double[7] [q, t], LieGroupManifold<SE3d>
//   T_w_t        estimate_target_pose: double[7], LieGroupManifold<SE3d>
//   intrinsics   estimate_intrinsics: double[Camera::kParameterCount], Kalibr's order
//   δ            estimate_line_delay: double[1] [s/row]
//   τ_c          estimate_time_offset: double[1] [s], always last
//
// Jacobians (right perturbations X·Exp(ρ, φ); R = R_w_i(t), ω body rate, v = ṗ world velocity):
//   ∂p_i = p_i∧·∂φ_traj − Rᵀ·∂p_traj,       ∂p_i/∂t = −ω × p_i − Rᵀv
//   ∂p_c/∂(ρ, φ)_ci = [R_ci, −R_ci·p_i∧],   ∂p_i/∂(ρ, φ)_wt = Rᵀ·[R_wt, −R_wt·p_t∧]
//   ∂e = Π·R_ci·∂p_i (Π = ∂π/∂p_c),          ∂e/∂τ_c = Π·R_ci·∂p_i/∂t,   ∂e/∂δ = row·∂e/∂τ_c
// A corner that does not project (behind the camera, outside the model's domain) makes the
// residual return false, so that Ceres rejects the step that moved it there.

#include <Eigen/Core>

#include "liespline/groups/rn.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"
#include "liespline/optimisation/residuals/pose_residuals.hpp"

namespace liespline {

/// Which parameter blocks a corner residual estimates (see the file comment for their order).
struct CameraResidualOptions {
  bool estimate_extrinsics = true;
  bool estimate_target_pose = false;
  bool estimate_intrinsics = false;
  bool estimate_line_delay = false;
  bool estimate_time_offset = true;

  /// The trajectory part's options: τ_c is the base's time-offset block.
  constexpr ResidualOptions trajectory_options() const { return {.estimate_time_offset = estimate_time_offset}; }
};

/// Values of the blocks a corner residual does not estimate.
template <class Camera>
struct CameraCalibration {
  SE3d camera_from_imu;  ///< T_c_i
  SE3d world_from_target;  ///< T_w_t
  Eigen::Matrix<double, Camera::kParameterCount, 1> intrinsics = Eigen::Matrix<double, Camera::kParameterCount, 1>::Zero();
  double line_delay_s = 0.0;  ///< δ [s/row]
};

namespace detail {

template <class Camera, CameraResidualOptions Options>
using CameraExtraBlocks = ConcatLayouts<OptionalBlocks<Options.estimate_extrinsics, BlockLayout<SE3d>>,
                                        OptionalBlocks<Options.estimate_target_pose, BlockLayout<SE3d>>,
                                        OptionalBlocks<Options.estimate_intrinsics,
                                                       BlockLayout<Rn<double, Camera::kParameterCount>>>,
                                        OptionalBlocks<Options.estimate_line_delay, BlockLayout<Rn<double, 1>>>>;

// The trajectory at the corner's time, with ∂/∂t whenever τ_c or δ is estimated.
inline constexpr PoseNeeds corner_needs(bool line_delay) {
  return PoseNeeds{.rotation = true, .position = true, .time = line_delay};
}

}  // namespace detail

template <class Model, class Camera, CameraResidualOptions Options = CameraResidualOptions{}>
class CornerResidual
    : public detail::PoseModelResidual<CornerResidual<Model, Camera, Options>, Model,
                                       detail::corner_needs(Options.estimate_line_delay), 2,
                                       detail::CameraExtraBlocks<Camera, Options>, Options.trajectory_options()> {
  using Base = detail::PoseModelResidual<CornerResidual, Model, detail::corner_needs(Options.estimate_line_delay), 2,
                                         detail::CameraExtraBlocks<Camera, Options>, Options.trajectory_options()>;
  friend Base;
  using Intrinsics = Eigen::Matrix<double, Camera::kParameterCount, 1>;

 public:
  using Layout = typename Base::Layout;
  static constexpr int kExtrinsicsBlock = Base::kTrajectoryBlocks;                                    ///< if estimated
  static constexpr int kTargetPoseBlock = kExtrinsicsBlock + (Options.estimate_extrinsics ? 1 : 0);    ///< if estimated
  static constexpr int kIntrinsicsBlock = kTargetPoseBlock + (Options.estimate_target_pose ? 1 : 0);   ///< if estimated
  static constexpr int kLineDelayBlock = kIntrinsicsBlock + (Options.estimate_intrinsics ? 1 : 0);     ///< if estimated

  /// @param at        the segment at t_image + τ_c⁰ + row·δ⁰ (the start values of the blocks)
  /// @param corner    the corner in the target frame [m]
  /// @param measured  its pixel, the centre of the top-left pixel at (0, 0)
  /// @param row       the row that multiplies δ (the measured v; 0 for a global shutter)
  CornerResidual(const SegmentLocation& at, const Eigen::Vector3d& corner, const Eigen::Vector2d& measured,
                 const SqrtInformation<2>& W, const CameraCalibration<Camera>& fixed, double row = 0.0)
      : Base(at, W, "corner residual"),
        corner_(detail::check_finite(corner, "corner residual: target corner")),
        measured_(detail::check_finite(measured, "corner residual: measured pixel")),
        row_(row),
        line_delay_start_(fixed.line_delay_s),
        camera_from_imu_(fixed.camera_from_imu),
        world_from_target_(fixed.world_from_target),
        intrinsics_(detail::check_finite(fixed.intrinsics, "corner residual: intrinsics")) {
    detail::check_finite(Eigen::Vector2d(row, fixed.line_delay_s), "corner residual: row and line delay");
  }

  template <class T>
  bool operator()(const T* const* p, T* r) const {
    return residual(this->trajectory_kinematics(p), p, r);
  }
  /// r from the trajectory at this corner's time (trajectory_kinematics), which the corners of
  /// one image share.
  template <class T>
  bool residual(const PoseKinematics<T>& k, const T* const* p, T* r) const {
    Eigen::Matrix<T, 2, 1> pixel;
    const Eigen::Matrix<T, 3, 1> p_c =
        camera_from_imu<T>(p).act(imu_point(k, world_from_target<T>(p).act(corner_.template cast<T>())));
    if (!Camera::project(intrinsics<T>(p), p_c, &pixel)) return false;
    this->weigh(Eigen::Matrix<T, 2, 1>(pixel - measured_.template cast<T>()), r);
    return true;
  }

  using Base::evaluate_with_jacobians;
  bool evaluate_with_jacobians(const typename Base::Segment& segment, const double* const* p, double* r,
                               TangentJacobian<Base>& J) const {
    return evaluate_with_jacobians(this->evaluate_trajectory(segment, p), p, r, J);
  }
  /// From the trajectory at this corner's time (evaluate_trajectory), which the corners of one
  /// image share.
  bool evaluate_with_jacobians(const typename Base::TrajectoryEvaluation& kj, const double* const* p, double* r,
                               TangentJacobian<Base>& J) const {
    const auto& k = kj.kinematics;
    const SE3d T_ci = camera_from_imu<double>(p);
    const SE3d T_wt = world_from_target<double>(p);
    const Eigen::Vector3d p_i = imu_point(k, T_wt.act(corner_));
    const Eigen::Vector3d p_c = T_ci.act(p_i);
    Eigen::Vector2d pixel;
    Eigen::Matrix<double, 2, 3> d_pixel_d_point;
    Eigen::Matrix<double, 2, Camera::kParameterCount> d_pixel_d_intrinsics;
    if (!Camera::project(intrinsics<double>(p), p_c, &pixel, &d_pixel_d_point,
                         Options.estimate_intrinsics ? &d_pixel_d_intrinsics : nullptr)) {
      return false;
    }
    this->weigh(Eigen::Vector2d(pixel - measured_), r);
    const Eigen::Matrix3d Rt = k.rotation.matrix().transpose();
    const Eigen::Matrix3d R_ci = T_ci.rotation().matrix();
    const Eigen::Matrix<double, 2, 3> d_pixel_d_imu_point = d_pixel_d_point * R_ci;
    const Eigen::Vector3d d_imu_point_d_t = -k.body_angular_velocity.cross(p_i) - Rt * k.world_linear_velocity;
    // (2×3 · 3×3) first: the trajectory's Jacobians are 3 × 3K (split) or 3 × 6K (SE(3)) wide.
    this->weigh_jacobians((d_pixel_d_imu_point * SO3d::hat(p_i)) * kj.rotation - (d_pixel_d_imu_point * Rt) * kj.position,
                          d_pixel_d_imu_point * d_imu_point_d_t, J);
    const auto& W = this->W_;
    if constexpr (Options.estimate_extrinsics) {
      Eigen::Matrix<double, 3, 6> d_camera_point;
      d_camera_point << R_ci, -R_ci * SO3d::hat(p_i);
      J.template middleCols<6>(Layout::tangent_offsets[kExtrinsicsBlock]) = W * d_pixel_d_point * d_camera_point;
    }
    if constexpr (Options.estimate_target_pose) {
      const Eigen::Matrix3d R_wt = T_wt.rotation().matrix();
      Eigen::Matrix<double, 3, 6> d_world_point;
      d_world_point << R_wt, -R_wt * SO3d::hat(corner_);
      J.template middleCols<6>(Layout::tangent_offsets[kTargetPoseBlock]) = W * d_pixel_d_imu_point * Rt * d_world_point;
    }
    if constexpr (Options.estimate_intrinsics) {
      J.template middleCols<Camera::kParameterCount>(Layout::tangent_offsets[kIntrinsicsBlock]) =
          W * d_pixel_d_intrinsics;
    }
    if constexpr (Options.estimate_line_delay) {
      J.col(Layout::tangent_offsets[kLineDelayBlock]) = row_ * (W * d_pixel_d_imu_point * d_imu_point_d_t);
    }
    return true;
  }

  /// The intrinsics columns of a compressed frame (CornerFrameCostFunction): their count when
  /// estimated, else 0.
  static constexpr int kFrameIntrinsics = Options.estimate_intrinsics ? Camera::kParameterCount : 0;

  /// For CornerFrameCostFunction (corner_frame.hpp; T_c_i and τ_c estimated, the intrinsics
  /// optionally, nothing else): the weighted residual e and its Jacobian
  ///   N = [W·Π·R_c_i·[𝟙, −p_i∧],  W·∂π/∂θ]
  /// with respect to a rigid motion ξ = (ρ, φ) of the IMU-frame point, ∂p_i = ρ + φ × p_i, and,
  /// for Columns = 6 + kFrameIntrinsics > 6, the intrinsics θ; at the trajectory's kinematics k.
  template <int Columns>
  bool frame_jacobian(const PoseKinematics<double>& k, const double* const* p, Eigen::Vector2d& e,
                      Eigen::Matrix<double, 2, Columns>& N) const
    requires(Options.estimate_extrinsics && Options.estimate_time_offset && !Options.estimate_target_pose &&
             !Options.estimate_line_delay && (Columns == 6 || Columns == 6 + kFrameIntrinsics))
  {
    const SE3d T_ci = camera_from_imu<double>(p);
    const Eigen::Vector3d p_i = imu_point(k, world_from_target_.act(corner_));
    Eigen::Vector2d pixel;
    Eigen::Matrix<double, 2, 3> d_pixel_d_point;
    Eigen::Matrix<double, 2, Camera::kParameterCount> d_pixel_d_intrinsics;
    if (!Camera::project(intrinsics<double>(p), T_ci.act(p_i), &pixel, &d_pixel_d_point,
                         Columns > 6 ? &d_pixel_d_intrinsics : nullptr)) {
      return false;
    }
    e = this->W_ * (pixel - measured_);
    const Eigen::Matrix<double, 2, 3> D = this->W_ * d_pixel_d_point * T_ci.rotation().matrix();
    N.template leftCols<3>() = D;
    N.template middleCols<3>(3) = -D * SO3d::hat(p_i);
    if constexpr (Columns > 6) N.template rightCols<Columns - 6>() = this->W_ * d_pixel_d_intrinsics;
    return true;
  }

  const Eigen::Vector3d& corner() const { return corner_; }
  const Eigen::Vector2d& measured() const { return measured_; }

 private:
  // u at t_image + τ_c + row·δ: the base adds τ_c − τ_c⁰; the line delay's change moves it by row·(δ − δ⁰).
  template <class T>
  T evaluation_u(const T* const* p) const {
    T u = Base::evaluation_u(p);
    if constexpr (Options.estimate_line_delay) u += T(row_ * this->at_.inv_dt) * (p[kLineDelayBlock][0] - T(line_delay_start_));
    return u;
  }
  template <class T>
  static Eigen::Matrix<T, 3, 1> imu_point(const PoseKinematics<T>& k, const Eigen::Matrix<T, 3, 1>& p_w) {
    return k.rotation.inverse().act(p_w - k.position);
  }
  template <class T>
  SE3<T> camera_from_imu(const T* const* p) const {
    if constexpr (Options.estimate_extrinsics)
      return SE3<T>::from_parameters(Eigen::Map<const typename SE3<T>::Parameters>(p[kExtrinsicsBlock]));
    else return camera_from_imu_.template cast<T>();
  }
  template <class T>
  SE3<T> world_from_target(const T* const* p) const {
    if constexpr (Options.estimate_target_pose)
      return SE3<T>::from_parameters(Eigen::Map<const typename SE3<T>::Parameters>(p[kTargetPoseBlock]));
    else return world_from_target_.template cast<T>();
  }
  template <class T>
  Eigen::Matrix<T, Camera::kParameterCount, 1> intrinsics(const T* const* p) const {
    if constexpr (Options.estimate_intrinsics)
      return Eigen::Map<const Eigen::Matrix<T, Camera::kParameterCount, 1>>(p[kIntrinsicsBlock]);
    else return intrinsics_.template cast<T>();
  }

  Eigen::Vector3d corner_;
  Eigen::Vector2d measured_;
  double row_;
  double line_delay_start_;
  SE3d camera_from_imu_;
  SE3d world_from_target_;
  Intrinsics intrinsics_;
};

}  // namespace liespline
