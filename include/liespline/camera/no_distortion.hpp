#pragma once
// Kalibr's distortion_model "none": the identity on the normalised image plane, no coefficients.

#include <array>
#include <string_view>

#include <Eigen/Core>

namespace liespline {

struct NoDistortion {
  static constexpr int kCoefficientCount = 0;
  static constexpr std::string_view kName = "none";
  static constexpr std::array<std::string_view, 0> kCoefficientNames{};

  template <class T>
  static bool distort(const Eigen::Matrix<T, kCoefficientCount, 1>& /*coefficients*/,
                      const Eigen::Matrix<T, 2, 1>& undistorted, Eigen::Matrix<T, 2, 1>* distorted,
                      Eigen::Matrix<T, 2, 2>* d_distorted_d_undistorted,
                      Eigen::Matrix<T, 2, kCoefficientCount>* /*d_distorted_d_coefficients*/) {
    *distorted = undistorted;
    d_distorted_d_undistorted->setIdentity();
    return true;
  }
};

}  // namespace liespline
