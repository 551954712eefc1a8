#pragma once
// The per-increment Jacobians of the spline Jacobians: J_r(x) with Exp(x), and J_r⁻¹(d) with
// d = Log(E), each from the group's fused pair where it offers one (SO(3), SE(3): one set of
// transcendentals for both), from the separate functions of the LieGroup concept otherwise.

#include <utility>

#include "liespline/groups/lie_group.hpp"

namespace liespline::detail {

/// Exp(x) and J_r(x), fused where the group offers it (one sin/cos for SO(3)).
template <LieGroup G>
std::pair<G, typename G::Jacobian> exp_and_right_jacobian(const typename G::Tangent& x) {
  if constexpr (requires { G::exp_and_right_jacobian(x); }) {
    return G::exp_and_right_jacobian(x);
  } else {
    return {G::exp(x), G::right_jacobian(x)};
  }
}

/// d = Log(E) and J_r⁻¹(d), fused where the group offers it (SO(3): no trigonometric call).
template <LieGroup G>
std::pair<typename G::Tangent, typename G::Jacobian> log_and_right_jacobian_inverse(const G& E) {
  if constexpr (requires { E.log_and_right_jacobian_inverse(); }) {
    return E.log_and_right_jacobian_inverse();
  } else {
    const typename G::Tangent d = E.log();
    return {d, G::right_jacobian_inverse(d)};
  }
}

/// J_r⁻¹(d_j) for a known (cached) d_j = Log(X_{j−1}⁻¹X_j): from the increment itself where
/// that is cheaper than from d_j.
template <LieGroup G>
typename G::Jacobian increment_right_jacobian_inverse(const G& X_prev, const G& X_next,
                                                      const typename G::Tangent& d) {
  if constexpr (requires { X_prev.right_jacobian_inverse_of_log(d); }) {
    return (X_prev.inverse() * X_next).right_jacobian_inverse_of_log(d);
  } else {
    return G::right_jacobian_inverse(d);
  }
}

}  // namespace liespline::detail
