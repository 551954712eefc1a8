#pragma once
// Equidistant (Kannala–Brandt) distortion, Kalibr's distortion_model "equidistant": Kannala and
// Brandt, IEEE TPAMI 2006, "A Generic Camera Model and Calibration Method for Conventional,
// Wide-Angle, and Fish-Eye Lenses", with four coefficients. Applied, as Kalibr does, to the
// pinhole-normalised point m (so z > 0): with r = ‖m‖ and θ = atan(r), the angle from the axis,
//
//   θd = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸),   md = (θd / r) m   (md = m at r = 0)
//
// Coefficients, in Kalibr's order: [k1, k2, k3, k4].
// Domain: θ ∈ [0, π/2) (from z > 0) where θd is increasing, dθd/dθ > 0; past the first
// turning point of the polynomial two angles would map to one radius, and those points are rejected.

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

struct EquidistantDistortion : detail::Piece<"equidistant", "k1", "k2", "k3", "k4"> {
  template <class T>
  static bool distort(const Parameters<T>& k, const detail::Vector2<T>& undistorted, Distorted<T>* distorted) {
    using std::atan;
    using std::sqrt;
    // md = g(r) m, so ∂md/∂m = g 𝟙 + (g'(r)/r) m mᵀ and ∂md/∂k_i = m θ^(2i+1)/r.
    const T r_squared = undistorted.squaredNorm();
    T g, g_slope_over_r, theta_over_r, theta_squared, slope;
    if (r_squared < T(kSeriesRadiusSquared)) {
      // θ = r − r³/3 + O(r⁵): g = 1 + (k1 − ⅓) r² and g'/r = 2 (k1 − ⅓), to O(r²) relative
      // (< 1e-8 here); the closed forms below cancel, and √ of 0 has no derivative for Jets.
      theta_squared = r_squared;
      theta_over_r = T(1) - r_squared / T(3);
      g = T(1) + (k(0) - T(1) / T(3)) * r_squared;
      g_slope_over_r = T(2) * (k(0) - T(1) / T(3));
      slope = T(1);
    } else {
      const T r = sqrt(r_squared);
      const T theta = atan(r);
      theta_squared = theta * theta;
      const T t = theta_squared;
      const T poly = T(1) + t * (k(0) + t * (k(1) + t * (k(2) + t * k(3))));
      slope = T(1) + t * (T(3) * k(0) + t * (T(5) * k(1) + t * (T(7) * k(2) + t * T(9) * k(3))));
      const T theta_d = theta * poly;
      theta_over_r = theta / r;
      g = theta_d / r;
      // g' = (dθd/dθ · dθ/dr · r − θd)/r², dθ/dr = 1/(1 + r²).
      g_slope_over_r = (slope * r / (T(1) + r_squared) - theta_d) / (r_squared * r);
    }
    distorted->value = g * undistorted;
    distorted->d_point = g_slope_over_r * undistorted * undistorted.transpose();
    distorted->d_point(0, 0) += g;
    distorted->d_point(1, 1) += g;
    T theta_power_over_r = theta_over_r * theta_squared;  // θ³/r
    for (int i = 0; i < kParameterCount; ++i) {
      distorted->d_coefficients.col(i) = theta_power_over_r * undistorted;
      theta_power_over_r *= theta_squared;
    }
    return slope > T(0);
  }

 private:
  static constexpr double kSeriesRadiusSquared = 1e-8;
};

}  // namespace liespline
