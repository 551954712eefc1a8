#pragma once
// Unified (omnidirectional) projection, Kalibr's camera_model "omni": Mei and Rives, ICRA 2007,
// "Single View Point Omnidirectional Camera Calibration from Planar Grids". The point is put on
// the unit sphere and projected by a pinhole shifted by ξ along the axis:
//
//   d = ‖p‖,   m = (x, y) / (z + ξ d)
//
// Own parameter: [xi] (Kalibr's intrinsics are [xi, fu, fv, pu, pv]); ξ ≥ 0 is required.
// Domain (Usenko et al. 2018, sec. III-B, with ξ = α/(1 − α)): z > −w d with w = ξ for ξ ≤ 1 and
// w = 1/ξ for ξ > 1 (the latter keeps the unprojection unique). Unprojection, with r² = ‖m‖²:
//
//   s = (ξ + √(1 + (1 − ξ²) r²)) / (1 + r²),   bearing = (s mx, s my, s − ξ),
//
// which needs 1 + (1 − ξ²) r² ≥ 0, i.e. r² ≤ 1/(ξ² − 1) for ξ > 1.

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

struct OmniProjection {
  static constexpr int kParameterCount = 1;
  static constexpr std::string_view kName = "omni";
  static constexpr std::array<std::string_view, 1> kParameterNames{"xi"};

  template <class T>
  static bool denominator(const Eigen::Matrix<T, kParameterCount, 1>& parameters,
                          const Eigen::Matrix<T, 3, 1>& point, detail::ProjectionDenominator<T, kParameterCount>* den) {
    using std::sqrt;
    const T& xi = parameters(0);
    if (!(xi >= T(0))) return false;
    const T d_squared = point.squaredNorm();
    if (!(d_squared > T(0))) return false;
    const T d = sqrt(d_squared);
    const T w = xi <= T(1) ? xi : T(1) / xi;
    if (!(point.z() > -w * d)) return false;
    den->value = point.z() + xi * d;
    if (!(den->value > T(0))) return false;
    den->d_point = (xi / d) * point.transpose();
    den->d_point(2) += T(1);
    den->d_parameters(0) = d;
    return true;
  }

  template <class T>
  static bool unproject(const Eigen::Matrix<T, kParameterCount, 1>& parameters,
                        const Eigen::Matrix<T, 2, 1>& normalised, Eigen::Matrix<T, 3, 1>* bearing) {
    using std::sqrt;
    const T& xi = parameters(0);
    if (!(xi >= T(0))) return false;
    const T r_squared = normalised.squaredNorm();
    const T radicand = T(1) + (T(1) - xi * xi) * r_squared;
    if (!(radicand >= T(0))) return false;
    const T scale = (xi + sqrt(radicand)) / (T(1) + r_squared);
    const Eigen::Matrix<T, 3, 1> ray(scale * normalised.x(), scale * normalised.y(), scale - xi);
    // On the unit sphere analytically; normalised again against rounding.
    return detail::unit_bearing(ray, bearing);
  }
};

}  // namespace liespline
