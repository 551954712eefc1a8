#pragma once
// Value, derivatives and control-point Jacobians of a spline at a time t, in one O(k) pass:
//
//   const auto J = evaluate_with_jacobians<kValueJacobian | kVelocityJacobian>(spline, t);
//   // J.first_index: the control point of block 0; J.value[m], J.velocity[m]: blocks of
//   // control point J.first_index + m; J.sample: value and body derivatives.
//
// Convention (segment_jacobians.hpp): right perturbation X_m·Exp(δ), right output error.
// A uniform spline on a cumulative group uses its cached increments (no Log is recomputed).
//
// Split R^3 × SO(3) spline: the rotation part holds 3×3 blocks with respect to the rotation
// control points and the position part 3×3 blocks (b_s^(n)(u)·𝟙) with respect to the position
// control points; the cross terms are zero. For one 6-DoF tangent per control point, ordered
// (translation, rotation) like SE(3), see pose_jacobians.hpp.

#include <cstddef>

#include "liespline/core/time.hpp"
#include "liespline/groups/rn.hpp"
#include "liespline/groups/so3.hpp"
#include "liespline/jacobians/segment_jacobians.hpp"
#include "liespline/spline/split_spline.hpp"
#include "liespline/spline/uniform_spline.hpp"

namespace liespline {

/// Segment `index` of a uniform spline at normalised time u.
template <JacobianRequest Request, LieGroup G, int K>
SegmentJacobians<G, K, Request> evaluate_with_jacobians_at(const UniformSpline<G, K>& spline,
                                                           std::size_t index,
                                                           const typename G::Scalar& u) {
  using Scalar = typename G::Scalar;
  constexpr int kMaxDerivative = Request.derivatives_needed();
  const Scalar inv_dt(spline.inverse_dt_seconds());
  auto out = [&] {
    if constexpr (VectorSpaceGroup<G>) {
      return vector_segment_jacobians<Request, K>(spline.control_points().data() + index,
                                                  uniform_coefficients<kMaxDerivative, K>(u, inv_dt));
    } else {
      const G* X = spline.control_points().data() + index;
      const std::array<typename G::Tangent, K> d = spline.segment_increments_at(index);
      std::array<typename G::Jacobian, K> right_inv;
      for (int j = 1; j < K; ++j) right_inv[j] = detail::increment_right_jacobian_inverse(X[j - 1], X[j], d[j]);
      return cumulative_segment_jacobians<Request, K>(X, d, right_inv,
                                                      cumulative_coefficients<kMaxDerivative, K>(u, inv_dt));
    }
  }();
  out.first_index = index;
  return out;
}

/// At time t; throws OutOfRange outside [t_min, t_max].
template <JacobianRequest Request, LieGroup G, int K>
SegmentJacobians<G, K, Request> evaluate_with_jacobians(const UniformSpline<G, K>& spline, TimeNs t) {
  const SegmentTime s = spline.segment(t);
  return evaluate_with_jacobians_at<Request>(spline, s.index, typename G::Scalar(s.u));
}

/// The split model: rotation and position Jacobians, each requested separately (a gyroscope
/// residual needs no position Jacobians, a position residual no rotation ones).
template <int K, JacobianRequest RotationRequest, JacobianRequest PositionRequest = RotationRequest,
          class Scalar = double>
struct SplitJacobians {
  std::size_t first_index = 0;
  SegmentJacobians<SO3<Scalar>, K, RotationRequest> rotation;
  SegmentJacobians<Rn<Scalar, 3>, K, PositionRequest> position;
};

/// One split segment from its K raw rotations R[0 … K−1] and positions p[0 … K−1].
template <JacobianRequest RotationRequest, int K, JacobianRequest PositionRequest = RotationRequest,
          class Scalar>
SplitJacobians<K, RotationRequest, PositionRequest, Scalar> split_segment_jacobians(
    const SO3<Scalar>* R, const Rn<Scalar, 3>* p, const Scalar& u, const Scalar& inv_dt) {
  return {0, segment_jacobians<RotationRequest, K>(R, u, inv_dt),
          segment_jacobians<PositionRequest, K>(p, u, inv_dt)};
}

template <JacobianRequest RotationRequest, JacobianRequest PositionRequest = RotationRequest, int K>
SplitJacobians<K, RotationRequest, PositionRequest> evaluate_with_jacobians(const SplitSpline<K>& spline,
                                                                            TimeNs t) {
  const SegmentTime s = spline.segment(t);
  return {s.index, evaluate_with_jacobians_at<RotationRequest>(spline.rotation_spline(), s.index, s.u),
          evaluate_with_jacobians_at<PositionRequest>(spline.position_spline(), s.index, s.u)};
}

}  // namespace liespline
