#pragma once
// A camera model as Kalibr composes it: a projection (pinhole, omni, ds, eucm) onto the normalised
// image plane, a distortion (none, radtan, equidistant) on that plane, then the affine map to
// pixels
//
//   pixel = (fu · md_x + pu,  fv · md_y + pv),   md = distort(project(p)).
//
// Parameters, Kalibr's order: the intrinsics (the projection's own parameters, then fu, fv, pu, pv:
// e.g. ds [xi, alpha, fu, fv, pu, pv]) followed by the distortion coefficients.
//
// Pixel convention (Kalibr's, and OpenCV's): the centre of the top-left pixel is (0, 0); u grows to
// the right, v downwards; the camera looks along +z.
//
// project and unproject return false, rather than a value, outside the model's domain: behind the
// camera, outside the projection's field of view, past a fold of the distortion, for parameters
// outside the model's range (fu, fv ≤ 0, α ∉ [0, 1], ...) and for non-finite results. They never
// allocate and are templated on the scalar so that ceres::Jet runs through them too.

#include <cmath>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/LU>

#include "liespline/camera/model_pieces.hpp"

namespace liespline {

namespace detail {

/// Newton's iterations solving distort(m) = md for m, started at md (the distortions are small
/// perturbations of the identity near the axis). Each step must stay in the distortion's domain
/// (where its Jacobian is invertible); failure to converge in kMaxIterations is reported as false.
/// One more step after convergence carries the derivatives of a ceres::Jet through the solution.
template <class Distortion, class T>
bool undistort(const typename Distortion::template Parameters<T>& coefficients,
               const Eigen::Matrix<T, 2, 1>& distorted, Eigen::Matrix<T, 2, 1>* undistorted) {
  constexpr int kMaxIterations = 30;
  // Relative to |md| + 1: a few ulps of the normalised coordinates, far below 1e-9 px at any focal length.
  const T tolerance = T(1e-15) * (T(1) + distorted.norm());
  Eigen::Matrix<T, 2, 1> m = distorted;
  typename Distortion::template Distorted<T> md;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    if (!Distortion::distort(coefficients, m, &md)) return false;
    const Eigen::Matrix<T, 2, 1> residual = md.value - distorted;
    const bool converged = residual.norm() <= tolerance;
    m -= md.d_point.inverse() * residual;
    if (!all_finite(m)) return false;
    if (converged) {
      *undistorted = m;
      return true;
    }
  }
  return false;
}

}  // namespace detail

template <class Projection_, class Distortion_>
struct CameraModel {
  using Projection = Projection_;
  using Distortion = Distortion_;
  static constexpr int kProjectionParameterCount = Projection::kParameterCount;
  static constexpr int kIntrinsicCount = kProjectionParameterCount + 4;
  static constexpr int kDistortionCount = Distortion::kParameterCount;
  static constexpr int kParameterCount = kIntrinsicCount + kDistortionCount;
  static constexpr std::string_view kCameraModel = Projection::kName;
  static constexpr std::string_view kDistortionModel = Distortion::kName;

  /// The name of parameter i (0 ≤ i < kParameterCount), e.g. "xi", "fu", "k1".
  static constexpr std::string_view parameter_name(int i) {
    constexpr std::string_view kAffineNames[4] = {"fu", "fv", "pu", "pv"};
    if (i < kProjectionParameterCount) return Projection::kParameterNames[std::size_t(i)];
    if (i < kIntrinsicCount) return kAffineNames[i - kProjectionParameterCount];
    return Distortion::kParameterNames[std::size_t(i - kIntrinsicCount)];
  }

  template <class T>
  using Parameters = Eigen::Matrix<T, kParameterCount, 1>;

