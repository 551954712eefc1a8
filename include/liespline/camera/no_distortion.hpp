#pragma once
// Kalibr's distortion_model "none": the identity on the normalised image plane, no coefficients.

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

struct NoDistortion : detail::Piece<"none"> {
  template <class T>
  static bool distort(const Parameters<T>& /*coefficients*/, const detail::Vector2<T>& undistorted, Distorted<T>* distorted) {
    distorted->value = undistorted;
    distorted->d_point.setIdentity();
    return true;
  }
};

}  // namespace liespline
