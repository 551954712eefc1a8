#pragma once
// Kalibr's distortion_model "none": the identity on the normalised image plane, no coefficients.

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

struct NoDistortion {
  static constexpr int kCoefficientCount = 0;
  static constexpr std::string_view kName = "none";
  static constexpr std::array<std::string_view, 0> kCoefficientNames{};

  template <class T>
  static bool distort(const Eigen::Matrix<T, kCoefficientCount, 1>& /*coefficients*/, const Eigen::Matrix<T, 2, 1>& undistorted,
                      detail::DistortedPoint<T, kCoefficientCount>* distorted) {
    distorted->value = undistorted;
    distorted->d_point.setIdentity();
    return true;
  }
};

}  // namespace liespline
