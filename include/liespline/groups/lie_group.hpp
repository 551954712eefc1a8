#pragma once
// What a Lie group must provide to be used by the splines, the Jacobians and the Ceres layer.
// Adding a group is one new header whose class satisfies `LieGroup`.
//
// Conventions, shared by every group:
//  * Exp: tangent → group, Log its inverse (principal branch), hat/vee between R^DoF and the algebra.
//  * Adjoint:  X·Exp(x)·X⁻¹ = Exp(Adj_X x).   Lie bracket: [a, b] = (a∧ b∧ − b∧ a∧)∨ = ad(a)·b.
//  * Right Jacobian:  Exp(x + δ) ≈ Exp(x)·Exp(J_r(x) δ);  left Jacobian J_l(x) = J_r(−x).
//  * Perturbations are on the right, X ⊞ δ = X·Exp(δ), everywhere Jacobians are reported.
//  * Parameters (the memory/file layout): SO3 [qx,qy,qz,qw]; SE3 [qx,qy,qz,qw,tx,ty,tz]; Rn [x1..xn].

#include <concepts>
#include <string_view>

#include <Eigen/Core>

namespace liespline {

template <class G>
concept LieGroup = requires(const G& X, const typename G::Tangent& a,
                            const typename G::Parameters& p) {
  typename G::Scalar;
  typename G::Tangent;        // Eigen vector of size DoF
  typename G::Jacobian;       // DoF × DoF matrix (Adjoint, J_r, ad, ...)
  typename G::Parameters;     // Eigen vector of size num_parameters
  { G::DoF } -> std::convertible_to<int>;
  { G::num_parameters } -> std::convertible_to<int>;
  { G::name } -> std::convertible_to<std::string_view>;

  { G::identity() } -> std::same_as<G>;
  { G::exp(a) } -> std::same_as<G>;
  { X.log() } -> std::same_as<typename G::Tangent>;
  { X.inverse() } -> std::same_as<G>;
  { X * X } -> std::same_as<G>;

  { X.adjoint() } -> std::same_as<typename G::Jacobian>;
  // Adj_{X⁻¹} a without forming the matrix: the step of every O(k) recurrence.
  { X.inverse_adjoint_times(a) } -> std::same_as<typename G::Tangent>;
  // The same as an operator, for applying it to several vectors (ω, ω̇, ω̈) at once.
  { X.inverse_adjoint_map() * a } -> std::convertible_to<typename G::Tangent>;
  { G::bracket(a, a) } -> std::same_as<typename G::Tangent>;
  { G::ad(a) } -> std::same_as<typename G::Jacobian>;

  { G::right_jacobian(a) } -> std::same_as<typename G::Jacobian>;
  { G::right_jacobian_inverse(a) } -> std::same_as<typename G::Jacobian>;
  { G::left_jacobian(a) } -> std::same_as<typename G::Jacobian>;
  { G::left_jacobian_inverse(a) } -> std::same_as<typename G::Jacobian>;

  { G::hat(a) };
  { X.matrix() };
  { X.parameters() } -> std::same_as<typename G::Parameters>;
  // ∂ parameters(X·Exp(δ))/∂δ and ∂ Log(X⁻¹·Y)/∂ parameters(Y), both at the identity increment.
  { X.plus_jacobian() } -> std::same_as<typename G::PlusJacobian>;
  { X.minus_jacobian() } -> std::same_as<typename G::MinusJacobian>;
  { G::from_parameters(p) } -> std::same_as<G>;            // checked: throws off the group
  { G::from_parameters_projected(p) } -> std::same_as<G>;  // projected onto the group
};

/// Groups whose composition is vector addition (R^n): Exp is the identity map, Adj = 𝟙 and the
/// bracket vanishes. Splines on them use the ordinary (non-cumulative) B-spline.
template <class G>
concept VectorSpaceGroup = LieGroup<G> && G::is_vector_space;

}  // namespace liespline
