#pragma once
// SE(3), rigid-body motions X = (R, t) acting as p ↦ R·p + t, stored as a unit quaternion
// (x, y, z, w) and a translation. Parameters [qx, qy, qz, qw, tx, ty, tz].
//
// Tangent ξ = (ρ, φ) ordered (translation, rotation), so that
//   ξ∧ = [[φ∧, ρ], [0, 0]],   Exp(ξ) = (Exp(φ), V(φ)·ρ),
//   Adj_X = [[R, t∧R], [0, R]],   [ξ1, ξ2] = (φ1×ρ2 − φ2×ρ1, φ1×φ2).
// The Jacobians are the closed forms of Barfoot (State Estimation for Robotics, §7.1.5) with
// the Q(ρ, φ) block, written in this ordering.

#include <cmath>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liespline/groups/scalar_math.hpp"
#include "liespline/groups/so3.hpp"

namespace liespline {

template <class Scalar_>
class SE3 {
 public:
  using Scalar = Scalar_;
  static constexpr int DoF = 6;
  static constexpr int num_parameters = 7;
  static constexpr bool is_vector_space = false;
  static constexpr std::string_view name = "SE3";

  using Rotation = SO3<Scalar>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Tangent = Eigen::Matrix<Scalar, 6, 1>;
  using Point = Vector3;
  using Jacobian = Eigen::Matrix<Scalar, 6, 6>;
  using Matrix = Eigen::Matrix<Scalar, 4, 4>;
  using Parameters = Eigen::Matrix<Scalar, 7, 1>;

  SE3() : rotation_(), translation_(Vector3::Zero()) {}
  /// From a rotation and a finite translation (checked for floating-point scalars).
  SE3(const Rotation& rotation, const Vector3& translation)
      : rotation_(rotation), translation_(checked_finite(translation)) {}

  static SE3 identity() { return SE3(); }
  /// [qx, qy, qz, qw, tx, ty, tz]; the quaternion is checked like SO3::from_parameters.
  static SE3 from_parameters(const Parameters& p) {
    return SE3(Rotation::from_parameters(p.template head<4>()), p.template tail<3>());
  }
  /// Projects ambient parameters onto the group (normalises the quaternion part).
  static SE3 from_parameters_projected(const Parameters& p) {
    return SE3(Rotation::from_parameters_projected(p.template head<4>()), p.template tail<3>());
  }
  Parameters parameters() const {
    Parameters p;
    p.template head<4>() = rotation_.parameters();
    p.template tail<3>() = translation_;
    return p;
  }
  const Rotation& rotation() const { return rotation_; }
  const Vector3& translation() const { return translation_; }
  Matrix matrix() const {
    Matrix m = Matrix::Identity();
    m.template topLeftCorner<3, 3>() = rotation_.matrix();
    m.template topRightCorner<3, 1>() = translation_;
    return m;
  }

  template <class NewScalar>
  SE3<NewScalar> cast() const {
    return SE3<NewScalar>::from_parameters(parameters().template cast<NewScalar>());
  }

  // ----- group operations -----
  SE3 operator*(const SE3& o) const {
    return SE3(Unchecked{}, rotation_ * o.rotation_, translation_ + rotation_.act(o.translation_));
  }
  SE3 inverse() const {
    const Rotation r_inv = rotation_.inverse();
    return SE3(Unchecked{}, r_inv, -r_inv.act(translation_));
  }
  Point act(const Point& p) const { return rotation_.act(p) + translation_; }
  Point operator*(const Point& p) const { return act(p); }

  static SE3 exp(const Tangent& xi) {
    const Vector3 rho = xi.template head<3>();
    const Vector3 phi = xi.template tail<3>();
    // V(φ)ρ = J_l(φ)ρ = ρ + a φ×ρ + b φ×(φ×ρ), sharing the rotation's sincos.
    const auto e = Rotation::exp_with_jacobian(phi);
    const Vector3 phi_x_rho = phi.cross(rho);
    return SE3(Unchecked{}, e.rotation, rho + e.a * phi_x_rho + e.b * phi.cross(phi_x_rho));
  }
  Tangent log() const {
    const Vector3 phi = rotation_.log();
    Tangent xi;
    xi.template head<3>() = Rotation::left_jacobian_inverse(phi) * translation_;
    xi.template tail<3>() = phi;
    return xi;
  }

