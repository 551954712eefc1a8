#pragma once
// Conversion of our Jacobians (right perturbation X_m·Exp(δ), right output error) to the
// left-perturbation convention Exp(δ)·X_m of basalt, the authors' reference implementation,
// for users porting code from it.
//
//   input:  Exp(δ)·X_m = X_m·Exp(Adj_{X_m⁻¹} δ)          ⇒  J_left = J_right · Adj_{X_m⁻¹}
//   output: Log(X'·X⁻¹) = Adj_X · Log(X⁻¹·X')            ⇒  (value only) left = Adj_{X(t)} · right
//
// Vector outputs (ω, ω̇, ω̈, pose quantities) need only the input conversion.

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "liespline/groups/lie_group.hpp"

namespace liespline {

/// Blocks of control points X[0 … K−1] (the segment's support, X = points + first_index) with
/// respect to left perturbations.
/// Block is any matrix with DoF columns (a quantity's rows × the control point's tangent).
template <LieGroup G, class Block, std::size_t K>
std::array<Block, K> to_left_perturbation(const std::array<Block, K>& right_blocks, const G* X) {
  std::array<Block, K> left;
  for (std::size_t m = 0; m < K; ++m) left[m] = right_blocks[m] * X[m].inverse().adjoint();
  return left;
}

/// Value blocks for the left output error Log(X'(t)·X(t)⁻¹), with X_t the spline value.
template <LieGroup G, std::size_t K>
std::array<typename G::Jacobian, K> to_left_output_error(const G& X_t,
                                                         const std::array<typename G::Jacobian, K>& blocks) {
  const typename G::Jacobian adj = X_t.adjoint();
  std::array<typename G::Jacobian, K> left;
  for (std::size_t m = 0; m < K; ++m) left[m] = adj * blocks[m];
  return left;
}

}  // namespace liespline
