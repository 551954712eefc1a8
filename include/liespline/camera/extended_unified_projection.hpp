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

struct ExtendedUnifiedProjection {
  static constexpr int kParameterCount = 2;
  static constexpr std::string_view kName = "eucm";
  static constexpr std::array<std::string_view, 2> kParameterNames{"alpha", "beta"};

  template <class T>
  static bool parameters_valid(const T& alpha, const T& beta) {
    return alpha >= T(0) && alpha <= T(1) && beta > T(0);
  }

  template <class T>
  static bool denominator(const Eigen::Matrix<T, kParameterCount, 1>& parameters,
                          const Eigen::Matrix<T, 3, 1>& point, detail::ProjectionDenominator<T, kParameterCount>* den) {
    using std::sqrt;
    const T& alpha = parameters(0);
    const T& beta = parameters(1);
    if (!parameters_valid(alpha, beta)) return false;
    const T rho_squared = point.x() * point.x() + point.y() * point.y();
    const T d_squared = beta * rho_squared + point.z() * point.z();
    if (!(d_squared > T(0))) return false;
    const T d = sqrt(d_squared);
    if (!(point.z() > -detail::unified_domain_constant(alpha) * d)) return false;
    den->value = alpha * d + (T(1) - alpha) * point.z();
    if (!(den->value > T(0))) return false;
    // ∂d/∂p = (β x, β y, z)/d.
    const T alpha_over_d = alpha / d;
    den->d_point << alpha_over_d * beta * point.x(), alpha_over_d * beta * point.y(),
        alpha_over_d * point.z() + (T(1) - alpha);
    den->d_parameters << d - point.z(), alpha_over_d * rho_squared / T(2);
    return true;
  }

  template <class T>
  static bool unproject(const Eigen::Matrix<T, kParameterCount, 1>& parameters,
                        const Eigen::Matrix<T, 2, 1>& normalised, Eigen::Matrix<T, 3, 1>* bearing) {
    using std::sqrt;
    const T& alpha = parameters(0);
    const T& beta = parameters(1);
    if (!parameters_valid(alpha, beta)) return false;
    const T r_squared = normalised.squaredNorm();
    const T inner = T(1) - (T(2) * alpha - T(1)) * beta * r_squared;
    if (!(inner >= T(0))) return false;
    // Zero only for α = 1 on the domain's edge, where mz is 0/0.
    const T mz_denominator = alpha * sqrt(inner) + T(1) - alpha;
    if (!(mz_denominator > T(0))) return false;
    const T mz = (T(1) - beta * alpha * alpha * r_squared) / mz_denominator;
    const Eigen::Matrix<T, 3, 1> ray(normalised.x(), normalised.y(), mz);
    return detail::unit_bearing(ray, bearing);
  }
};

}  // namespace liespline
