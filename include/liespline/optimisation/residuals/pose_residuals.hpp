#pragma once
// Residuals of pose measurements (motion capture, ground truth, a fixed prior) on either pose
// model, each r = W·e with a square-root information W:
//
//   PoseResidual         e = Log(X_meas⁻¹·X(t)) ∈ R^6, (ρ, φ) ordered like the SE(3) tangent,
//                        with X(t) = (R(t), p(t)) for both models
//   OrientationResidual  e = Log(R_meas⁻¹·R(t))
//   PositionResidual     e = p(t) + R(t)·ℓ − p_meas (ℓ with ResidualOptions::lever_arm)
//
// Parameter blocks: the model's trajectory blocks (pose_models.hpp; the split model takes only
// the rotation blocks for an orientation, only the position blocks for a position without lever
// arm), then τ double[1] with ResidualOptions::estimate_time_offset.
//
// Jacobians: ∂e = J_r⁻¹(e)·(Rᵀ∂p, ∂φ) for the pose (X⁻¹X' = Exp(Rᵀδp, δφ) to first order),
// J_r⁻¹(e)·∂φ for the orientation, ∂p − R ℓ∧ ∂φ for the position; ∂/∂τ is ∂/∂t, with
// d/dt (Rᵀṗ, ω) = body twist and d/dt (Rℓ) = R(ω × ℓ).

#include <utility>

#include <Eigen/Core>

#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"
#include "liespline/optimisation/residuals/cost_functions.hpp"
#include "liespline/optimisation/residuals/pose_models.hpp"
#include "liespline/optimisation/residuals/residual_options.hpp"
#include "liespline/optimisation/residuals/segment_location.hpp"
#include "liespline/optimisation/sqrt_information.hpp"

namespace liespline {

namespace detail {

/// What every pose-model residual shares: where it is evaluated, its weight, the trajectory
/// blocks it reads, the optional τ block after them, and the templated residual
/// r = W·Derived::error(kinematics, blocks).
template <class Derived, class Model, PoseNeeds Needs, int Residuals, class ExtraBlocks, ResidualOptions Options>
class PoseModelResidual {
 protected:
  static constexpr PoseNeeds kNeeds = PoseNeeds{Needs.rotation, Needs.angular_velocity, Needs.position,
                                                Needs.linear_acceleration, Needs.time || Options.estimate_time_offset};
  using Trajectory = typename Model::template Layout<kNeeds>;

 public:
  static constexpr int kResiduals = Residuals;
  using Layout = ConcatLayouts<Trajectory, ExtraBlocks,
                               OptionalBlocks<Options.estimate_time_offset, BlockLayout<Rn<double, 1>>>>;
  static constexpr int kTrajectoryBlocks = Trajectory::count;
  static constexpr int kTimeOffsetBlock = Layout::count - 1;  ///< if estimated

  const SegmentLocation& location() const { return at_; }
  const SqrtInformation<Residuals>& sqrt_information() const { return W_; }

  template <class T>
  bool operator()(const T* const* p, T* r) const {
    weigh(static_cast<const Derived&>(*this).error(kinematics(p), p), r);
    return true;
  }

  /// The u-independent part of the trajectory's Jacobians, shared by every residual of one
  /// segment and sensor (segment_batch.hpp).
  using Segment = typename Model::template Segment<kNeeds>;
  static Segment prepare_segment(const double* const* p) { return Model::template prepare<kNeeds>(p); }

  /// The trajectory and its Jacobians at this residual's time, and that time as u. Residuals that
  /// take it in their evaluate_with_jacobians (CornerResidual) share it when consecutive samples
  /// of a batch have the same u (segment_batch.hpp): the corners of one image.
  using TrajectoryEvaluation = decltype(Model::template kinematics_with_jacobians<kNeeds>(
      std::declval<const Segment&>(), 0.0, 0.0));
  double trajectory_u(const double* const* p) const { return derived().evaluation_u(p); }
  TrajectoryEvaluation evaluate_trajectory(const Segment& segment, const double* const* p) const {
    return kinematics_with_jacobians(segment, p);
  }
  /// The trajectory at this residual's time without Jacobians, for any scalar (shared likewise).
  template <class T>
  PoseKinematics<T> trajectory_kinematics(const T* const* p) const {
    return kinematics(p);
  }

