#pragma once
// Analytic Jacobians of one spline segment with respect to its K control points, computed with
// the values in one O(k) pass (docs/jacobians.md; math.md §3; supplement (89)–(99)).
//
// Convention. Control points are perturbed on the right, X_m ⊞ δ = X_m·Exp(δ) (a ceres::Manifold
// Plus); a group-valued output is differentiated through its right error Log(X(t)⁻¹ X'(t));
// vector outputs (ω, ω̇, ω̈) plainly. Block m of a quantity is ∂quantity/∂δ_m, DoF × DoF, for
// control point first_index + m. See left_perturbation.hpp for the convention of basalt.
//
// Scheme, for any Lie group (SO(3) falls out with Adj = R and [a, b] = a × b):
//  forward  j = 1 … K−1: the recurrences (75) for ω^(j+1), ω̇^(j+1), ω̈^(j+1), and their local
//           Jacobians with respect to d_j, eqs. (J0)–(J3) of docs/jacobians.md;
//  backward j = K−1 … 1: carry P_j = Adj_{(A_{j+1}⋯A_{K−1})⁻¹} and the tail's body velocity s_j
//           and acceleration ṡ_j, which move a local Jacobian to the output, eqs. (T1)–(T3);
//  chain    ∂d_j/∂X_{i+j} = J_r⁻¹(d_j), ∂d_j/∂X_{i+j−1} = −J_l⁻¹(d_j), plus ∂X/∂X_i = P_0 (C).

#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include "liespline/basis/basis_coefficients.hpp"
#include "liespline/core/inline.hpp"
#include "liespline/groups/lie_group.hpp"
#include "liespline/jacobians/jacobian_request.hpp"
#include "liespline/spline/segment_evaluation.hpp"
#include "liespline/spline/spline_sample.hpp"

namespace liespline {

template <LieGroup G, int K, JacobianRequest Request>
struct SegmentJacobians {
  static_assert(!(Request.jerk && Request.time),
                "the time Jacobian of the jerk needs the fourth derivative, which is not implemented");

  using Scalar = typename G::Scalar;
  using Tangent = typename G::Tangent;
  using Block = typename G::Jacobian;  ///< DoF × DoF: ∂quantity/∂δ of one control point
  template <bool Requested>
  using Blocks = std::conditional_t<Requested, std::array<Block, K>, NotRequested>;
  static constexpr JacobianRequest request = Request;
  static constexpr int max_derivative = Request.derivatives_needed();

  /// Index of the control point of block 0 (the segment index); 0 for a segment-level call.
  std::size_t first_index = 0;
  /// Value and body derivatives up to max_derivative.
  SplineSample<G, max_derivative> sample;
  [[no_unique_address]] Blocks<Request.value> value;                ///< ∂Log(X⁻¹X')/∂δ_m
  [[no_unique_address]] Blocks<Request.velocity> velocity;          ///< ∂ω/∂δ_m
  [[no_unique_address]] Blocks<Request.acceleration> acceleration;  ///< ∂ω̇/∂δ_m
  [[no_unique_address]] Blocks<Request.jerk> jerk;                  ///< ∂ω̈/∂δ_m

  /// Jacobians with respect to the evaluation time t (per second): each is the next derivative.
  const Tangent& value_time_jacobian() const requires(Request.value && Request.time) {
    return sample.body_velocity;  // d/dt Log(X(t)⁻¹X(t + h)) = ω
  }
  const Tangent& velocity_time_jacobian() const requires(Request.velocity && Request.time) {
    return sample.body_acceleration;
  }
  const Tangent& acceleration_time_jacobian() const requires(Request.acceleration && Request.time) {
    return sample.body_jerk;
  }

  /// The blocks of derivative order N (0 = value … 3 = jerk).
  template <int N>
  auto& blocks_of_order() { return select_order<N>(*this); }
  template <int N>
  const auto& blocks_of_order() const { return select_order<N>(*this); }

