#pragma once
// Basis coefficients at a normalised time u and their time derivatives.
//
//   column 0: b(u)        = M · u⃗          (or λ(u) = M̃ · u⃗ for the cumulative basis)
//   column n: dⁿb/dtⁿ     = (1/Δt)ⁿ · M · dⁿu⃗/duⁿ,    u⃗ = (1, u, u², …, u^{k−1})ᵀ
//
// Each derivative order carries the factor 1/Δtⁿ (math.md note 5). `inv_dt` is 1/Δt in the
// caller's time unit (per second for SI derivatives). Scalar may be a ceres::Jet, so that time
// offsets and knot spacing can be differentiated automatically.

#include <Eigen/Core>

#include "liespline/basis/blending_matrix.hpp"

namespace liespline {

/// Column n of the result holds the n-th time derivative (n = 0 … MaxDerivative) of the
/// K coefficients. Row j is control point j of the segment (or cumulative index j).
template <class Scalar, int K, int MaxDerivative>
using BasisCoefficients = Eigen::Matrix<Scalar, K, MaxDerivative + 1>;

template <int MaxDerivative, int K, class Scalar>
BasisCoefficients<Scalar, K, MaxDerivative> basis_coefficients(const BlendingMatrix<K>& m,
                                                               const Scalar& u,
                                                               const Scalar& inv_dt) {
  static_assert(MaxDerivative >= 0, "derivative order must be non-negative");
  // Orders n ≥ K give zero columns: the polynomial pieces have degree K − 1.
  // powers[p] = u^p
  Scalar powers[K];
  powers[0] = Scalar(1);
  for (int p = 1; p < K; ++p) powers[p] = powers[p - 1] * u;

  BasisCoefficients<Scalar, K, MaxDerivative> result;
  Scalar scale = Scalar(1);  // (1/Δt)^n
  for (int n = 0; n <= MaxDerivative; ++n) {
    for (int j = 0; j < K; ++j) {
      Scalar sum = Scalar(0);
      for (int p = n; p < K; ++p) {
        double falling = 1.0;  // p!/(p−n)!: the n-th derivative of u^p is falling·u^{p−n}
        for (int f = 0; f < n; ++f) falling *= static_cast<double>(p - f);
        sum += Scalar(m[j][p] * falling) * powers[p - n];
      }
      result(j, n) = sum * scale;
    }
    scale *= inv_dt;
  }
  return result;
}

/// λ(u) and its time derivatives for the cumulative basis M̃^(k).
template <int MaxDerivative, int K, class Scalar>
BasisCoefficients<Scalar, K, MaxDerivative> cumulative_coefficients(const Scalar& u,
                                                                    const Scalar& inv_dt) {
  static constexpr BlendingMatrix<K> kM = cumulative_blending_matrix<K>();
  return basis_coefficients<MaxDerivative, K>(kM, u, inv_dt);
}

/// The ordinary (non-cumulative) B-spline basis b(u) = M^(k) u⃗ and its time derivatives.
template <int MaxDerivative, int K, class Scalar>
BasisCoefficients<Scalar, K, MaxDerivative> uniform_coefficients(const Scalar& u,
                                                                 const Scalar& inv_dt) {
  static constexpr BlendingMatrix<K> kM = blending_matrix<K>();
  return basis_coefficients<MaxDerivative, K>(kM, u, inv_dt);
}

}  // namespace liespline
