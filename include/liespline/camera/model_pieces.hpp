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
// quotient rule below, shared by all, turns them into ∂m/∂p and ∂m/∂θ. A projection derives from
// Piece<"name", "parameter", ...> (Kalibr's camera_model and intrinsics names) and has
//   template <class T> static bool parameters_valid(parameters);
//   template <class T> static bool denominator(parameters, point, Denominator<T>*);
//   template <class T> static bool unproject(parameters, normalised point, Vector3<T>* bearing);
//
// Distortions (none, radtan, equidistant) map m to the distorted point md on the same plane. A
// distortion derives from Piece<"name", "coefficient", ...> (Kalibr's distortion_model and
// coefficient names) and has
//   template <class T> static bool distort(coefficients, m, Distorted<T>*);
// Each returns false outside its domain.

#include <array>
#include <cmath>
#include <cstddef>
#include <string_view>

#include <Eigen/Core>

namespace liespline::detail {

template <class T>
using Vector2 = Eigen::Matrix<T, 2, 1>;
template <class T>
using Vector3 = Eigen::Matrix<T, 3, 1>;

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

/// A name as a template argument (C++20 class-type non-type template parameter).
template <std::size_t Size>
struct FixedName {
  char text[Size]{};
  constexpr FixedName(const char (&name)[Size]) {  // NOLINT: implicit, so that "radtan" converts
    for (std::size_t i = 0; i < Size; ++i) text[i] = name[i];
  }
  constexpr std::string_view view() const { return {text, Size - 1}; }
};

/// What every piece declares: its Kalibr name and its parameters' names in Kalibr's order, the
/// parameter count they imply, and the fixed-size types of its interface.
template <FixedName Name, FixedName... ParameterNames>
struct Piece {
  static constexpr std::string_view kName = Name.view();
  static constexpr int kParameterCount = int(sizeof...(ParameterNames));
  static constexpr std::array<std::string_view, sizeof...(ParameterNames)> kParameterNames{ParameterNames.view()...};

  template <class T>
  using Parameters = Eigen::Matrix<T, kParameterCount, 1>;
  template <class T>
  using Denominator = ProjectionDenominator<T, kParameterCount>;
  template <class T>
  using Distorted = DistortedPoint<T, kParameterCount>;
};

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