  /// r and J (tangent) from the parameter blocks alone: one measurement per Ceres block.
  bool evaluate_with_jacobians(const double* const* p, double* r, Eigen::Matrix<double, Residuals, Layout::tangent_size>& J) const {
    return static_cast<const Derived&>(*this).evaluate_with_jacobians(prepare_segment(p), p, r, J);
  }

 protected:
  PoseModelResidual(const SegmentLocation& at, const SqrtInformation<Residuals>& W, const char* what)
      : at_(at), W_(check_sqrt_information<Residuals>(W, what)) {
    check_location(at, what);
  }

  template <class T>
  T evaluation_u(const T* const* p) const {
    if constexpr (Options.estimate_time_offset) return detail::evaluation_u(at_, p[kTimeOffsetBlock]);
    else return T(at_.u);
  }
  // Derived may define its own evaluation_u (a corner's rolling-shutter row time); else this one.
  template <class T>
  PoseKinematics<T> kinematics(const T* const* p) const {
    return Model::template kinematics<kNeeds>(p, derived().evaluation_u(p), T(at_.inv_dt));
  }
  auto kinematics_with_jacobians(const Segment& segment, const double* const* p) const {
    return Model::template kinematics_with_jacobians<kNeeds>(segment, derived().evaluation_u(p), at_.inv_dt);
  }
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
  /// r = W·e for any scalar.
  template <class T>
  void weigh(const Eigen::Matrix<T, Residuals, 1>& e, T* r) const {
    Eigen::Map<Eigen::Matrix<T, Residuals, 1>> out(r);
    out = W_.template cast<T>() * e;
  }
  /// Stores W·∂e/∂trajectory and, with τ, W·∂e/∂t.
  template <class Jacobian, class TrajectoryRows, class TimeRows>
  void weigh_jacobians(const TrajectoryRows& d_trajectory, const TimeRows& d_time, Jacobian& J) const {
    J.template leftCols<Trajectory::tangent_size>() = W_ * d_trajectory;
    if constexpr (Options.estimate_time_offset) J.col(Layout::tangent_offsets[kTimeOffsetBlock]) = W_ * d_time;
  }

