#pragma once
// The result of one spline evaluation: the value and, up to MaxDerivative, the body-frame
// derivatives. For a Lie group, body velocity ω is defined by Ẋ = X·ω∧ (for SO(3) the angular
// velocity a gyroscope measures; for SE(3) the body twist (v, ω)); body acceleration is ω̇ and
// body jerk is ω̈ (the supplement's naming). On R^n body and world coincide and these are the
// ordinary derivatives ṗ, p̈, p⃛. All derivatives are per second.

#include "liespline/groups/lie_group.hpp"

namespace liespline {

/// Which derivatives to compute: each level includes the ones below it.
enum Derivatives : int { kValue = 0, kVelocity = 1, kAcceleration = 2, kJerk = 3 };

template <LieGroup G, int MaxDerivative>
struct SplineSample {
  static_assert(MaxDerivative >= kValue && MaxDerivative <= kJerk, "derivatives up to jerk");
  using Tangent = typename G::Tangent;

  G value;
  Tangent body_velocity = Tangent::Zero();      ///< ω,  valid if MaxDerivative ≥ 1
  Tangent body_acceleration = Tangent::Zero();  ///< ω̇,  valid if MaxDerivative ≥ 2
  Tangent body_jerk = Tangent::Zero();          ///< ω̈,  valid if MaxDerivative ≥ 3
};

}  // namespace liespline
