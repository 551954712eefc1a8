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
#include <utility>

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

  // ----- fused pairs for the spline Jacobians (one set of transcendentals each) -----
  /// Exp(ξ) and J_r(ξ) = [[J_r(φ), Q(−ρ, −φ)], [0, J_r(φ)]], all from the rotation's one sincos.
  static std::pair<SE3, Jacobian> exp_and_right_jacobian(const Tangent& xi) {
    const Vector3 rho = xi.template head<3>();
    const Vector3 phi = xi.template tail<3>();
    const auto e = Rotation::exp_with_jacobian(phi);  // J_l(φ) = 𝟙 + α φ∧ + β φ∧²
    const Scalar theta_sq = phi.squaredNorm();
    const Vector3 phi_x_rho = phi.cross(rho);
    const SE3 X(Unchecked{}, e.rotation, rho + e.a * phi_x_rho + e.b * phi.cross(phi_x_rho));
    const Matrix3 J = Rotation::identity_skew_outer(Scalar(1) - e.b * theta_sq, -e.a, e.b, phi);
    Jacobian out;
    out = block_upper_triangular(J, q_block(-rho, -phi, q_coefficients(theta_sq, e.a, e.b)), J);
    return {X, out};
  }

  /// Log(X) and J_r⁻¹(Log X): the rotation's Log and J_r⁻¹(φ) share its atan2, and the
  /// coefficients of Q come from the quaternion's cos(θ/2) and sin(θ/2).
  std::pair<Tangent, Jacobian> log_and_right_jacobian_inverse() const {
    const auto [phi, J_inv] = rotation_.log_and_right_jacobian_inverse();
    Tangent xi;
    xi.template head<3>() = J_inv.transpose() * translation_;  // J_l⁻¹(φ) = J_r⁻¹(φ)ᵀ
    xi.template tail<3>() = phi;
    return {xi, right_jacobian_inverse_from(xi, J_inv)};
  }

  /// J_r⁻¹(ξ) for ξ = Log(X) already known (a cached spline increment), without any
  /// trigonometric call.
  Jacobian right_jacobian_inverse_of_log(const Tangent& xi) const {
    return right_jacobian_inverse_from(xi, rotation_.right_jacobian_inverse_of_log(xi.template tail<3>()));
  }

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

  /// J_r⁻¹(ξ) = [[J⁻¹, −J⁻¹ Q(−ρ, −φ) J⁻¹], [0, J⁻¹]] from J⁻¹ = J_r⁻¹(φ), for ξ = Log(X) of this
  /// element (the Q coefficients from its quaternion: cos(θ/2) = |w|, sin(θ/2) = |v|).
  Jacobian right_jacobian_inverse_from(const Tangent& xi, const Matrix3& J_inv) const {
    using std::sqrt;
    const Vector3 rho = xi.template head<3>();
    const Vector3 phi = xi.template tail<3>();
    const Scalar theta_sq = phi.squaredNorm();
    Scalar alpha(0), beta(0);  // J_l(φ) coefficients (1 − cos θ)/θ², (θ − sin θ)/θ³
    if (!(theta_sq < Scalar(q_block_series_angle() * q_block_series_angle()))) {
      const auto& q = rotation_.quaternion();
      const Scalar cos_half = q.w() < Scalar(0) ? -q.w() : q.w();
      const Scalar sin_half = q.vec().norm();
      const Scalar theta = sqrt(theta_sq);
      alpha = Scalar(2) * sin_half * sin_half / theta_sq;
      beta = (theta - Scalar(2) * sin_half * cos_half) / (theta_sq * theta);
    }
    const Matrix3 Q = q_block(-rho, -phi, q_coefficients(theta_sq, alpha, beta));
    Jacobian out;
    out = block_upper_triangular(J_inv, -(J_inv * Q) * J_inv, J_inv);
    return out;
  }

  /// The scalars a, b, c of Barfoot's Q(ρ, φ) (see q_block below).
  struct QCoefficients {
    Scalar a, b, c;
  };
  /// a = (θ − sin θ)/θ³ = β, b = (θ² + 2cos θ − 2)/(2θ⁴) = (1 − 2α)/(2θ²),
  /// c = (2θ − 3 sin θ + θ cos θ)/(2θ⁵) = (3β − α)/(2θ²), from the rotation's J_l coefficients
  /// α = (1 − cos θ)/θ² and β (sin θ = θ − βθ³, cos θ = 1 − αθ²); Taylor series below
  /// q_block_series_angle, where α and β are not needed.
  static QCoefficients q_coefficients(const Scalar& theta_sq, const Scalar& alpha, const Scalar& beta) {
    if (theta_sq < Scalar(q_block_series_angle() * q_block_series_angle())) {
      return {Scalar(1) / Scalar(6) - theta_sq / Scalar(120) + theta_sq * theta_sq / Scalar(5040),
              Scalar(1) / Scalar(24) - theta_sq / Scalar(720) + theta_sq * theta_sq / Scalar(40320),
              Scalar(1) / Scalar(120) - theta_sq / Scalar(2520) + theta_sq * theta_sq / Scalar(120960)};
    }
    const Scalar half_inv = Scalar(0.5) / theta_sq;
    return {beta, (Scalar(1) - Scalar(2) * alpha) * half_inv, (Scalar(3) * beta - alpha) * half_inv};
  }
  /// Q(ρ, φ) in closed form: with p = φ·ρ, φ∧ρ∧ = ρφᵀ − p𝟙, φ∧ρ∧φ∧ = −pφ∧ and
  /// u vᵀ − v uᵀ = (v × u)∧, the products of the definition collapse to
  ///   Q = [(½ − bθ²) ρ + (2b − a) p φ]∧ + a (ρφᵀ + φρᵀ) − 2cp φφᵀ + 2p(cθ² − a) 𝟙,
  /// element by element (no 3 × 3 products).
  static Matrix3 q_block(const Vector3& rho, const Vector3& phi, const QCoefficients& k) {
    const Scalar theta_sq = phi.squaredNorm();
    const Scalar p = phi.dot(rho);
    const Vector3 u = (Scalar(0.5) - k.b * theta_sq) * rho + ((Scalar(2) * k.b - k.a) * p) * phi;
    const Vector3 ar = k.a * rho;
    const Vector3 cp = (Scalar(2) * k.c * p) * phi;
    const Scalar diagonal = Scalar(2) * p * (k.c * theta_sq - k.a);
    const auto sym = [&](int i, int j) { return ar[i] * phi[j] + phi[i] * ar[j] - cp[i] * phi[j]; };
    Matrix3 Q;
    Q(0, 0) = sym(0, 0) + diagonal, Q(0, 1) = sym(0, 1) - u.z(), Q(0, 2) = sym(0, 2) + u.y();
    Q(1, 0) = sym(1, 0) + u.z(), Q(1, 1) = sym(1, 1) + diagonal, Q(1, 2) = sym(1, 2) - u.x();
    Q(2, 0) = sym(2, 0) - u.y(), Q(2, 1) = sym(2, 1) + u.x(), Q(2, 2) = sym(2, 2) + diagonal;
    return Q;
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
    if (theta_sq < Scalar(q_block_series_angle() * q_block_series_angle())) {
      return q_block(rho, phi, q_coefficients(theta_sq, Scalar(0), Scalar(0)));  // the series
    }
    const Scalar theta = sqrt(theta_sq);
    const Scalar s = sin(theta), co = cos(theta);
    const Scalar theta_4 = theta_sq * theta_sq;
    const Scalar half_sin = sin(Scalar(0.5) * theta);
    // θ² + 2cos θ − 2 = θ² − 4 sin²(θ/2): avoids the absolute rounding error of cos θ ≈ 1.
    return q_block(rho, phi,
                   QCoefficients{(theta - s) / (theta_sq * theta),
                                 (theta_sq - Scalar(4) * half_sin * half_sin) / (Scalar(2) * theta_4),
                                 (Scalar(2) * theta - Scalar(3) * s + theta * co) / (Scalar(2) * theta_4 * theta)});
  }

  Rotation rotation_;
  Vector3 translation_;
};

using SE3d = SE3<double>;
using SE3f = SE3<float>;

}  // namespace liespline
