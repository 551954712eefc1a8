#pragma once
// Extended unified projection, Kalibr's camera_model "eucm": Khomutenko, Garcia and Martinet,
// IEEE RA-L 2016, "An Enhanced Unified Camera Model" (as restated by Usenko et al. 2018, sec. III-C):
//
//   d = √(β (x² + y²) + z²),   m = (x, y) / (α d + (1 − α) z)
//
// Own parameters, in Kalibr's order: [alpha, beta] (intrinsics [alpha, beta, fu, fv, pu, pv]);
// α ∈ [0, 1] and β > 0 are required.
// Domain: z > −w d with w = α/(1 − α) for α ≤ ½ and (1 − α)/α otherwise.
// Unprojection, r² = ‖m‖², defined for r² ≤ 1/(β (2α − 1)) when α > ½:
//
//   mz = (1 − β α² r²) / (α √(1 − (2α − 1) β r²) + 1 − α),   bearing = (mx, my, mz)/‖·‖.

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

struct ExtendedUnifiedProjection : detail::Piece<"eucm", "alpha", "beta"> {
  template <class T>
  static bool parameters_valid(const Parameters<T>& alpha_beta) {
    return alpha_beta(0) >= T(0) && alpha_beta(0) <= T(1) && alpha_beta(1) > T(0);
  }

  template <class T>
  static bool denominator(const Parameters<T>& alpha_beta, const detail::Vector3<T>& point, Denominator<T>* den) {
    const T& alpha = alpha_beta(0);
    const T rho_squared = point.x() * point.x() + point.y() * point.y();
    const T d_squared = alpha_beta(1) * rho_squared + point.z() * point.z();
    if (!(d_squared > T(0))) return false;
    using std::sqrt;
    const T d = sqrt(d_squared);
    if (!(point.z() > -detail::unified_domain_constant(alpha) * d)) return false;
    den->value = alpha * d + (T(1) - alpha) * point.z();
    if (!(den->value > T(0))) return false;
    // ∂d/∂p = (β x, β y, z)/d.
    const T alpha_over_d = alpha / d;
    den->d_point << alpha_over_d * alpha_beta(1) * point.x(), alpha_over_d * alpha_beta(1) * point.y(),
        alpha_over_d * point.z() + (T(1) - alpha);
    den->d_parameters << d - point.z(), alpha_over_d * rho_squared / T(2);
    return true;
  }

  template <class T>
  static bool unproject(const Parameters<T>& alpha_beta, const detail::Vector2<T>& normalised,
                        detail::Vector3<T>* bearing) {
    const T& alpha = alpha_beta(0);
    const T beta_r_squared = alpha_beta(1) * normalised.squaredNorm();
    const T inner = T(1) - (T(2) * alpha - T(1)) * beta_r_squared;
    if (!(inner >= T(0))) return false;
    using std::sqrt;
    // Zero only for α = 1 on the domain's edge, where mz is 0/0.
    const T mz_denominator = alpha * sqrt(inner) + T(1) - alpha;
    if (!(mz_denominator > T(0))) return false;
    const T mz = (T(1) - alpha * alpha * beta_r_squared) / mz_denominator;
    return detail::unit_bearing(detail::Vector3<T>(normalised.x(), normalised.y(), mz), bearing);
  }
};

}  // namespace liespline
