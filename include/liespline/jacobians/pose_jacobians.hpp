#pragma once
// Jacobians of the derived pose quantities — world linear velocity ṗ, world linear acceleration
// p̈ and specific force f = Rᵀ(p̈ − g) — with respect to the K control points, for both pose
// models, as 3 × 6 blocks with columns (translation, rotation) like the SE(3) tangent:
//
//  * joint SE(3): δ = (ρ, φ) perturbs X_m·Exp(δ); the translation moves by R_m ρ (body frame).
//  * split R^3 × SO(3): δ = (δp, δφ) perturbs (p_m + δp, R_m·Exp(δφ)); the translation moves by
//    δp (world frame). A 7-parameter [q, t] control point thus has one 6-DoF tangent ordered
//    (translation, rotation) in both models.
//
// Derivation in docs/jacobians.md §5. g is the world gravity vector, e.g. (0, 0, −9.81) m/s².

#include <cstddef>
#include <type_traits>

#include <Eigen/Core>

#include "liespline/groups/se3.hpp"
#include "liespline/jacobians/spline_jacobians.hpp"
#include "liespline/spline/pose_kinematics.hpp"

namespace liespline {

struct PoseJacobianRequest {
  bool linear_velocity = false;      ///< world ṗ
  bool linear_acceleration = false;  ///< world p̈
  bool specific_force = false;       ///< Rᵀ(p̈ − g)

  constexpr PoseJacobianRequest operator|(const PoseJacobianRequest& o) const {
    return {linear_velocity || o.linear_velocity, linear_acceleration || o.linear_acceleration,
            specific_force || o.specific_force};
  }
  constexpr bool needs_acceleration() const { return linear_acceleration || specific_force; }

  /// The group Jacobians each model needs for this request.
  constexpr JacobianRequest se3_request() const {
    return {.value = true, .velocity = true, .acceleration = needs_acceleration()};
  }
  constexpr JacobianRequest split_rotation_request() const { return {.value = specific_force}; }
  constexpr JacobianRequest split_position_request() const {
    return {.velocity = linear_velocity, .acceleration = needs_acceleration()};
  }
};

inline constexpr PoseJacobianRequest kLinearVelocityJacobian{.linear_velocity = true};
inline constexpr PoseJacobianRequest kLinearAccelerationJacobian{.linear_acceleration = true};
inline constexpr PoseJacobianRequest kSpecificForceJacobian{.specific_force = true};

template <int K, PoseJacobianRequest Request, class Scalar = double>
struct PoseJacobians {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Block = Eigen::Matrix<Scalar, 3, 6>;  ///< columns (translation, rotation) of a control point
  template <bool Requested>
  using Blocks = std::conditional_t<Requested, std::array<Block, K>, NotRequested>;

