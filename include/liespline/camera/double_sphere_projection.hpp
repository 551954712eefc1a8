#pragma once
// Double sphere projection, Kalibr's camera_model "ds": Usenko, Demmel and Cremers, 3DV 2018,
// "The Double Sphere Camera Model", eqs. (40)–(47). The point goes on a unit sphere, the sphere is
// shifted by ξ to a second one, and the result is projected by a pinhole blended with weight α:
//
//   d1 = ‖p‖,   k = ξ d1 + z,   d2 = √(x² + y² + k²),   m = (x, y) / (α d2 + (1 − α) k)
//
// Own parameters, in Kalibr's order: [xi, alpha] (intrinsics [xi, alpha, fu, fv, pu, pv]);
// α ∈ [0, 1] and ξ ∈ [−1, 1] are required.
// Domain (eq. (43)): z > −w2 d1 with w1 = α/(1 − α) for α ≤ ½, (1 − α)/α otherwise, and
// w2 = (w1 + ξ)/√(2 w1 ξ + ξ² + 1).
// Unprojection (eqs. (45)–(47)), r² = ‖m‖², defined for r² ≤ 1/(2α − 1) when α > ½:
//
//   mz = (1 − α² r²) / (α √(1 − (2α − 1) r²) + 1 − α),
//   bearing ∝ (mz ξ + √(mz² + (1 − ξ²) r²)) / (mz² + r²) · (mx, my, mz) − (0, 0, ξ).

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

struct DoubleSphereProjection : detail::Piece<"ds", "xi", "alpha"> {
  template <class T>
  static bool parameters_valid(const Parameters<T>& xi_alpha) {
    return xi_alpha(1) >= T(0) && xi_alpha(1) <= T(1) && xi_alpha(0) >= T(-1) && xi_alpha(0) <= T(1);
  }

  template <class T>
  static bool denominator(const Parameters<T>& xi_alpha, const detail::Vector3<T>& point, Denominator<T>* den) {
    using std::sqrt;
    const T& xi = xi_alpha(0);
    const T& alpha = xi_alpha(1);
    const T d1_squared = point.squaredNorm();
    if (!(d1_squared > T(0))) return false;
    const T d1 = sqrt(d1_squared);
    const T w1 = detail::unified_domain_constant(alpha);
    const T w2_radicand = T(2) * w1 * xi + xi * xi + T(1);
    if (!(w2_radicand > T(0))) return false;
    const T w2 = (w1 + xi) / sqrt(w2_radicand);
    if (!(point.z() > -w2 * d1)) return false;
    const T k = xi * d1 + point.z();
    const T d2_squared = point.x() * point.x() + point.y() * point.y() + k * k;
    if (!(d2_squared > T(0))) return false;
    const T d2 = sqrt(d2_squared);
    den->value = alpha * d2 + (T(1) - alpha) * k;
    if (!(den->value > T(0))) return false;
    // ∂k/∂p = ξ p/d1 + e_z,  ∂d2/∂p = ((x, y, 0) + k ∂k/∂p)/d2.
    Eigen::Matrix<T, 1, 3> d_k = (xi / d1) * point.transpose();
    d_k(2) += T(1);
    Eigen::Matrix<T, 1, 3> d_d2 = k * d_k;
    d_d2(0) += point.x();
    d_d2(1) += point.y();
    d_d2 /= d2;
    den->d_point = alpha * d_d2 + (T(1) - alpha) * d_k;
    den->d_parameters(0) = (alpha * k / d2 + (T(1) - alpha)) * d1;  // ∂/∂ξ through k
    den->d_parameters(1) = d2 - k;                                     // ∂/∂α
    return true;
  }

  template <class T>
  static bool unproject(const Parameters<T>& xi_alpha, const detail::Vector2<T>& normalised,
                        detail::Vector3<T>* bearing) {
    using std::sqrt;
    const T& xi = xi_alpha(0);
    const T& alpha = xi_alpha(1);
    const T r_squared = normalised.squaredNorm();
    const T inner = T(1) - (T(2) * alpha - T(1)) * r_squared;
    if (!(inner >= T(0))) return false;
    // Zero only for α = 1 on the domain's edge, where mz is 0/0.
    const T mz_denominator = alpha * sqrt(inner) + T(1) - alpha;
    if (!(mz_denominator > T(0))) return false;
    const T mz = (T(1) - alpha * alpha * r_squared) / mz_denominator;
    const T outer = mz * mz + (T(1) - xi * xi) * r_squared;
    const T mz_r_squared = mz * mz + r_squared;
    if (!(outer >= T(0)) || !(mz_r_squared > T(0))) return false;
    const T scale = (mz * xi + sqrt(outer)) / mz_r_squared;
    return detail::unit_bearing(detail::Vector3<T>(scale * normalised.x(), scale * normalised.y(), scale * mz - xi),
                                bearing);
  }
};

}  // namespace liespline
