#pragma once
// ceres::Manifold for the control points of any LieGroup, in our parameter layout
// (SO3 [qx,qy,qz,qw], SE3 [qx,qy,qz,qw,tx,ty,tz], Rn [x1..xn]), with the right perturbation
//   Plus(X, δ) = X·Exp(δ),   Minus(Y, X) = Log(X⁻¹·Y),
// the convention of every Jacobian in liespline, so analytic cost-function Jacobians with respect
// to δ plug in directly (Ceres multiplies them by PlusJacobian only for autodiff/ambient ones).
//
// This header belongs to the Ceres layer (target liespline::ceres); the core never includes it.

#include <ceres/manifold.h>

#include <Eigen/Core>

#include "liespline/core/errors.hpp"
#include "liespline/groups/lie_group.hpp"

namespace liespline {

template <LieGroup G>
class LieGroupManifold final : public ceres::Manifold {
  static_assert(std::is_same_v<typename G::Scalar, double>, "Ceres parameters are double");
  static constexpr int kAmbient = G::num_parameters;
  static constexpr int kTangent = G::DoF;
  // Ceres stores Jacobians row-major; a 1-column matrix must be column-major in Eigen.
  template <int Rows, int Cols>
  using RowMajor = Eigen::Matrix<double, Rows, Cols, (Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;

 public:
  int AmbientSize() const override { return kAmbient; }
  int TangentSize() const override { return kTangent; }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    return guarded([&] {
      Eigen::Map<typename G::Parameters> out(x_plus_delta);
      out = (element(x) * G::exp(Eigen::Map<const typename G::Tangent>(delta))).parameters();
    });
  }

  bool PlusJacobian(const double* x, double* jacobian) const override {
    return guarded([&] {
      Eigen::Map<RowMajor<kAmbient, kTangent>> out(jacobian);
      out = element(x).plus_jacobian();
    });
  }

  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    return guarded([&] {
      Eigen::Map<typename G::Tangent> out(y_minus_x);
      out = (element(x).inverse() * element(y)).log();
    });
  }

  bool MinusJacobian(const double* x, double* jacobian) const override {
    return guarded([&] {
      Eigen::Map<RowMajor<kTangent, kAmbient>> out(jacobian);
      out = element(x).minus_jacobian();
    });
  }

 private:
  // Ceres evaluates Plus/Minus at ambient points slightly off the group (numeric derivatives,
  // accumulated rounding), so parameters are projected rather than checked. The Jacobians do not
  // change: the radial direction of a quaternion is invisible to vec(q* ⊗ y).
  static G element(const double* p) {
    return G::from_parameters_projected(Eigen::Map<const typename G::Parameters>(p));
  }
  // Exceptions must not cross Ceres' frames: an element that cannot be projected (NaN, zero
  // quaternion) makes the operation fail, which Ceres reports as an unsuccessful step.
  template <class F>
  static bool guarded(F&& f) {
    try {
      f();
      return true;
    } catch (const Error&) {
      return false;
    }
  }
};

}  // namespace liespline
