#pragma once
// Which Jacobians an evaluation computes, as a compile-time value: the caller pays only for what
// it asks for (a velocity Jacobian does not compute the acceleration, nor store value blocks).
//
//   evaluate_with_jacobians<kVelocityJacobian | kTimeJacobian>(spline, t)
//
// `time` adds, for each requested quantity, its Jacobian with respect to the evaluation time
// (per second), which is the next time derivative; it needs one more derivative order.

namespace liespline {

struct JacobianRequest {
  bool value = false;         ///< value X(t), through its right error Log(X⁻¹X')
  bool velocity = false;      ///< body velocity ω
  bool acceleration = false;  ///< body acceleration ω̇
  bool jerk = false;          ///< body jerk ω̈
  bool time = false;          ///< ∂/∂t of every requested quantity

  constexpr JacobianRequest operator|(const JacobianRequest& o) const {
    return {value || o.value, velocity || o.velocity, acceleration || o.acceleration,
            jerk || o.jerk, time || o.time};
  }
  /// Whether the Jacobian of derivative order n (0 = value … 3 = jerk) is requested.
  constexpr bool quantity(int n) const {
    return n == 0 ? value : n == 1 ? velocity : n == 2 ? acceleration : n == 3 ? jerk : false;
  }
  /// Highest requested derivative order, −1 if no control-point Jacobian is requested.
  constexpr int highest_quantity() const {
    return jerk ? 3 : acceleration ? 2 : velocity ? 1 : value ? 0 : -1;
  }
  /// Derivative order the evaluation has to reach (one more for the time Jacobians).
  constexpr int derivatives_needed() const {
    const int q = highest_quantity() < 0 ? 0 : highest_quantity();
    return time ? q + 1 : q;
  }
};

inline constexpr JacobianRequest kValueJacobian{.value = true};
inline constexpr JacobianRequest kVelocityJacobian{.velocity = true};
inline constexpr JacobianRequest kAccelerationJacobian{.acceleration = true};
inline constexpr JacobianRequest kJerkJacobian{.jerk = true};
inline constexpr JacobianRequest kTimeJacobian{.time = true};

/// Member type of a result for a quantity that was not requested: it has no data and no
/// operator[], so reading it is a compile error rather than garbage.
struct NotRequested {};

}  // namespace liespline
