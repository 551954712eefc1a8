#pragma once
// R^n as a Lie group under addition. Exp and Log are the identity map, Adj = 𝟙, the bracket
// vanishes and every Jacobian is 𝟙. Splines on R^n use the ordinary B-spline (VectorSpaceGroup).

#include <sstream>
#include <string_view>

#include <Eigen/Core>

#include "liespline/core/errors.hpp"
#include "liespline/groups/scalar_math.hpp"

namespace liespline {

template <class Scalar_, int N>
class Rn {
  static_assert(N >= 1, "R^n needs n ≥ 1");

 public:
  using Scalar = Scalar_;
  static constexpr int DoF = N;
  static constexpr int num_parameters = N;
  static constexpr bool is_vector_space = true;
  static constexpr std::string_view name = "Rn";

  using Tangent = Eigen::Matrix<Scalar, N, 1>;
  using Point = Tangent;
  using Jacobian = Eigen::Matrix<Scalar, N, N>;
  using Parameters = Tangent;
  /// Homogeneous (n+1)×(n+1) translation matrix, so that matrix() composes like the group.
  using Matrix = Eigen::Matrix<Scalar, N + 1, N + 1>;

  Rn() : x_(Tangent::Zero()) {}
  /// From a vector; it must be finite (checked for floating-point scalars).
  explicit Rn(const Tangent& x) : x_(checked_finite(x)) {}

  static Rn identity() { return Rn(); }
  static Rn from_parameters(const Parameters& p) { return Rn(p); }
  static Rn from_parameters_projected(const Parameters& p) { return Rn(p); }
  Parameters parameters() const { return x_; }
  const Tangent& vector() const { return x_; }

  template <class NewScalar>
  Rn<NewScalar, N> cast() const {
    return Rn<NewScalar, N>(x_.template cast<NewScalar>());
  }

  Rn operator*(const Rn& other) const { return Rn(Unchecked{}, x_ + other.x_); }
  Rn inverse() const { return Rn(Unchecked{}, -x_); }
  Point act(const Point& p) const { return x_ + p; }

  static Rn exp(const Tangent& x) { return Rn(Unchecked{}, x); }
  Tangent log() const { return x_; }

  static Matrix hat(const Tangent& x) {
    Matrix m = Matrix::Zero();
    m.template topRightCorner<N, 1>() = x;
    return m;
  }
  static Tangent vee(const Matrix& m) { return m.template topRightCorner<N, 1>(); }
  Matrix matrix() const {
    Matrix m = Matrix::Identity();
    m.template topRightCorner<N, 1>() = x_;
    return m;
  }

  Jacobian adjoint() const { return Jacobian::Identity(); }
  Tangent inverse_adjoint_times(const Tangent& a) const { return a; }
  /// Adj_{X⁻¹} = 𝟙, as an operator (applying it is free).
  struct IdentityMap {
    const Tangent& operator*(const Tangent& a) const { return a; }
  };
  IdentityMap inverse_adjoint_map() const { return {}; }
  static Tangent bracket(const Tangent&, const Tangent&) { return Tangent::Zero(); }
  static Jacobian ad(const Tangent&) { return Jacobian::Zero(); }

  static Jacobian right_jacobian(const Tangent&) { return Jacobian::Identity(); }
  static Jacobian right_jacobian_inverse(const Tangent&) { return Jacobian::Identity(); }
  static Jacobian left_jacobian(const Tangent&) { return Jacobian::Identity(); }
  static Jacobian left_jacobian_inverse(const Tangent&) { return Jacobian::Identity(); }

  using PlusJacobian = Jacobian;
  using MinusJacobian = Jacobian;
  PlusJacobian plus_jacobian() const { return Jacobian::Identity(); }
  MinusJacobian minus_jacobian() const { return Jacobian::Identity(); }

 private:
  struct Unchecked {};
  Rn(Unchecked, const Tangent& x) : x_(x) {}

  static Tangent checked_finite(const Tangent& x) {
    if constexpr (detail::is_floating_point_v<Scalar>) {
      if (!x.allFinite()) {
        std::ostringstream msg;
        msg.precision(17);
        msg << "vector [" << x.transpose() << "] is not finite; an element of R^" << N
            << " needs finite coordinates";
        throw InvalidControlPoint(msg.str());
      }
    }
    return x;
  }

  Tangent x_;
};

template <int N>
using Rnd = Rn<double, N>;
using R3d = Rn<double, 3>;

}  // namespace liespline