  SegmentLocation at_;
  SqrtInformation<Residuals> W_;
};

}  // namespace detail

template <class Model, ResidualOptions Options = ResidualOptions{}>
class PoseResidual
    : public detail::PoseModelResidual<PoseResidual<Model, Options>, Model, PoseNeeds{.rotation = true, .position = true},
                                       6, BlockLayout<>, Options> {
  using Base = detail::PoseModelResidual<PoseResidual, Model, PoseNeeds{.rotation = true, .position = true}, 6,
                                         BlockLayout<>, Options>;
  friend Base;

 public:
  PoseResidual(const SegmentLocation& at, const SE3d& measured, const SqrtInformation<6>& W)
      : Base(at, W, "pose residual"), measured_inverse_(measured.inverse()) {}

  using Base::evaluate_with_jacobians;
  bool evaluate_with_jacobians(const typename Base::Segment& segment, const double* const* p, double* r,
                               TangentJacobian<Base>& J) const {
    const auto kj = this->kinematics_with_jacobians(segment, p);
    const auto& k = kj.kinematics;
    const Eigen::Matrix<double, 6, 1> e = error(k);
    this->weigh(e, r);
    const Eigen::Matrix<double, 6, 6> Jr_inv = SE3d::right_jacobian_inverse(e);
    const Eigen::Matrix3d Rt = k.rotation.matrix().transpose();
    Eigen::Matrix<double, 6, Base::Trajectory::tangent_size> d_xi;
    d_xi << Rt * kj.position, kj.rotation;
    Eigen::Matrix<double, 6, 1> twist;
    twist << Rt * k.world_linear_velocity, k.body_angular_velocity;
    this->weigh_jacobians(Jr_inv * d_xi, Jr_inv * twist, J);
    return true;
  }

 private:
  template <class T>
  Eigen::Matrix<T, 6, 1> error(const PoseKinematics<T>& k, const T* const* = nullptr) const {
    return (measured_inverse_.template cast<T>() * SE3<T>(k.rotation, k.position)).log();
  }
  SE3d measured_inverse_;
};

template <class Model, ResidualOptions Options = ResidualOptions{}>
class OrientationResidual
    : public detail::PoseModelResidual<OrientationResidual<Model, Options>, Model, PoseNeeds{.rotation = true}, 3,
                                       BlockLayout<>, Options> {
  using Base = detail::PoseModelResidual<OrientationResidual, Model, PoseNeeds{.rotation = true}, 3, BlockLayout<>,
                                         Options>;
  friend Base;

 public:
  OrientationResidual(const SegmentLocation& at, const SO3d& measured, const SqrtInformation<3>& W)
      : Base(at, W, "orientation residual"), measured_inverse_(measured.inverse()) {}

  using Base::evaluate_with_jacobians;
  bool evaluate_with_jacobians(const typename Base::Segment& segment, const double* const* p, double* r,
                               TangentJacobian<Base>& J) const {
    const auto kj = this->kinematics_with_jacobians(segment, p);
    const Eigen::Vector3d e = error(kj.kinematics);
    this->weigh(e, r);
    const Eigen::Matrix3d Jr_inv = SO3d::right_jacobian_inverse(e);
    this->weigh_jacobians(Jr_inv * kj.rotation, Jr_inv * kj.kinematics.body_angular_velocity, J);
    return true;
  }

 private:
  template <class T>
  Eigen::Matrix<T, 3, 1> error(const PoseKinematics<T>& k, const T* const* = nullptr) const {
    return (measured_inverse_.template cast<T>() * k.rotation).log();
  }
  SO3d measured_inverse_;
};

template <class Model, ResidualOptions Options = ResidualOptions{}>
class PositionResidual
    : public detail::PoseModelResidual<PositionResidual<Model, Options>, Model,
                                       PoseNeeds{.rotation = Options.lever_arm, .position = true}, 3, BlockLayout<>,
                                       Options> {
  using Base = detail::PoseModelResidual<PositionResidual, Model,
                                         PoseNeeds{.rotation = Options.lever_arm, .position = true}, 3, BlockLayout<>,
                                         Options>;
  friend Base;

 public:
  /// A lever arm ℓ ≠ 0 needs ResidualOptions::lever_arm (the rotation blocks of the split model).
  PositionResidual(const SegmentLocation& at, const Eigen::Vector3d& measured, const SqrtInformation<3>& W,
                   const Eigen::Vector3d& lever_arm = Eigen::Vector3d::Zero())
      : Base(at, W, "position residual"),
        measured_(detail::check_finite(measured, "position residual: measured position")),
        lever_arm_(detail::check_finite(lever_arm, "position residual: lever arm")) {
    if (!Options.lever_arm && !lever_arm_.isZero(0.0)) {
      throw InvalidArgument("position residual: a non-zero lever arm needs ResidualOptions{.lever_arm = true}");
    }
  }

  using Base::evaluate_with_jacobians;
  bool evaluate_with_jacobians(const typename Base::Segment& segment, const double* const* p, double* r,
                               TangentJacobian<Base>& J) const {
    const auto kj = this->kinematics_with_jacobians(segment, p);
    const auto& k = kj.kinematics;
    this->weigh(error(k), r);
    if constexpr (Options.lever_arm) {
      const Eigen::Matrix3d R = k.rotation.matrix();
      this->weigh_jacobians(kj.position - R * SO3d::hat(lever_arm_) * kj.rotation,
                            k.world_linear_velocity + R * k.body_angular_velocity.cross(lever_arm_), J);
    } else {
      this->weigh_jacobians(kj.position, k.world_linear_velocity, J);
    }
    return true;
  }

 private:
  template <class T>
  Eigen::Matrix<T, 3, 1> error(const PoseKinematics<T>& k, const T* const* = nullptr) const {
    Eigen::Matrix<T, 3, 1> e = k.position - measured_.template cast<T>();
    if constexpr (Options.lever_arm) e += k.rotation.act(lever_arm_.template cast<T>());
    return e;
  }
  Eigen::Vector3d measured_;
  Eigen::Vector3d lever_arm_;
};

}  // namespace liespline