 private:
  template <int N, class Self>
  static auto& select_order(Self& self) {
    if constexpr (N == 0) return self.value;
    else if constexpr (N == 1) return self.velocity;
    else if constexpr (N == 2) return self.acceleration;
    else return self.jerk;
  }
};

namespace detail {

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

/// ad(a)·M column by column through the bracket, cheaper than forming ad(a) (SO(3): 3 crosses).
template <LieGroup G, class Matrix>
typename G::Jacobian ad_times(const typename G::Tangent& a, const Matrix& M) {
  typename G::Jacobian out;
  for (int c = 0; c < G::DoF; ++c) out.col(c) = G::bracket(a, M.col(c));
  return out;
}

/// Calls f.template operator()<N>() for N = 0 … Count−1.
template <int Count, class F>
void for_each_order(F&& f) {
  [&]<int... N>(std::integer_sequence<int, N...>) {
    (f.template operator()<N>(), ...);
  }(std::make_integer_sequence<int, Count>{});
}

}  // namespace detail

/// Jacobians of a cumulative segment from its control points X[0 … K−1], their increments
/// d[j] = Log(X[j−1]⁻¹ X[j]) with right_inv[j] = J_r⁻¹(d[j]) (index 0 unused) and λ(u).
template <JacobianRequest Request, int K, LieGroup G>
LIESPLINE_FLATTEN SegmentJacobians<G, K, Request> cumulative_segment_jacobians(
    const G* X_support, const std::array<typename G::Tangent, K>& d,
    const std::array<typename G::Jacobian, K>& right_inv,
    const BasisCoefficients<typename G::Scalar, K, Request.derivatives_needed()>& lambda) {
  using Result = SegmentJacobians<G, K, Request>;
  using Scalar = typename G::Scalar;
  using Tangent = typename G::Tangent;
  using Block = typename G::Jacobian;
  constexpr int kMaxDerivative = Result::max_derivative;
  constexpr int kOrders = Request.highest_quantity() + 1;  // local Jacobians of orders 0 … highest

  Result out;
  const Block identity = Block::Identity();

  // ---- forward pass: values and local Jacobians ----
  // local[n][j] = ∂ω^(j+1)/∂d_j of derivative order n (n = 0: the value increment λ_j J_r(λ_j d_j)).
  std::array<G, K> A;  // A[j] = Exp(λ_j d_j)
  std::array<std::array<Block, K>, kOrders> local;
  G X = X_support[0];
  Tangent omega = Tangent::Zero(), omega_dot = Tangent::Zero(), omega_ddot = Tangent::Zero();
  for (int j = 1; j < K; ++j) {
    const Tangent& dj = d[j];
    const Scalar l0 = lambda(j, 0);
    // Exp(λ(d + δ)) ≈ Exp(λd)·Exp(λ J_r(λd) δ)   (math.md §1.2, eq. 10)    (J0)
    Block J;
    if constexpr (kOrders > 0) {
      auto [A_j, J_r] = detail::exp_and_right_jacobian<G>(l0 * dj);
      A[j] = A_j;
      J = l0 * J_r;
      local[0][j] = J;
    } else {
      A[j] = G::exp(l0 * dj);
    }
    X = X * A[j];
    if constexpr (kMaxDerivative >= kVelocity) {
      const auto adj_inv = A[j].inverse_adjoint_map();  // Adj_{A_j⁻¹}
      const Scalar l1 = lambda(j, 1);
      const Tangent y1 = adj_inv * omega;  // Adj_{A_j⁻¹} ω^(j)
      omega = y1 + l1 * dj;
      // ∂(Adj_{A_j⁻¹} y)/∂d_j = ad(Adj_{A_j⁻¹} y)·J  (generalises eq. 51)        (J1)
      if constexpr (kOrders > 1) local[1][j] = detail::ad_times<G>(y1, J) + l1 * identity;
      if constexpr (kMaxDerivative >= kAcceleration) {
        const Scalar l2 = lambda(j, 2);
        const Tangent y2 = adj_inv * omega_dot;
        const Tangent omega_d = G::bracket(omega, dj);  // [ω^(j+1), d_j]
        omega_dot = y2 + l2 * dj + l1 * omega_d;
        Block d_omega_d;  // ∂[ω^(j+1), d_j]/∂d_j = ad(ω^(j+1)) − ad(d_j)·∂ω^(j+1)/∂d_j
        if constexpr (kOrders > 2) {
          d_omega_d = G::ad(omega) - detail::ad_times<G>(dj, local[1][j]);
          local[2][j] = detail::ad_times<G>(y2, J) + l2 * identity + l1 * d_omega_d;  // (J2)
        }
        if constexpr (kMaxDerivative >= kJerk) {
          const Scalar l3 = lambda(j, 3);
          const Tangent y3 = adj_inv * omega_ddot;
          const Tangent z = l2 * omega + Scalar(2) * l1 * omega_dot - l1 * l1 * omega_d;
          omega_ddot = y3 + l3 * dj + G::bracket(z, dj);  // (75)
          if constexpr (kOrders > 3) {
            const Block dz = l2 * local[1][j] + Scalar(2) * l1 * local[2][j] - l1 * l1 * d_omega_d;
            local[3][j] = detail::ad_times<G>(y3, J) + l3 * identity + G::ad(z) - detail::ad_times<G>(dj, dz);  // (J3)
          }
        }
      }
    }
  }
  out.sample.value = X;
  out.sample.body_velocity = omega;
  out.sample.body_acceleration = omega_dot;
  out.sample.body_jerk = omega_ddot;
  if constexpr (kOrders == 0) return out;  // an evaluation without Jacobians

  // ---- backward pass: move the local Jacobians to the output, chain rule to control points ----
  G tail_inverse = G::identity();  // (A_{j+1}⋯A_{K−1})⁻¹
  Block P = identity;              // P_j = Adj_{(A_{j+1}⋯A_{K−1})⁻¹}   (93)
  Tangent s = Tangent::Zero();     // s_j: body velocity of the tail A_{j+1}⋯A_{K−1}   (94)
  Tangent s_dot = Tangent::Zero(); // ṡ_j: its body acceleration
  for (int j = K - 1; j >= 1; --j) {
    // −∂d_j/∂X_{i+j−1} = J_l⁻¹(d_j) = J_r⁻¹(d_j) − ad(d_j): the two inverse Jacobians differ only
    // in the odd term of their Bernoulli series, so the second costs one product with ad(d_j).
    const Block ad_d = G::ad(d[j]);
    std::array<Block, kOrders> g;                              // g[n] = ∂(order n)/∂d_j
    if constexpr (Request.value) g[0] = P * local[0][j];  // (T0)
    if constexpr (kOrders > 1) g[1] = P * local[1][j];    // (T1)
    if constexpr (kOrders > 2) {
      const Block ad_s_g1 = detail::ad_times<G>(s, g[1]);
      g[2] = P * local[2][j] - ad_s_g1;  // (T2) = eq. (59)/(92) with l = k
      if constexpr (kOrders > 3)
        g[3] = P * local[3][j] - Scalar(2) * detail::ad_times<G>(s, g[2]) - detail::ad_times<G>(s, ad_s_g1) -
               detail::ad_times<G>(s_dot, g[1]);  // (T3)
    }
    detail::for_each_order<kOrders>([&]<int N>() {
      if constexpr (Request.quantity(N)) {
        auto& blocks = out.template blocks_of_order<N>();
        const Block from_right = g[N] * right_inv[j];  // ∂d_j/∂X_{i+j} = J_r⁻¹(d_j)   (C)
        if (j == K - 1) blocks[j] = from_right;
        else blocks[j] += from_right;
        blocks[j - 1] = g[N] * ad_d - from_right;
      }
    });
    if (j > 1 || Request.value) {  // step the tail to j − 1 (P_0 is the value's direct term)
      if constexpr (kOrders > 2) {
        const Tangent v = P * d[j];  // P_j d_j
        if constexpr (kOrders > 3) s_dot += lambda(j, 2) * v + lambda(j, 1) * G::bracket(v, s);
        s += lambda(j, 1) * v;
      }
      tail_inverse = tail_inverse * A[j].inverse();
      P = tail_inverse.adjoint();
    }
  }
  if constexpr (Request.value) out.value[0] += P;  // ∂X/∂X_i directly: Adj_{(A_1⋯A_{K−1})⁻¹}   (C)
  return out;
}

/// Jacobians of an ordinary B-spline segment on a vector space: block s of order n is b_s^(n)(u)·𝟙.
template <JacobianRequest Request, int K, VectorSpaceGroup G>
SegmentJacobians<G, K, Request> vector_segment_jacobians(
    const G* p, const BasisCoefficients<typename G::Scalar, K, Request.derivatives_needed()>& b) {
  using Result = SegmentJacobians<G, K, Request>;
  Result out;
  out.sample = evaluate_vector_segment<Result::max_derivative, K>(p, b);
  detail::for_each_order<Request.highest_quantity() + 1>([&]<int N>() {
    if constexpr (Request.quantity(N)) {
      auto& blocks = out.template blocks_of_order<N>();
      for (int m = 0; m < K; ++m) blocks[m] = b(m, N) * Result::Block::Identity();
    }
  });
  return out;
}

/// One segment from its K raw control points X[0 … K−1] at normalised time u, 1/Δt = inv_dt:
/// the entry point for cost functions. Blocks are for X[0 … K−1]; first_index is 0.
template <JacobianRequest Request, int K, LieGroup G>
LIESPLINE_FLATTEN SegmentJacobians<G, K, Request> segment_jacobians(const G* X, const typename G::Scalar& u,
                                                  const typename G::Scalar& inv_dt) {
  constexpr int kMaxDerivative = Request.derivatives_needed();
  if constexpr (VectorSpaceGroup<G>) {
    return vector_segment_jacobians<Request, K>(X, uniform_coefficients<kMaxDerivative, K>(u, inv_dt));
  } else {
    std::array<typename G::Tangent, K> d;
    std::array<typename G::Jacobian, K> right_inv;
    d[0].setZero();
    for (int j = 1; j < K; ++j) std::tie(d[j], right_inv[j]) = detail::log_and_right_jacobian_inverse(X[j - 1].inverse() * X[j]);
    return cumulative_segment_jacobians<Request, K>(X, d, right_inv,
                                                    cumulative_coefficients<kMaxDerivative, K>(u, inv_dt));
  }
}

}  // namespace liespline
