#pragma once
// Compile-time options of the pose and IMU residuals: which optional parameter blocks a cost
// function takes (they follow the trajectory blocks, in this order) and which fixed values
// replace the others.
//
//   PositionResidual<SplitPoseModel<4>, ResidualOptions{.lever_arm = true}>
//   AccelerometerResidual<SE3PoseModel<5>, ResidualOptions{.bias_order = 4, .estimate_gravity = true}>

#include <sstream>
#include <string>

#include <Eigen/Core>

#include "liespline/core/errors.hpp"

namespace liespline {

struct ResidualOptions {
  /// IMU bias: 0 none, 1 one constant block double[3], K_b ≥ 2 a bias spline of order K_b
  /// (R^3, K_b blocks double[3] of control points j … j+K_b−1).
  int bias_order = 1;
  /// Accelerometer: world gravity g as a block double[3] [m/s²] (give it a
  /// ceres::SphereManifold<3> to keep |g| fixed); otherwise the fixed value of the calibration.
  bool estimate_gravity = false;
  /// IMU: the IMU-to-body rotation R_BI as a block double[4] (LieGroupManifold<SO3d>).
  bool estimate_imu_rotation = false;
  /// Position: measure the point p(t) + R(t)·ℓ with a body-frame lever arm ℓ.
  bool lever_arm = false;
  /// A clock offset τ [s] as a block double[1], always last: the residual is evaluated at
  /// t_meas + τ (see segment_location.hpp for the limits).
  bool estimate_time_offset = false;
};

namespace detail {

template <class Matrix>
const Matrix& check_finite(const Matrix& m, const char* what) {
  if (!m.allFinite()) {
    std::ostringstream msg;
    msg.precision(17);
    msg << what << " [" << m.reshaped().transpose() << "] is invalid; every entry must be finite";
    throw InvalidArgument(msg.str());
  }
  return m;
}

}  // namespace detail

}  // namespace liespline