  /// The pixel of a point in the camera frame, with the Jacobians if asked for; false outside the
  /// domain (the outputs are then unspecified but never read from NaN).
  template <class T>
  static bool project(const Parameters<T>& parameters, const Eigen::Matrix<T, 3, 1>& point_in_camera,
                      Eigen::Matrix<T, 2, 1>* pixel, Eigen::Matrix<T, 2, 3>* d_pixel_d_point = nullptr,
                      Eigen::Matrix<T, 2, kParameterCount>* d_pixel_d_parameters = nullptr) {
    const T& fu = parameters(kProjectionParameterCount);
    const T& fv = parameters(kProjectionParameterCount + 1);
    const typename Projection::template Parameters<T> projection_parameters =
        parameters.template head<kProjectionParameterCount>();
    if (!(fu > T(0)) || !(fv > T(0)) || !Projection::parameters_valid(projection_parameters)) return false;
    const typename Distortion::template Parameters<T> coefficients = parameters.template tail<kDistortionCount>();

    typename Projection::template Denominator<T> den;
    if (!Projection::denominator(projection_parameters, point_in_camera, &den)) return false;
    Eigen::Matrix<T, 2, 1> m;
    Eigen::Matrix<T, 2, 3> d_m_d_point;
    Eigen::Matrix<T, 2, kProjectionParameterCount> d_m_d_projection;
    detail::normalised_point_from_denominator(point_in_camera, den, &m, &d_m_d_point, &d_m_d_projection);

    typename Distortion::template Distorted<T> md;
    if (!Distortion::distort(coefficients, m, &md)) return false;

    const Eigen::Matrix<T, 2, 1> result(fu * md.value.x() + parameters(kProjectionParameterCount + 2),
                                        fv * md.value.y() + parameters(kProjectionParameterCount + 3));
    if (!detail::all_finite(result)) return false;
    *pixel = result;
    // Row i of the pixel is f_i times row i of md: scale the rows instead of multiplying by diag(f).
    const auto scale_rows = [&](auto matrix) {
      matrix.row(0) *= fu;
      matrix.row(1) *= fv;
      return matrix;
    };
    if (d_pixel_d_point != nullptr) *d_pixel_d_point = scale_rows(Eigen::Matrix<T, 2, 3>(md.d_point * d_m_d_point));
    if (d_pixel_d_parameters != nullptr) {
      d_pixel_d_parameters->template leftCols<kProjectionParameterCount>() =
          scale_rows(Eigen::Matrix<T, 2, kProjectionParameterCount>(md.d_point * d_m_d_projection));
      d_pixel_d_parameters->template middleCols<4>(kProjectionParameterCount) << md.value.x(), T(0), T(1), T(0),
          T(0), md.value.y(), T(0), T(1);
      d_pixel_d_parameters->template rightCols<kDistortionCount>() = scale_rows(md.d_coefficients);
    }
    return true;
  }

  /// The unit bearing of a pixel (iterative undistortion for radtan and equidistant); false outside
  /// the domain or when the undistortion does not converge.
  template <class T>
  static bool unproject(const Parameters<T>& parameters, const Eigen::Matrix<T, 2, 1>& pixel,
                        Eigen::Matrix<T, 3, 1>* bearing) {
    const T& fu = parameters(kProjectionParameterCount);
    const T& fv = parameters(kProjectionParameterCount + 1);
    const typename Projection::template Parameters<T> projection_parameters =
        parameters.template head<kProjectionParameterCount>();
    if (!(fu > T(0)) || !(fv > T(0)) || !Projection::parameters_valid(projection_parameters)) return false;
    const Eigen::Matrix<T, 2, 1> md((pixel.x() - parameters(kProjectionParameterCount + 2)) / fu,
                                    (pixel.y() - parameters(kProjectionParameterCount + 3)) / fv);
    if (!detail::all_finite(md)) return false;
    Eigen::Matrix<T, 2, 1> m;
    if constexpr (kDistortionCount == 0) {
      m = md;
    } else {
      if (!detail::undistort<Distortion>(
              typename Distortion::template Parameters<T>(parameters.template tail<kDistortionCount>()), md, &m)) {
        return false;
      }
    }
    Eigen::Matrix<T, 3, 1> result;
    if (!Projection::unproject(projection_parameters, m, &result) ||
        !detail::all_finite(result)) {
      return false;
    }
    *bearing = result;
    return true;
  }
};

}  // namespace liespline
