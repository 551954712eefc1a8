#pragma once
// Products of the fixed-size blocks of the Jacobian passes (DoF × DoF, DoF = 3 or 6), written so
// that GCC keeps them in straight-line code at -O2: Eigen compiles its lazy 3 × 3 product to a
// loop over columns there, which forces every block through memory (~50% more instructions in
// a Jacobian evaluation, measured with callgrind).

#include <utility>

#include <Eigen/Core>

#include "liespline/groups/lie_group.hpp"

namespace liespline::detail {

/// out = A·B, or out += A·B, for fixed-size blocks, written straight into out. An odd number of
/// rows (3 × 3) as combinations of A's columns in straight-line code; an even number (6 × 6)
/// through Eigen's lazy product, which vectorises whole columns in packets of two rows and is
/// the faster of the two there (callgrind, -O2: 461 against 741 instructions per product).
template <bool Accumulate, int C, class Out, class MA, class MB, int... I>
void product_column(Out& out, const MA& A, const MB& B, std::integer_sequence<int, I...>) {
  if constexpr (Accumulate) out.col(C) += ((A.col(I) * B(I, C)) + ...);
  else out.col(C) = ((A.col(I) * B(I, C)) + ...);
}
template <bool Accumulate, class Out, class MA, class MB, int... C>
void product_columns(Out& out, const MA& A, const MB& B, std::integer_sequence<int, C...>) {
  (product_column<Accumulate, C>(out, A, B, std::make_integer_sequence<int, MA::ColsAtCompileTime>{}), ...);
}
template <bool Accumulate = false, class Out, class MA, class MB>
void multiply(Out& out, const MA& A, const MB& B) {
  if constexpr (MA::RowsAtCompileTime % 2 == 0) {
    if constexpr (Accumulate) out.noalias() += A.lazyProduct(B);
    else out.noalias() = A.lazyProduct(B);
  } else {
    product_columns<Accumulate>(out, A, B, std::make_integer_sequence<int, MB::ColsAtCompileTime>{});
  }
}
template <class MA, class MB>
Eigen::Matrix<typename MA::Scalar, MA::RowsAtCompileTime, MB::ColsAtCompileTime> product(const MA& A, const MB& B) {
  Eigen::Matrix<typename MA::Scalar, MA::RowsAtCompileTime, MB::ColsAtCompileTime> out;
  multiply(out, A, B);
  return out;
}

/// ad(a)·M column by column through the bracket, cheaper than forming ad(a) (SO(3): 3 crosses).
template <LieGroup G, class Matrix>
typename G::Jacobian ad_times(const typename G::Tangent& a, const Matrix& M) {
  typename G::Jacobian out;
  for (int c = 0; c < G::DoF; ++c) out.col(c) = G::bracket(a, M.col(c));
  return out;
}

}  // namespace liespline::detail
