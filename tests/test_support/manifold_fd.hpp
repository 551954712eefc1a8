#pragma once
// Shared test utilities: seeded random group elements, central finite differences on the
// manifold, and a matrix comparison with a readable failure message.
//
// Conventions match the library: right perturbation X ⊞ δ = X·Exp(δ); for group-valued outputs
// the difference is taken in the tangent space at the output, Log(f(X⁻)⁻¹ f(X⁺))/(2h), which is
// the derivative of f in the same right-perturbation convention (error O(h²)).
//
// Usage:
//   std::mt19937 rng(42);
//   const SO3d R = random_rotation<double>(rng, 0.7);
//   const auto J = manifold_fd([](const SO3d& X) { return X.act(p); }, R);   // 3×3
//   EXPECT_TRUE(matrices_near(analytic, J, 1e-7, 1e-9));

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <type_traits>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "liespline/groups/lie_group.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"

namespace liespline::test {

// ---------------------------------------------------------------------------------------------
// Random elements. Every function takes the caller's seeded generator so tests are reproducible.

/// A vector with entries uniform in [−scale, scale].
template <class Vector>
Vector random_vector(std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> uniform(-scale, scale);
  Vector v;
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = typename Vector::Scalar(uniform(rng));
  return v;
}

/// A uniformly distributed direction on the unit sphere.
inline Eigen::Vector3d random_unit_vector(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  } while (v.norm() < 1e-3);  // reject the (improbable) near-zero draw that has no direction
  return v.normalized();
}

/// A rotation vector with exactly the given angle about a random axis.
inline Eigen::Vector3d random_rotation_vector(std::mt19937& rng, double angle) {
  return angle * random_unit_vector(rng);
}

/// A rotation by exactly `angle` radians about a random axis.
template <class Scalar = double>
SO3<Scalar> random_rotation(std::mt19937& rng, double angle) {
  return SO3<Scalar>::exp(random_rotation_vector(rng, angle).template cast<Scalar>());
}

/// A rigid motion: rotation angle uniform in [0, max_angle], translation uniform in
/// [−translation_scale, translation_scale]³.
template <class Scalar = double>
SE3<Scalar> random_se3(std::mt19937& rng, double max_angle = 3.0, double translation_scale = 2.0) {
  std::uniform_real_distribution<double> angle(0.0, max_angle);
  return SE3<Scalar>(random_rotation<Scalar>(rng, angle(rng)),
                     random_vector<Eigen::Matrix<Scalar, 3, 1>>(rng, translation_scale));
}

/// A random tangent vector of G, entries uniform in [−scale, scale].
template <LieGroup G>
typename G::Tangent random_tangent(std::mt19937& rng, double scale = 1.0) {
  return random_vector<typename G::Tangent>(rng, scale);
}

/// A random element of any group, Exp of random_tangent (for SO3 the angle is below √3·scale).
template <LieGroup G>
G random_element(std::mt19937& rng, double scale = 1.0) {
  return G::exp(random_tangent<G>(rng, scale));
}

// ---------------------------------------------------------------------------------------------
// Central finite differences.

namespace detail {

template <class T>
struct FdOutput {  // Eigen vector outputs: plain difference
  static constexpr int dimension = T::RowsAtCompileTime;
  using Scalar = typename T::Scalar;
  static auto difference(const T& minus, const T& plus) { return (plus - minus).eval(); }
};

template <LieGroup G>
struct FdOutput<G> {  // group outputs: difference in the tangent space at the output
  static constexpr int dimension = G::DoF;
  using Scalar = typename G::Scalar;
  static typename G::Tangent difference(const G& minus, const G& plus) {
    return (minus.inverse() * plus).log();
  }
};

/// Column i = [f(perturb(+h e_i)) ⊟ f(perturb(−h e_i))]/(2h).
template <int InDim, class Perturb, class F>
auto central_difference(const Perturb& perturb, const F& f, double h) {
  using Out = std::decay_t<decltype(f(perturb(0, 0.0)))>;
  using Traits = FdOutput<Out>;
  using Scalar = typename Traits::Scalar;
  Eigen::Matrix<Scalar, Traits::dimension, InDim> jacobian;
  for (int i = 0; i < InDim; ++i) {
    jacobian.col(i) = Traits::difference(f(perturb(i, -h)), f(perturb(i, h))) / Scalar(2 * h);
  }
  return jacobian;
}

}  // namespace detail

/// ∂f(X ⊞ δ)/∂δ at δ = 0 with X ⊞ δ = X·Exp(δ). f returns an Eigen vector or a group element.
template <LieGroup G, class F>
auto manifold_fd(const F& f, const G& X, double h = 1e-6) {
  using Scalar = typename G::Scalar;
  return detail::central_difference<G::DoF>(
      [&](int i, double step) {
        return X * G::exp(G::Tangent::Unit(i) * Scalar(step));
      },
      f, h);
}

/// ∂f(x + δ)/∂δ at δ = 0 for a vector argument x. f returns an Eigen vector or a group element
/// (e.g. f = Exp gives J_r(x)).
template <class Vector, class F>
auto euclidean_fd(const F& f, const Vector& x, double h = 1e-6) {
  using Scalar = typename Vector::Scalar;
  return detail::central_difference<Vector::RowsAtCompileTime>(
      [&](int i, double step) { return (x + Vector::Unit(i) * Scalar(step)).eval(); }, f, h);
}

// ---------------------------------------------------------------------------------------------
// Comparison.

/// Passes if every entry satisfies |actual − expected| ≤ abs_tol + rel_tol·|expected|. On failure
/// the message shows the worst entry, both matrices and their difference.
template <class A, class B>
::testing::AssertionResult matrices_near(const Eigen::MatrixBase<A>& actual,
                                         const Eigen::MatrixBase<B>& expected, double rel_tol,
                                         double abs_tol) {
  if (actual.rows() != expected.rows() || actual.cols() != expected.cols()) {
    return ::testing::AssertionFailure() << "shape mismatch: actual " << actual.rows() << "x"
                                         << actual.cols() << ", expected " << expected.rows()
                                         << "x" << expected.cols();
  }
  const Eigen::MatrixXd a = actual.template cast<double>();
  const Eigen::MatrixXd e = expected.template cast<double>();
  double worst_excess = -1.0;  // largest (error − allowed); > 0 means failure, NaN too
  Eigen::Index worst_row = 0, worst_col = 0;
  bool has_nan = false;
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      const double error = std::abs(a(r, c) - e(r, c));
      const double excess = error - (abs_tol + rel_tol * std::abs(e(r, c)));
      if (std::isnan(error) && !has_nan) {
        has_nan = true;
        worst_row = r;
        worst_col = c;
      }
      if (!has_nan && excess > worst_excess) {
        worst_excess = excess;
        worst_row = r;
        worst_col = c;
      }
    }
  }
  if (!has_nan && worst_excess <= 0.0) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg.precision(12);
  msg << "matrices differ at (" << worst_row << ", " << worst_col << "): actual "
      << a(worst_row, worst_col) << ", expected " << e(worst_row, worst_col) << ", |diff| "
      << std::abs(a(worst_row, worst_col) - e(worst_row, worst_col)) << " > allowed "
      << abs_tol + rel_tol * std::abs(e(worst_row, worst_col)) << " (rel_tol " << rel_tol
      << ", abs_tol " << abs_tol << ")\nactual:\n"
      << a << "\nexpected:\n"
      << e << "\nactual - expected:\n"
      << (a - e);
  return ::testing::AssertionFailure() << msg.str();
}

}  // namespace liespline::test