  // ----- algebra -----
  static Matrix hat(const Tangent& xi) {
    Matrix m = Matrix::Zero();
    m.template topLeftCorner<3, 3>() = Rotation::hat(xi.template tail<3>());
    m.template topRightCorner<3, 1>() = xi.template head<3>();
    return m;
  }
  static Tangent vee(const Matrix& m) {
    Tangent xi;
    xi << m.template topRightCorner<3, 1>(), Rotation::vee(m.template topLeftCorner<3, 3>());
    return xi;
  }

  Jacobian adjoint() const {
    const Matrix3 R = rotation_.matrix();
    Jacobian adj;
    adj = block_upper_triangular(R, Rotation::hat(translation_) * R, R);
    return adj;
  }
  /// Adj_{X⁻¹} (ρ, φ) = (Rᵀ(ρ − t × φ), Rᵀφ).
  Tangent inverse_adjoint_times(const Tangent& xi) const {
    const Vector3 phi = xi.template tail<3>();
    Tangent out;
    out.template head<3>() = rotation_.inverse_adjoint_times(xi.template head<3>() - translation_.cross(phi));
    out.template tail<3>() = rotation_.inverse_adjoint_times(phi);
    return out;
  }
  /// Adj_{X⁻¹} as an operator to apply several times: keeps Rᵀ and t.
  struct InverseAdjointMap {
    Matrix3 rotation_transpose;
    Vector3 translation;
    Tangent operator*(const Tangent& xi) const {
      const Vector3 phi = xi.template tail<3>();
      Tangent out;
      out.template head<3>() = rotation_transpose * (xi.template head<3>() - translation.cross(phi));
      out.template tail<3>() = rotation_transpose * phi;
      return out;
    }
  };
  InverseAdjointMap inverse_adjoint_map() const {
    return {rotation_.matrix().transpose(), translation_};
  }
  static Tangent bracket(const Tangent& a, const Tangent& b) {
    const Vector3 rho_a = a.template head<3>(), phi_a = a.template tail<3>();
    const Vector3 rho_b = b.template head<3>(), phi_b = b.template tail<3>();
    Tangent out;
    out.template head<3>() = phi_a.cross(rho_b) - phi_b.cross(rho_a);
    out.template tail<3>() = phi_a.cross(phi_b);
    return out;
  }
  /// ad(ξ) = [[φ∧, ρ∧], [0, φ∧]], so that ad(a)·b = [a, b].
  static Jacobian ad(const Tangent& xi) {
    const Matrix3 phi_hat = Rotation::hat(xi.template tail<3>());
    Jacobian m;
    m = block_upper_triangular(phi_hat, Rotation::hat(xi.template head<3>()), phi_hat);
    return m;
  }

  // ----- Jacobians -----
  /// J_l(ξ) = [[J_l(φ), Q(ρ, φ)], [0, J_l(φ)]].
  static Jacobian left_jacobian(const Tangent& xi) {
    const Vector3 phi = xi.template tail<3>();
    const Matrix3 J = Rotation::left_jacobian(phi);
    Jacobian out;
    out = block_upper_triangular(J, q_block(xi.template head<3>(), phi), J);
    return out;
  }
  /// J_l(ξ)⁻¹ = [[J⁻¹, −J⁻¹ Q J⁻¹], [0, J⁻¹]] with J = J_l(φ).
  static Jacobian left_jacobian_inverse(const Tangent& xi) {
    const Vector3 phi = xi.template tail<3>();
    const Matrix3 J_inv = Rotation::left_jacobian_inverse(phi);
    Jacobian out;
    out = block_upper_triangular(J_inv, -J_inv * q_block(xi.template head<3>(), phi) * J_inv, J_inv);
    return out;
  }
  static Jacobian right_jacobian(const Tangent& xi) { return left_jacobian(-xi); }

  // ----- parameter Jacobians (for manifolds over the [q, t] layout) -----
  using PlusJacobian = Eigen::Matrix<Scalar, 7, 6>;
  using MinusJacobian = Eigen::Matrix<Scalar, 6, 7>;
  /// ∂ parameters(X·Exp(δ))/∂δ at δ = 0, δ = (ρ, φ): q moves like SO(3), t by R·ρ.
  PlusJacobian plus_jacobian() const {
    PlusJacobian J = PlusJacobian::Zero();
    J.template block<4, 3>(0, 3) = rotation_.plus_jacobian();
    J.template block<3, 3>(4, 0) = rotation_.matrix();
    return J;
  }
  /// ∂ Log(X⁻¹·Y)/∂ parameters(Y) at Y = X: ρ = Rᵀ dt, φ as SO(3). Left inverse of plus_jacobian().
  MinusJacobian minus_jacobian() const {
    MinusJacobian J = MinusJacobian::Zero();
    J.template block<3, 3>(0, 4) = rotation_.matrix().transpose();
    J.template block<3, 4>(3, 0) = rotation_.minus_jacobian();
    return J;
  }
  static Jacobian right_jacobian_inverse(const Tangent& xi) { return left_jacobian_inverse(-xi); }

