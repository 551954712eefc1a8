#pragma once
// SO(3), the group of 3-D rotations, stored as a unit quaternion with coefficients in memory
// order x, y, z, w (Eigen's own order, and the order of our JSON files).
// Tangent: body-frame rotation vector (axis·angle). hat(ω) is the skew-symmetric matrix ω∧.

#include <cmath>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liespline/core/errors.hpp"
#include "liespline/groups/scalar_math.hpp"

namespace liespline {

template <class Scalar_>
class SO3 {
 public:
  using Scalar = Scalar_;
  static constexpr int DoF = 3;
  static constexpr int num_parameters = 4;
  static constexpr bool is_vector_space = false;
  static constexpr std::string_view name = "SO3";

  using Tangent = Eigen::Matrix<Scalar, 3, 1>;
  using Point = Eigen::Matrix<Scalar, 3, 1>;
  using Jacobian = Eigen::Matrix<Scalar, 3, 3>;
  using Matrix = Eigen::Matrix<Scalar, 3, 3>;
  using Parameters = Eigen::Matrix<Scalar, 4, 1>;
  using Quaternion = Eigen::Quaternion<Scalar>;

  /// Norm tolerance: quaternions within it are normalised silently, others are rejected.
  static constexpr double kUnitNormTolerance = 1e-6;

  SO3() : q_(Scalar(1), Scalar(0), Scalar(0), Scalar(0)) {}

  /// From a quaternion; it must be unit up to kUnitNormTolerance (then it is normalised),
  /// otherwise InvalidControlPoint is thrown. Checked for floating-point scalars only.
  explicit SO3(const Quaternion& q) : q_(checked_unit(q.coeffs())) {}

  static SO3 identity() { return SO3(); }

  /// Parameters [qx, qy, qz, qw], checked like the quaternion constructor.
  static SO3 from_parameters(const Parameters& p) { return SO3(Unchecked{}, checked_unit(p)); }

  /// Projects ambient parameters onto the group (normalises the quaternion), as a manifold's
  /// Plus/Minus must for points Ceres moves off the unit sphere. Throws InvalidControlPoint only
  /// for non-finite or (near-)zero quaternions.
  static SO3 from_parameters_projected(const Parameters& p) {
    if constexpr (detail::is_floating_point_v<Scalar>) {
      if (!p.allFinite() || !(p.norm() > Scalar(1e-12))) {
        throw InvalidControlPoint("quaternion cannot be normalised: it is zero or not finite");
      }
    }
    return SO3(Unchecked{}, Parameters(p / p.norm()));
  }

  /// A rotation from a rotation matrix (re-orthonormalised through the quaternion).
  static SO3 from_matrix(const Matrix& R) { return SO3(Quaternion(R).normalized()); }

  Parameters parameters() const { return q_.coeffs(); }
  const Quaternion& quaternion() const { return q_; }
  Matrix matrix() const { return q_.toRotationMatrix(); }

  template <class NewScalar>
  SO3<NewScalar> cast() const {
    return SO3<NewScalar>::from_parameters(q_.coeffs().template cast<NewScalar>());
  }

  // ----- group operations -----
  SO3 operator*(const SO3& other) const { return SO3(Unchecked{}, q_ * other.q_); }
  SO3 inverse() const { return SO3(Unchecked{}, q_.conjugate()); }
  /// Rotates a point: R·p.
  Point act(const Point& p) const { return q_ * p; }
  Point operator*(const Point& p) const { return act(p); }

  /// Exp of a rotation vector, via the half-angle quaternion (cos θ/2, sin(θ/2)·ω/θ).
  static SO3 exp(const Tangent& omega) { return from_half_angle(omega, half_angle(omega.squaredNorm())); }

  /// Exp(φ) together with the coefficients of J_l(φ) = 𝟙 + a φ∧ + b φ∧², sharing one sincos
  /// (SE(3)'s Exp needs both).
  struct ExpWithJacobian {
    SO3 rotation;
    Scalar a;  ///< (1 − cos θ)/θ²
    Scalar b;  ///< (θ − sin θ)/θ³
  };
  static ExpWithJacobian exp_with_jacobian(const Tangent& phi) {
    const Scalar theta_sq = phi.squaredNorm();
    const HalfAngle h = half_angle(theta_sq);
    return {from_half_angle(phi, h), Scalar(2) * h.sin_over_theta * h.sin_over_theta,
            theta_minus_sin_over_cube(theta_sq, h)};
  }

