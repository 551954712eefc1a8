#pragma once
// The quantities users ask of a pose trajectory, from either pose model (joint SE(3) or split
// R^3 × SO(3)), in one struct with one meaning:
//   rotation R (body → world) and position p of the body in the world frame;
//   body angular velocity ω (what a gyroscope measures), world angular velocity R·ω;
//   body angular acceleration ω̇ and jerk ω̈;
//   world linear velocity ṗ, acceleration p̈ and jerk p⃛; body linear velocity Rᵀṗ;
//   specific force Rᵀ(p̈ − g) for a world gravity vector g, e.g. (0, 0, −9.81) m/s² in a z-up
//   world (what an accelerometer measures, before bias).

#include <Eigen/Core>

#include "liespline/groups/se3.hpp"
#include "liespline/spline/split_spline.hpp"

namespace liespline {

template <class Scalar = double>
struct PoseKinematics {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  SO3<Scalar> rotation;
  Vector3 position = Vector3::Zero();
  Vector3 body_angular_velocity = Vector3::Zero();
  Vector3 body_angular_acceleration = Vector3::Zero();
  Vector3 body_angular_jerk = Vector3::Zero();
  Vector3 world_linear_velocity = Vector3::Zero();
  Vector3 world_linear_acceleration = Vector3::Zero();
  Vector3 world_linear_jerk = Vector3::Zero();

  Vector3 world_angular_velocity() const { return rotation.act(body_angular_velocity); }
  Vector3 body_linear_velocity() const { return rotation.inverse().act(world_linear_velocity); }
  /// Rᵀ(p̈ − g): the accelerometer's ideal reading for world gravity vector g.
  Vector3 specific_force(const Vector3& gravity) const {
    return rotation.inverse().act(world_linear_acceleration - gravity);
  }
};

/// From a joint SE(3) sample with body twist ξ = (v, ω): Ẋ = X ξ∧ gives
///   ṗ = R v,  p̈ = R(ω × v + v̇),  p⃛ = R(ω × (ω × v) + 2ω × v̇ + ω̇ × v + v̈)   (from eq. 74).
template <int MaxDerivative, class Scalar>
PoseKinematics<Scalar> pose_kinematics(const SplineSample<SE3<Scalar>, MaxDerivative>& s) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  PoseKinematics<Scalar> k;
  k.rotation = s.value.rotation();
  k.position = s.value.translation();
  const Vector3 v = s.body_velocity.template head<3>(), w = s.body_velocity.template tail<3>();
  const Vector3 dv = s.body_acceleration.template head<3>(), dw = s.body_acceleration.template tail<3>();
  const Vector3 ddv = s.body_jerk.template head<3>(), ddw = s.body_jerk.template tail<3>();
  k.body_angular_velocity = w;
  k.body_angular_acceleration = dw;
  k.body_angular_jerk = ddw;
  if constexpr (MaxDerivative >= kVelocity) k.world_linear_velocity = k.rotation.act(v);
  if constexpr (MaxDerivative >= kAcceleration)
    k.world_linear_acceleration = k.rotation.act(w.cross(v) + dv);
  if constexpr (MaxDerivative >= kJerk)
    k.world_linear_jerk =
        k.rotation.act(w.cross(w.cross(v)) + Scalar(2) * w.cross(dv) + dw.cross(v) + ddv);
  return k;
}

/// From a split sample: the rotation spline gives the angular quantities, the position spline
/// the linear ones directly.
template <int MaxDerivative, class Scalar>
PoseKinematics<Scalar> pose_kinematics(const SplitSample<MaxDerivative, Scalar>& s) {
  PoseKinematics<Scalar> k;
  k.rotation = s.rotation.value;
  k.position = s.position.value.vector();
  k.body_angular_velocity = s.rotation.body_velocity;
  k.body_angular_acceleration = s.rotation.body_acceleration;
  k.body_angular_jerk = s.rotation.body_jerk;
  k.world_linear_velocity = s.position.body_velocity;
  k.world_linear_acceleration = s.position.body_acceleration;
  k.world_linear_jerk = s.position.body_jerk;
  return k;
}

/// Pose kinematics of a pose spline (UniformSpline<SE3d, K> or SplitSpline<K>) at time t.
template <int MaxDerivative = kAcceleration, class PoseSpline>
auto pose_kinematics(const PoseSpline& spline, TimeNs t) {
  return pose_kinematics(spline.template evaluate<MaxDerivative>(t));
}

}  // namespace liespline