 private:
  /// [[upper_left, upper_right], [0, lower_right]], the shape of Adj, ad and the Jacobians
  /// (assigned block by block: a comma initializer compiles to a slow loop).
  static Jacobian block_upper_triangular(const Matrix3& upper_left, const Matrix3& upper_right,
                                         const Matrix3& lower_right) {
    Jacobian m;
    m.template topLeftCorner<3, 3>() = upper_left;
    m.template topRightCorner<3, 3>() = upper_right;
    m.template bottomLeftCorner<3, 3>().setZero();
    m.template bottomRightCorner<3, 3>() = lower_right;
    return m;
  }

  struct Unchecked {};
  SE3(Unchecked, const Rotation& r, const Vector3& t) : rotation_(r), translation_(t) {}

  static Vector3 checked_finite(const Vector3& t) {
    if constexpr (detail::is_floating_point_v<Scalar>) {
      if (!t.allFinite()) {
        throw InvalidControlPoint("translation [" + std::to_string(t.x()) + ", " +
                                  std::to_string(t.y()) + ", " + std::to_string(t.z()) +
                                  "] is not finite; SE3 needs a finite translation");
      }
    }
    return t;
  }

  /// Where q_block switches to its series. The closed forms of a and c lose about eps/θ in Q
  /// (cancellation of order θ³ and θ⁵), the truncated series gain about θ⁷/9!; the switch is
  /// where the two balance, so it is larger than the SO(3) one (~1e-14 in double, ~3e-7 in float).
  static constexpr double q_block_series_angle() {
    if constexpr (std::is_same_v<Scalar, float>) return 0.7;
    return 0.06;
  }

  /// Barfoot's Q(ρ, φ), the upper-right block of the SE(3) left Jacobian (his eq. 7.86):
  ///   Q = ½ρ∧ + a (φ∧ρ∧ + ρ∧φ∧ + φ∧ρ∧φ∧) + b (φ∧φ∧ρ∧ + ρ∧φ∧φ∧ − 3φ∧ρ∧φ∧)
  ///         + c (φ∧ρ∧φ∧φ∧ + φ∧φ∧ρ∧φ∧),
  ///   a = (θ − sin θ)/θ³,  b = (θ² + 2cos θ − 2)/(2θ⁴),  c = (2θ − 3 sin θ + θ cos θ)/(2θ⁵),
  /// with Taylor series below q_block_series_angle (the closed forms cancel there).
  static Matrix3 q_block(const Vector3& rho, const Vector3& phi) {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const Scalar theta_sq = phi.squaredNorm();
    Scalar a, b, c;
    if (theta_sq < Scalar(q_block_series_angle() * q_block_series_angle())) {
      a = Scalar(1) / Scalar(6) - theta_sq / Scalar(120) + theta_sq * theta_sq / Scalar(5040);
      b = Scalar(1) / Scalar(24) - theta_sq / Scalar(720) + theta_sq * theta_sq / Scalar(40320);
      c = Scalar(1) / Scalar(120) - theta_sq / Scalar(2520) + theta_sq * theta_sq / Scalar(120960);
    } else {
      const Scalar theta = sqrt(theta_sq);
      const Scalar s = sin(theta), co = cos(theta);
      const Scalar theta_4 = theta_sq * theta_sq;
      a = (theta - s) / (theta_sq * theta);
      const Scalar half_sin = sin(Scalar(0.5) * theta);
      // θ² + 2cos θ − 2 = θ² − 4 sin²(θ/2): avoids the absolute rounding error of cos θ ≈ 1.
      b = (theta_sq - Scalar(4) * half_sin * half_sin) / (Scalar(2) * theta_4);
      c = (Scalar(2) * theta - Scalar(3) * s + theta * co) / (Scalar(2) * theta_4 * theta);
    }
    const Matrix3 P = Rotation::hat(phi);
    const Matrix3 Rh = Rotation::hat(rho);
    const Matrix3 PR = P * Rh, RP = Rh * P, PRP = PR * P;
    return Scalar(0.5) * Rh + a * (PR + RP + PRP) + b * (P * PR + RP * P - Scalar(3) * PRP) +
           c * (PRP * P + P * PRP);
  }

  Rotation rotation_;
  Vector3 translation_;
};

using SE3d = SE3<double>;
using SE3f = SE3<float>;

}  // namespace liespline