  /// Log, the rotation vector with angle in [0, π]. Uses atan2 so that it stays accurate up to
  /// and including θ = π (where the quaternion's real part vanishes).
  Tangent log() const {
    using std::atan2;
    using std::sqrt;
    // q and −q are the same rotation; pick w ≥ 0 so that the angle is in [0, π].
    const Scalar sign = q_.w() < Scalar(0) ? Scalar(-1) : Scalar(1);
    const Scalar w = sign * q_.w();
    const Tangent v = sign * q_.vec();
    const Scalar n_sq = v.squaredNorm();
    if (n_sq < Scalar(detail::small_angle_squared<Scalar>())) {
      // θ/sin(θ/2) ≈ 2/w·(1 − n²/(3w²)) for small n = |sin(θ/2)|.
      return (Scalar(2) / w - Scalar(2) / Scalar(3) * n_sq / (w * w * w)) * v;
    }
    const Scalar n = sqrt(n_sq);
    return (Scalar(2) * atan2(n, w) / n) * v;
  }

  // ----- algebra -----
  static Matrix hat(const Tangent& w) {
    Matrix m;
    // Element by element: the comma initializer compiles to a loop several times slower.
    m(0, 0) = Scalar(0), m(0, 1) = -w.z(), m(0, 2) = w.y();
    m(1, 0) = w.z(), m(1, 1) = Scalar(0), m(1, 2) = -w.x();
    m(2, 0) = -w.y(), m(2, 1) = w.x(), m(2, 2) = Scalar(0);
    return m;
  }
  static Tangent vee(const Matrix& m) { return Tangent(m(2, 1), m(0, 2), m(1, 0)); }

  /// Adj_R = R.
  Jacobian adjoint() const { return matrix(); }
  /// Adj_{R⁻¹} a = Rᵀ a.
  Tangent inverse_adjoint_times(const Tangent& a) const { return q_.conjugate() * a; }
  /// Adj_{R⁻¹} as an operator to apply several times (Rᵀ; cheaper than repeated quaternion
  /// rotations once it is used for more than one vector).
  Jacobian inverse_adjoint_map() const { return matrix().transpose(); }
  /// [a, b] = a × b.
  static Tangent bracket(const Tangent& a, const Tangent& b) { return a.cross(b); }
  /// ad(a) = a∧, so that ad(a)·b = [a, b].
  static Jacobian ad(const Tangent& a) { return hat(a); }

  // ----- Jacobians, supplement eqs. (72)–(73) -----
  /// J_r(x) = 𝟙 − (1 − cos θ)/θ² x∧ + (θ − sin θ)/θ³ x∧²   (72)
  static Jacobian right_jacobian(const Tangent& x) {
    const Scalar theta_sq = x.squaredNorm();
    const HalfAngle h = half_angle(theta_sq);
    // (1 − cos θ)/θ² = 2 sin²(θ/2)/θ², free of cancellation.
    const Scalar a = Scalar(2) * h.sin_over_theta * h.sin_over_theta;
    const Scalar b = theta_minus_sin_over_cube(theta_sq, h);
    const Matrix X = hat(x);
    return Jacobian::Identity() - a * X + b * X * X;
  }

  /// J_r(x)⁻¹ = 𝟙 + ½ x∧ + (1/θ² − (1 + cos θ)/(2θ sin θ)) x∧²   (73)
  /// The coefficient is evaluated as 1/θ² − cot(θ/2)/(2θ), finite up to θ = π.
  static Jacobian right_jacobian_inverse(const Tangent& x) {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const Scalar theta_sq = x.squaredNorm();
    Scalar c;
    if (theta_sq < Scalar(detail::jacobian_series_angle<Scalar>() *
                          detail::jacobian_series_angle<Scalar>())) {
      c = Scalar(1) / Scalar(12) + theta_sq / Scalar(720) + theta_sq * theta_sq / Scalar(30240);
    } else {
      const Scalar theta = sqrt(theta_sq);
      const Scalar half = Scalar(0.5) * theta;
      c = Scalar(1) / theta_sq - cos(half) / (Scalar(2) * theta * sin(half));
    }
    const Matrix X = hat(x);
    return Jacobian::Identity() + Scalar(0.5) * X + c * X * X;
  }

