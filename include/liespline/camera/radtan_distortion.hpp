#pragma once
// Radial-tangential distortion, Kalibr's distortion_model "radtan" (Brown–Conrady with two radial
// and two tangential terms; OpenCV's k1, k2, p1, p2 with p1 = r1, p2 = r2). On the normalised point
// m = (mx, my), r² = mx² + my²:
//
//   md = m (1 + k1 r² + k2 r⁴) + (2 r1 mx my + r2 (r² + 2 mx²),  r1 (r² + 2 my²) + 2 r2 mx my)
//
// Coefficients, in Kalibr's order: [k1, k2, r1, r2].
// Domain: where the map is locally invertible, det(∂md/∂m) > 0. Beyond the first fold (strong
// barrel distortion far off axis) two points would map to one pixel; those points are rejected.

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

struct RadialTangentialDistortion : detail::Piece<"radtan", "k1", "k2", "r1", "r2"> {
  template <class T>
  static bool distort(const Parameters<T>& coefficients, const detail::Vector2<T>& undistorted, Distorted<T>* distorted) {
    const T& k1 = coefficients(0);
    const T& k2 = coefficients(1);
    const T& r1 = coefficients(2);
    const T& r2 = coefficients(3);
    const T& mx = undistorted.x();
    const T& my = undistorted.y();
    const T mx_my = mx * my;
    const T r_squared = mx * mx + my * my;
    const T radial = T(1) + k1 * r_squared + k2 * r_squared * r_squared;
    distorted->value << mx * radial + T(2) * r1 * mx_my + r2 * (r_squared + T(2) * mx * mx),
        my * radial + r1 * (r_squared + T(2) * my * my) + T(2) * r2 * mx_my;
    // ∂radial/∂m = radial_slope · m.
    const T radial_slope = T(2) * k1 + T(4) * k2 * r_squared;
    const T cross = radial_slope * mx_my + T(2) * r1 * mx + T(2) * r2 * my;
    distorted->d_point << radial + radial_slope * mx * mx + T(2) * r1 * my + T(6) * r2 * mx, cross,
        cross, radial + radial_slope * my * my + T(6) * r1 * my + T(2) * r2 * mx;
    distorted->d_coefficients << mx * r_squared, mx * r_squared * r_squared, T(2) * mx_my,
        r_squared + T(2) * mx * mx,
        my * r_squared, my * r_squared * r_squared, r_squared + T(2) * my * my, T(2) * mx_my;
    return distorted->d_point.determinant() > T(0);
  }
};

}  // namespace liespline
