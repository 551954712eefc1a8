#pragma once
// What the four projections (pinhole, omni, ds, eucm) have in common: each maps a point p = (x, y, z)
// in the camera frame to the normalised image point
//
//   m = (x, y) / den(p, θ)
//
// with a model-specific denominator den > 0 on the model's domain (θ = the projection's own
// parameters, e.g. ξ, α). A projection therefore only provides den and its gradients; the
// quotient rule below, shared by all, turns them into ∂m/∂p and ∂m/∂θ.

#include <Eigen/Core>

namespace liespline::detail {

/// den(p, θ) and its gradients with respect to the point and to the projection's parameters.
template <class T, int ParameterCount>
struct ProjectionDenominator {
  T value;
  Eigen::Matrix<T, 1, 3> d_point;
  Eigen::Matrix<T, 1, ParameterCount> d_parameters;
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

}  // namespace liespline::detail
