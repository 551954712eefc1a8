#pragma once
// The interface between the pieces a CameraModel is made of, and what they share.
//
// Projections (pinhole, omni, ds, eucm) map a point p = (x, y, z) in the camera frame to the
// normalised image point
//
//   m = (x, y) / den(p, θ)
//
// with a model-specific denominator den > 0 on the model's domain (θ = the projection's own
// parameters, e.g. ξ, α). A projection therefore only provides den and its gradients; the
// quotient rule below, shared by all, turns them into ∂m/∂p and ∂m/∂θ. A projection is a struct
// with kParameterCount, kName (Kalibr's camera_model), kParameterNames and
//   template <class T> static bool denominator(parameters, point, ProjectionDenominator<T, P>*);
//   template <class T> static bool unproject(parameters, normalised point, Vector3 bearing*);
//
// Distortions (none, radtan, equidistant) map m to the distorted point md on the same plane. A
// distortion is a struct with kCoefficientCount, kName (Kalibr's distortion_model),
// kCoefficientNames and
//   template <class T> static bool distort(coefficients, m, DistortedPoint<T, C>*);
// Each returns false outside its domain.

#include <array>
#include <cmath>
#include <string_view>

#include <Eigen/Core>

namespace liespline::detail {

/// den(p, θ) and its gradients with respect to the point and to the projection's parameters.
template <class T, int ParameterCount>
struct ProjectionDenominator {
  T value;
  Eigen::Matrix<T, 1, 3> d_point;
  Eigen::Matrix<T, 1, ParameterCount> d_parameters;
};

/// md and its Jacobians with respect to m and to the distortion coefficients.
template <class T, int CoefficientCount>
struct DistortedPoint {
  Eigen::Matrix<T, 2, 1> value;
  Eigen::Matrix<T, 2, 2> d_point;
  Eigen::Matrix<T, 2, CoefficientCount> d_coefficients;
};

/// m = (x, y)/den and its Jacobians by the quotient rule:
///   ∂m/∂p = ([𝟙₂ 0] − m ∂den/∂p)/den,   ∂m/∂θ = −m ∂den/∂θ / den.
template <class T, int ParameterCount>
void normalised_point_from_denominator(const Eigen::Matrix<T, 3, 1>& point,
                                       const ProjectionDenominator<T, ParameterCount>& den,
                                       Eigen::Matrix<T, 2, 1>* normalised,
                                       Eigen::Matrix<T, 2, 3>* d_normalised_d_point,
                                       Eigen::Matrix<T, 2, ParameterCount>* d_normalised_d_parameters) {
  const T inverse = T(1) / den.value;
  *normalised = point.template head<2>() * inverse;
  Eigen::Matrix<T, 2, 3> d_point = -(*normalised) * den.d_point;
  d_point(0, 0) += T(1);
  d_point(1, 1) += T(1);
  *d_normalised_d_point = d_point * inverse;
  *d_normalised_d_parameters = -(*normalised) * den.d_parameters * inverse;
}

/// The constant of the unified-model domains (Usenko et al. 2018, eq. (43) and after):
/// w = α/(1 − α) for α ≤ ½ and (1 − α)/α otherwise. For α > ½ the bound is tighter than den > 0,
/// so that no two points of the domain project to the same pixel (the unprojection is unique).
template <class T>
T unified_domain_constant(const T& alpha) {
  return alpha <= T(0.5) ? alpha / (T(1) - alpha) : (T(1) - alpha) / alpha;
}

/// The unit vector along `ray`; false for a zero or non-finite ray.
template <class T>
bool unit_bearing(const Eigen::Matrix<T, 3, 1>& ray, Eigen::Matrix<T, 3, 1>* bearing) {
  using std::isfinite;
  const T norm = ray.norm();
  if (!(norm > T(0)) || !isfinite(norm)) return false;
  *bearing = ray / norm;
  return true;
}

template <class T, int Rows, int Cols>
bool all_finite(const Eigen::Matrix<T, Rows, Cols>& m) {
  using std::isfinite;
  for (int i = 0; i < m.size(); ++i) {
    if (!isfinite(m.data()[i])) return false;
  }
  return true;
}

}  // namespace liespline::detail