  // ----- parameter Jacobians (for manifolds over the [qx, qy, qz, qw] layout) -----
  using PlusJacobian = Eigen::Matrix<Scalar, 4, 3>;
  using MinusJacobian = Eigen::Matrix<Scalar, 3, 4>;
  /// ∂ parameters(X·Exp(δ))/∂δ at δ = 0: q ⊗ (δ/2, 0) gives ½ [[w𝟙 + q_v∧], [−q_vᵀ]].
  PlusJacobian plus_jacobian() const {
    PlusJacobian J;
    J.template topRows<3>() = Scalar(0.5) * (q_.w() * Matrix::Identity() + hat(q_.vec()));
    J.template bottomRows<1>() = Scalar(-0.5) * q_.vec().transpose();
    return J;
  }
  /// ∂ Log(X⁻¹·Y)/∂ parameters(Y) at Y = X: 2·vec(q* ⊗ dq) gives 2 [w𝟙 − q_v∧, −q_v].
  /// It is a left inverse of plus_jacobian().
  MinusJacobian minus_jacobian() const {
    MinusJacobian J;
    J.template leftCols<3>() = Scalar(2) * (q_.w() * Matrix::Identity() - hat(q_.vec()));
    J.template rightCols<1>() = Scalar(-2) * q_.vec();
    return J;
  }

  // ----- fused pairs for the spline Jacobians (one set of transcendentals each) -----
  /// Exp(x) and J_r(x) = 𝟙 − a x∧ + b x∧² from one sincos, with x∧² = x xᵀ − θ² 𝟙.
  static std::pair<SO3, Jacobian> exp_and_right_jacobian(const Tangent& x) {
    const ExpWithJacobian e = exp_with_jacobian(x);
    return {e.rotation, identity_skew_outer(Scalar(1) - e.b * x.squaredNorm(), -e.a, e.b, x)};
  }

  /// Log(R) and J_r⁻¹(Log R): with q = ±(cos θ/2, sin(θ/2)·axis) the coefficient of (73) is
  /// 1/θ² − cot(θ/2)/(2θ) and cot(θ/2) = |w|/|v|, so Log's atan2 is the only transcendental.
  std::pair<Tangent, Jacobian> log_and_right_jacobian_inverse() const {
    using std::atan2;
    using std::sqrt;
    const Scalar n_sq = q_.vec().squaredNorm();
    if (n_sq < Scalar(0.25 * detail::jacobian_series_angle<Scalar>() * detail::jacobian_series_angle<Scalar>())) {
      const Tangent d = log();  // θ below the series angle: both from their series
      return {d, right_jacobian_inverse(d)};
    }
    const Scalar w = q_.w() < Scalar(0) ? -q_.w() : q_.w();  // q ~ −q: angle in [0, π]
    const Scalar n = sqrt(n_sq);
    const Scalar theta = Scalar(2) * atan2(n, w);
    const Tangent d = (q_.w() < Scalar(0) ? -theta / n : theta / n) * q_.vec();
    return {d, right_jacobian_inverse_from_half_angle(d, theta, w, n)};
  }

  /// J_r⁻¹(d) for d = Log(R) already known (e.g. a cached spline increment), from the
  /// quaternion as above: no trigonometric call at all.
  Jacobian right_jacobian_inverse_of_log(const Tangent& d) const {
    using std::sqrt;
    const Scalar theta_sq = d.squaredNorm();
    if (theta_sq < Scalar(detail::jacobian_series_angle<Scalar>() * detail::jacobian_series_angle<Scalar>())) {
      return right_jacobian_inverse(d);
    }
    const Scalar w = q_.w() < Scalar(0) ? -q_.w() : q_.w();
    return right_jacobian_inverse_from_half_angle(d, sqrt(theta_sq), w, q_.vec().norm());
  }

  /// α𝟙 + β x∧ + γ x xᵀ, the form of every function of x∧ (x∧² = x xᵀ − θ²𝟙), element by
  /// element: as an Eigen expression (outer product plus hat) it compiles to a loop through
  /// memory, several times slower in the spline Jacobians' hot path.
  static Matrix identity_skew_outer(const Scalar& alpha, const Scalar& beta, const Scalar& gamma,
                                    const Tangent& x) {
    const Scalar gx = gamma * x.x(), gy = gamma * x.y(), gz = gamma * x.z();
    const Scalar bx = beta * x.x(), by = beta * x.y(), bz = beta * x.z();
    const Scalar gxy = gx * x.y(), gxz = gx * x.z(), gyz = gy * x.z();
    Matrix m;
    m(0, 0) = alpha + gx * x.x(), m(0, 1) = gxy - bz, m(0, 2) = gxz + by;
    m(1, 0) = gxy + bz, m(1, 1) = alpha + gy * x.y(), m(1, 2) = gyz - bx;
    m(2, 0) = gxz - by, m(2, 1) = gyz + bx, m(2, 2) = alpha + gz * x.z();
    return m;
  }

