#pragma once
// The camera–IMU rotation R_c_i (maps IMU-frame vectors into the camera frame) from angular
// rates at the same times: ω_c = R_c_i·(ω_i − b_g), ω_c the camera's body-frame angular velocity
// (e.g. from a spline fitted to the camera poses), ω_i the gyroscope, b_g an optional constant
// gyroscope bias.
//
// Least squares min Σ |ω_c − R (ω_i − b_g)|² is solved in closed form: for a fixed R the best
// constant c = −R b_g is mean(ω_c) − R mean(ω_i), so with the bias the rates are centred first;
// the rotation is then the orthogonal Procrustes (Kabsch) solution R = U diag(1, 1, ±1) Vᵀ from
// the SVD U S Vᵀ of Σ ω_c ω_iᵀ, the sign making det R = +1.
//
// Degeneracy: the covariance C of the IMU rates (about their mean when the bias is estimated,
// about zero otherwise: a constant rate cannot be told from a bias) has eigenvalues that are the
// squared RMS rates along its principal axes. Rates about one axis only leave the rotation about
// that axis undetermined; rates in a plane determine R in theory, but the joint calibration after
// this needs every axis excited, so the estimate is refused (valid = false, a message naming the
// axis and its RMS rate) whenever √(smallest eigenvalue) is below min_excitation_rad_s.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "liespline/calibration/input_checks.hpp"
#include "liespline/core/errors.hpp"
#include "liespline/groups/so3.hpp"

namespace liespline::calibration {

struct CameraImuRotationOptions {
  bool estimate_gyro_bias = false;
  /// The RMS rate [rad/s] every axis must see (about 3 °/s; hand-held calibration motion has
  /// 0.3–1 rad/s about each axis, a resting gyroscope's noise is far below).
  double min_excitation_rad_s = 0.05;
};

struct CameraImuRotationResult {
  SO3d camera_from_imu;                               ///< R_c_i
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  ///< b_g [rad/s], IMU frame; zero unless estimated
  double rms_residual_rad_s = 0.0;                    ///< √(mean |ω_c − R_c_i (ω_i − b_g)|²)
  /// Singular values of the IMU rates' covariance [rad²/s²], ascending: the squared RMS rates
  /// along `rate_axes`' columns (IMU frame). The first is the degeneracy measure.
  Eigen::Vector3d rate_covariance_singular_values = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rate_axes = Eigen::Matrix3d::Identity();
  bool valid = false;
  std::string why_not;  ///< empty when valid; otherwise what excitation is missing
};

/// R_c_i (and b_g when asked) from rates at the same times. Throws InvalidArgument for
/// different lengths, fewer than 3 samples, non-finite rates or a negative/non-finite
/// min_excitation_rad_s. Too little excitation gives valid = false with the estimate kept.
inline CameraImuRotationResult estimate_camera_imu_rotation(const std::vector<Eigen::Vector3d>& camera_rates,
                                                            const std::vector<Eigen::Vector3d>& imu_rates,
                                                            const CameraImuRotationOptions& options = {}) {
  detail::check_paired_sizes({"camera-IMU rotation", "camera rates", "IMU rates", "they must be at the same times",
                              "rate pairs"},
                             camera_rates.size(), imu_rates.size(), 3);
  if (!std::isfinite(options.min_excitation_rad_s) || options.min_excitation_rad_s < 0.0) {
    throw InvalidArgument("camera-IMU rotation: min_excitation_rad_s = " + std::to_string(options.min_excitation_rad_s) +
                          " must be finite and >= 0");
  }
  for (std::size_t k = 0; k < camera_rates.size(); ++k) {
    if (!camera_rates[k].allFinite() || !imu_rates[k].allFinite()) {
      throw InvalidArgument("camera-IMU rotation: rate pair " + std::to_string(k) + " (camera " +
                            detail::vector_text(camera_rates[k]) + ", IMU " + detail::vector_text(imu_rates[k]) +
                            " rad/s) is not finite");
    }
  }
  const double n = static_cast<double>(camera_rates.size());
  Eigen::Vector3d camera_mean = Eigen::Vector3d::Zero(), imu_mean = Eigen::Vector3d::Zero();
  if (options.estimate_gyro_bias) {
    for (std::size_t k = 0; k < camera_rates.size(); ++k) {
      camera_mean += camera_rates[k];
      imu_mean += imu_rates[k];
    }
    camera_mean /= n;
    imu_mean /= n;
  }
  Eigen::Matrix3d cross_moment = Eigen::Matrix3d::Zero(), imu_covariance = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < camera_rates.size(); ++k) {
    const Eigen::Vector3d c = camera_rates[k] - camera_mean, i = imu_rates[k] - imu_mean;
    cross_moment.noalias() += c * i.transpose();
    imu_covariance.noalias() += i * i.transpose();
  }
  imu_covariance /= n;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross_moment, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  CameraImuRotationResult result;
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  result.camera_from_imu = SO3d::from_matrix(R);
  if (options.estimate_gyro_bias) result.gyro_bias = imu_mean - R.transpose() * camera_mean;

  double residual_sq = 0.0;
  for (std::size_t k = 0; k < camera_rates.size(); ++k) {
    residual_sq += (camera_rates[k] - R * (imu_rates[k] - result.gyro_bias)).squaredNorm();
  }
  result.rms_residual_rad_s = std::sqrt(residual_sq / n);

  // The covariance is symmetric positive semi-definite: its eigen-decomposition is its SVD.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread(imu_covariance);
  result.rate_covariance_singular_values = spread.eigenvalues().cwiseMax(0.0);
  result.rate_axes = spread.eigenvectors();
  const double weakest_rms = std::sqrt(result.rate_covariance_singular_values(0));
  if (!(weakest_rms >= options.min_excitation_rad_s)) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "camera-IMU rotation: the rotation about axis " << detail::vector_text(result.rate_axes.col(0), 3)
        << " (IMU frame) is not excited: rates RMS " << weakest_rms << " rad/s about it"
        << (options.estimate_gyro_bias ? " (about their mean, as the bias is estimated)" : "") << ", need at least "
        << options.min_excitation_rad_s << " rad/s (min_excitation_rad_s); rotate the rig about that axis too";
    result.why_not = msg.str();
  } else {
    result.valid = true;
  }
  return result;
}

}  // namespace liespline::calibration
