#pragma once
// Pinhole projection (Kalibr's camera_model "pinhole"): m = (x/z, y/z).
// Own parameters: none (the intrinsics [fu, fv, pu, pv] are applied by CameraModel).
// Domain: z > 0, the half-space in front of the camera. Unprojection: the bearing (mx, my, 1)/‖·‖,
// defined for every normalised point.

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

struct PinholeProjection : detail::Piece<"pinhole"> {
  template <class T>
  static bool parameters_valid(const Parameters<T>& /*parameters*/) {
    return true;
  }

  /// den = z; false behind the camera (z ≤ 0).
  template <class T>
  static bool denominator(const Parameters<T>& /*parameters*/, const detail::Vector3<T>& point, Denominator<T>* den) {
    if (!(point.z() > T(0))) return false;
    den->value = point.z();
    den->d_point << T(0), T(0), T(1);
    return true;
  }

  template <class T>
  static bool unproject(const Parameters<T>& /*parameters*/, const detail::Vector2<T>& normalised,
                        detail::Vector3<T>* bearing) {
    return detail::unit_bearing(detail::Vector3<T>(normalised.x(), normalised.y(), T(1)), bearing);
  }
};

}  // namespace liespline
