#pragma once
// A random-walk prior between two consecutive R^N blocks (bias control points, or constant bias
// blocks of consecutive windows): r = W·(b₁ − b₀), with W = 𝟙/(σ_b·√Δt) from random_walk_sigma.
// Blocks: b₀ double[N], b₁ double[N].

#include <Eigen/Core>

#include "liespline/groups/rn.hpp"
#include "liespline/optimisation/residuals/cost_functions.hpp"
#include "liespline/optimisation/sqrt_information.hpp"

namespace liespline {

template <int N = 3>
class RandomWalkResidual {
 public:
  static constexpr int kResiduals = N;
  using Layout = BlockLayout<Rn<double, N>, Rn<double, N>>;

  explicit RandomWalkResidual(const SqrtInformation<N>& W) : W_(check_sqrt_information<N>(W, "random walk residual")) {}

  template <class T>
  bool operator()(const T* const* p, T* r) const {
    using Vector = Eigen::Matrix<T, N, 1>;
    Eigen::Map<Vector> out(r);
    out = W_.template cast<T>() * (Eigen::Map<const Vector>(p[1]) - Eigen::Map<const Vector>(p[0]));
    return true;
  }

  bool evaluate_with_jacobians(const double* const* p, double* r, TangentJacobian<RandomWalkResidual>& J) const {
    (*this)(p, r);
    J << -W_, W_;
    return true;
  }

 private:
  SqrtInformation<N> W_;
};

}  // namespace liespline
