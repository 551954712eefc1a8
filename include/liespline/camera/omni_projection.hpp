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

struct OmniProjection : detail::Piece<"omni", "xi"> {
  template <class T>
  static bool parameters_valid(const Parameters<T>& parameters) {
    return parameters(0) >= T(0);
  }

  template <class T>
  static bool denominator(const Parameters<T>& parameters, const detail::Vector3<T>& point, Denominator<T>* den) {
    using std::sqrt;
    const T& xi = parameters(0);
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
  static bool unproject(const Parameters<T>& parameters, const detail::Vector2<T>& normalised,
                        detail::Vector3<T>* bearing) {
    const T r_squared = normalised.squaredNorm();
    const T xi_squared = parameters(0) * parameters(0);
    const T radicand = T(1) + (T(1) - xi_squared) * r_squared;
    if (!(radicand >= T(0))) return false;
    using std::sqrt;
    const T scale = (parameters(0) + sqrt(radicand)) / (T(1) + r_squared);
    // On the unit sphere analytically; normalised again against rounding.
    return detail::unit_bearing(
        detail::Vector3<T>(scale * normalised.x(), scale * normalised.y(), scale - parameters(0)), bearing);
  }
};

}  // namespace liespline
