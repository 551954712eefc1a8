#pragma once
// Pinhole projection (Kalibr's camera_model "pinhole"): m = (x/z, y/z).
// Own parameters: none (the intrinsics [fu, fv, pu, pv] are applied by CameraModel).
// Domain: z > 0, the half-space in front of the camera. Unprojection: the bearing (mx, my, 1)/‖·‖,
// defined for every normalised point.

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

struct PinholeProjection {
  static constexpr int kParameterCount = 0;
  static constexpr std::string_view kName = "pinhole";
  static constexpr std::array<std::string_view, 0> kParameterNames{};

  /// den = z; false behind the camera (z ≤ 0).
  template <class T>
  static bool denominator(const Eigen::Matrix<T, kParameterCount, 1>& /*parameters*/,
                          const Eigen::Matrix<T, 3, 1>& point, detail::ProjectionDenominator<T, kParameterCount>* den) {
    if (!(point.z() > T(0))) return false;
    den->value = point.z();
    den->d_point << T(0), T(0), T(1);
    return true;
  }

  template <class T>
  static bool unproject(const Eigen::Matrix<T, kParameterCount, 1>& /*parameters*/,
                        const Eigen::Matrix<T, 2, 1>& normalised, Eigen::Matrix<T, 3, 1>* bearing) {
    const Eigen::Matrix<T, 3, 1> ray(normalised.x(), normalised.y(), T(1));
    return detail::unit_bearing(ray, bearing);
  }
};

}  // namespace liespline