  std::size_t first_index = 0;
  /// Rotation, position and the linear quantities of the request (others are left zero).
  PoseKinematics<Scalar> kinematics;
  [[no_unique_address]] Blocks<Request.linear_velocity> linear_velocity;          ///< ∂ṗ/∂δ_m
  [[no_unique_address]] Blocks<Request.linear_acceleration> linear_acceleration;  ///< ∂p̈/∂δ_m
  [[no_unique_address]] Blocks<Request.specific_force> specific_force;            ///< ∂f/∂δ_m
};

/// From joint SE(3) Jacobians (request at least Request.se3_request()). With body twist (v, w),
/// a_b = w × v + v̇ and the rotation part ∂φ of the value's right error:
///   ∂ṗ = R(∂v − v∧ ∂φ),  ∂p̈ = R(∂a_b − a_b∧ ∂φ),  ∂f = ∂a_b − (Rᵀg)∧ ∂φ   (f = a_b − Rᵀg),
///   ∂a_b = w∧ ∂v − v∧ ∂w + ∂v̇                                        (docs/jacobians.md (P1)–(P3))
template <PoseJacobianRequest Request, int K, class Scalar, JacobianRequest GroupRequest>
PoseJacobians<K, Request, Scalar> pose_jacobians(const SegmentJacobians<SE3<Scalar>, K, GroupRequest>& jac,
                                                 const Eigen::Matrix<Scalar, 3, 1>& gravity) {
  constexpr JacobianRequest kNeeded = Request.se3_request();
  static_assert(GroupRequest.value && GroupRequest.velocity &&
                    (GroupRequest.acceleration || !kNeeded.acceleration),
                "pass SE(3) Jacobians computed with at least Request.se3_request()");
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Rows = Eigen::Matrix<Scalar, 3, 6>;
  PoseJacobians<K, Request, Scalar> out;
  out.first_index = jac.first_index;
  out.kinematics = pose_kinematics(jac.sample);
  const Matrix3 R = jac.sample.value.rotation().matrix();
  const Vector3 v = jac.sample.body_velocity.template head<3>();
  const Vector3 w = jac.sample.body_velocity.template tail<3>();
  const Matrix3 v_hat = SO3<Scalar>::hat(v);
  for (int m = 0; m < K; ++m) {
    const Rows d_phi = jac.value[m].template bottomRows<3>();
    const Rows d_v = jac.velocity[m].template topRows<3>();
    if constexpr (Request.linear_velocity) out.linear_velocity[m] = R * (d_v - v_hat * d_phi);  // (P1)
    if constexpr (Request.needs_acceleration()) {
      const Vector3 a_b = w.cross(v) + jac.sample.body_acceleration.template head<3>();
      const Rows d_a_b = SO3<Scalar>::hat(w) * d_v - v_hat * jac.velocity[m].template bottomRows<3>() +
                         jac.acceleration[m].template topRows<3>();
      if constexpr (Request.linear_acceleration)
        out.linear_acceleration[m] = R * (d_a_b - SO3<Scalar>::hat(a_b) * d_phi);  // (P2)
      if constexpr (Request.specific_force)
        out.specific_force[m] = d_a_b - SO3<Scalar>::hat(R.transpose() * gravity) * d_phi;  // (P3)
    }
  }
  return out;
}

/// From split Jacobians (rotation and position requests at least Request.split_*_request()).
/// Position blocks are b_s^(n)·𝟙; only f depends on the rotation:
///   ∂f/∂p_m = Rᵀ·∂p̈/∂p_m,  ∂f/∂R_m = (Rᵀ(p̈ − g))∧·∂R/∂R_m            (docs/jacobians.md (P4))
template <PoseJacobianRequest Request, int K, class Scalar, JacobianRequest RotationRequest,
          JacobianRequest PositionRequest>
PoseJacobians<K, Request, Scalar> pose_jacobians(
    const SplitJacobians<K, RotationRequest, PositionRequest, Scalar>& jac,
    const Eigen::Matrix<Scalar, 3, 1>& gravity) {
  static_assert((RotationRequest.value || !Request.specific_force) &&
                    (PositionRequest.velocity || !Request.linear_velocity) &&
                    (PositionRequest.acceleration || !Request.needs_acceleration()),
                "pass split Jacobians computed with at least Request.split_*_request()");
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  PoseJacobians<K, Request, Scalar> out;
  out.first_index = jac.first_index;
  auto& kin = out.kinematics;
  kin.rotation = jac.rotation.sample.value;
  kin.position = jac.position.sample.value.vector();
  kin.world_linear_velocity = jac.position.sample.body_velocity;
  kin.world_linear_acceleration = jac.position.sample.body_acceleration;
  const Matrix3 Rt = kin.rotation.matrix().transpose();
  for (int m = 0; m < K; ++m) {
    if constexpr (Request.linear_velocity) {
      out.linear_velocity[m].template leftCols<3>() = jac.position.velocity[m];
      out.linear_velocity[m].template rightCols<3>().setZero();
    }
    if constexpr (Request.linear_acceleration) {
      out.linear_acceleration[m].template leftCols<3>() = jac.position.acceleration[m];
      out.linear_acceleration[m].template rightCols<3>().setZero();
    }
    if constexpr (Request.specific_force) {
      out.specific_force[m].template leftCols<3>() = Rt * jac.position.acceleration[m];
      out.specific_force[m].template rightCols<3>() =
          SO3<Scalar>::hat(kin.specific_force(gravity)) * jac.rotation.value[m];
    }
  }
  return out;
}

/// Pose Jacobians of a joint SE(3) spline at time t.
template <PoseJacobianRequest Request, int K>
PoseJacobians<K, Request> evaluate_pose_jacobians(const UniformSpline<SE3d, K>& spline, TimeNs t,
                                                  const Eigen::Vector3d& gravity) {
  return pose_jacobians<Request>(evaluate_with_jacobians<Request.se3_request()>(spline, t), gravity);
}

/// Pose Jacobians of a split spline at time t.
template <PoseJacobianRequest Request, int K>
PoseJacobians<K, Request> evaluate_pose_jacobians(const SplitSpline<K>& spline, TimeNs t,
                                                  const Eigen::Vector3d& gravity) {
  return pose_jacobians<Request>(
      evaluate_with_jacobians<Request.split_rotation_request(), Request.split_position_request()>(spline, t),
      gravity);
}

}  // namespace liespline
