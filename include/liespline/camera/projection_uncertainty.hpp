#pragma once
// What an uncertainty of the intrinsics means in pixels: where does a fixed direction in the camera
// frame land, and how far can that move? For intrinsics θ with covariance Σ_θ, a bearing b
// (unprojected from pixel x with the estimate) lands at π(θ, b) with the 2×2 covariance
//
//   Σ_x = J Σ_θ Jᵀ,   J = ∂π/∂θ (2×P),
//
// and its larger standard deviation is √λ_max(Σ_x). A parameter's σ alone says little (what is a
// σ of 0.05 on ξ?), and the parameters trade off against one another (ξ against the focal lengths:
// a large σ on each can mean a small pixel effect over the image); Σ_x says it in the unit a user
// checks a calibration in.

#include <optional>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "liespline/camera/camera_models.hpp"
#include "liespline/core/errors.hpp"

namespace liespline {

/// The largest pixel σ of an intrinsics covariance over the image, and where it is.
struct ProjectionUncertainty {
  double max_sigma_px = 0.0;                              ///< √λ_max(J Σ_θ Jᵀ), the largest over the samples
  Eigen::Vector2d at_pixel = Eigen::Vector2d::Zero();     ///< the sample where it is (u, v) [px]
  int samples = 0;                                        ///< grid pixels inside the model's domain
};

/// Samples a grid × grid lattice of pixel centres covering the image ((i + ½)/grid of the width
/// and height), skipping pixels the model does not unproject (outside its field of view).
/// `covariance` is P×P in the order of camera.parameters. InvalidArgument for a covariance of the
/// wrong size or not finite, a grid < 2, or an invalid camera; nullopt if no sample unprojects.
inline std::optional<ProjectionUncertainty> projection_uncertainty(const CameraIntrinsics& camera,
                                                                   const Eigen::MatrixXd& covariance, int grid = 9) {
  camera.check();
  const Eigen::Index P = Eigen::Index(camera.parameters.size());
  if (covariance.rows() != P || covariance.cols() != P || !covariance.allFinite()) {
    throw InvalidArgument("intrinsics covariance of " + camera_model_kind_name(camera.kind) + ": " +
                          std::to_string(covariance.rows()) + " x " + std::to_string(covariance.cols()) +
                          (covariance.allFinite() ? "" : " with non-finite entries") + "; it must be a finite " +
                          std::to_string(P) + " x " + std::to_string(P) + " matrix");
  }
  if (grid < 2) throw InvalidArgument("projection_uncertainty: grid " + std::to_string(grid) + " must be >= 2");
  return visit_camera_model(camera.kind, [&]<class Model>() -> std::optional<ProjectionUncertainty> {
    const typename Model::template Parameters<double> theta = camera.fixed_size_parameters<Model>();
    const Eigen::Matrix<double, Model::kParameterCount, Model::kParameterCount> Sigma = covariance;
    ProjectionUncertainty result;
    for (int i = 0; i < grid; ++i) {
      for (int j = 0; j < grid; ++j) {
        const Eigen::Vector2d pixel((j + 0.5) / grid * camera.width - 0.5, (i + 0.5) / grid * camera.height - 0.5);
        Eigen::Vector3d bearing;
        Eigen::Vector2d reprojected;
        Eigen::Matrix<double, 2, Model::kParameterCount> J;
        if (!Model::unproject(theta, pixel, &bearing)) continue;  // outside the model's field of view
        if (!Model::template project<double>(theta, bearing, &reprojected, nullptr, &J)) continue;
        const Eigen::Matrix2d Sigma_x = J * Sigma * J.transpose();
        const double sigma = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(
                                                         Sigma_x, Eigen::EigenvaluesOnly).eigenvalues()(1)));
        if (result.samples == 0 || sigma > result.max_sigma_px) {
          result.max_sigma_px = sigma;
          result.at_pixel = pixel;
        }
        ++result.samples;
      }
    }
    if (result.samples == 0) return std::nullopt;
    return result;
  });
}

}  // namespace liespline