  static Jacobian left_jacobian(const Tangent& x) { return right_jacobian(-x); }
  static Jacobian left_jacobian_inverse(const Tangent& x) { return right_jacobian_inverse(-x); }

 private:
  /// (73) with cot(θ/2) = cos_half/sin_half, and x∧² = x xᵀ − θ² 𝟙.
  static Jacobian right_jacobian_inverse_from_half_angle(const Tangent& d, const Scalar& theta,
                                                         const Scalar& cos_half, const Scalar& sin_half) {
    const Scalar theta_sq = theta * theta;
    const Scalar c = Scalar(1) / theta_sq - cos_half / (Scalar(2) * theta * sin_half);
    return identity_skew_outer(Scalar(1) - c * theta_sq, Scalar(0.5), c, d);
  }

  /// cos(θ/2) and sin(θ/2)/θ, with Taylor series near θ = 0 (no sqrt there, so Jets stay finite).
  struct HalfAngle {
    Scalar cos_half;
    Scalar sin_over_theta;
    Scalar theta;  ///< only meaningful when not small
    bool small;
  };
  static HalfAngle half_angle(const Scalar& theta_sq) {
    using std::cos;
    using std::sin;
    using std::sqrt;
    if (theta_sq < Scalar(detail::small_angle_squared<Scalar>())) {
      return {Scalar(1) - theta_sq / Scalar(8) + theta_sq * theta_sq / Scalar(384),
              Scalar(0.5) - theta_sq / Scalar(48) + theta_sq * theta_sq / Scalar(3840), Scalar(0), true};
    }
    const Scalar theta = sqrt(theta_sq);
    const Scalar half = Scalar(0.5) * theta;
    return {cos(half), sin(half) / theta, theta, false};
  }
  static SO3 from_half_angle(const Tangent& omega, const HalfAngle& h) {
    // Built coefficient by coefficient: a comma initializer here compiles to a slow dynamic loop.
    const Scalar f = h.sin_over_theta;
    return SO3(Unchecked{}, Quaternion(h.cos_half, f * omega.x(), f * omega.y(), f * omega.z()));
  }
  /// (θ − sin θ)/θ³ with sin θ = 2 sin(θ/2) cos(θ/2); series below jacobian_series_angle, where
  /// the difference cancels.
  static Scalar theta_minus_sin_over_cube(const Scalar& theta_sq, const HalfAngle& h) {
    if (theta_sq < Scalar(detail::jacobian_series_angle<Scalar>() *
                          detail::jacobian_series_angle<Scalar>())) {
      return Scalar(1) / Scalar(6) - theta_sq / Scalar(120) + theta_sq * theta_sq / Scalar(5040);
    }
    const Scalar sin_theta = Scalar(2) * h.sin_over_theta * h.theta * h.cos_half;
    return (h.theta - sin_theta) / (theta_sq * h.theta);
  }

  struct Unchecked {};
  SO3(Unchecked, const Parameters& c) : q_(c(3), c(0), c(1), c(2)) {}
  SO3(Unchecked, const Quaternion& q) : q_(q) {}

  static Parameters checked_unit(const Parameters& c) {
    if constexpr (detail::is_floating_point_v<Scalar>) {
      const Scalar norm = c.norm();
      if (!c.allFinite() || !(std::abs(norm - Scalar(1)) <= Scalar(kUnitNormTolerance))) {
        std::ostringstream msg;
        msg.precision(17);
        msg << "quaternion [qx,qy,qz,qw] = [" << c(0) << ", " << c(1) << ", " << c(2) << ", "
            << c(3) << "] has norm " << norm;
        msg.precision(6);  // the tolerance reads 1e-06, not its binary expansion
        msg << "; a rotation needs a finite quaternion with norm in [1 - " << kUnitNormTolerance
            << ", 1 + " << kUnitNormTolerance << "]";
        throw InvalidControlPoint(msg.str());
      }
      // Rescaling a quaternion that is unit up to rounding only perturbs its last bits and would
      // make from_parameters(X.parameters()) differ from X (no exact file round trip).
      if (std::abs(norm - Scalar(1)) <= Scalar(4) * std::numeric_limits<Scalar>::epsilon()) return c;
      return c / norm;
    } else {
      return c;
    }
  }

  Quaternion q_;
};

using SO3d = SO3<double>;
using SO3f = SO3<float>;

}  // namespace liespline
