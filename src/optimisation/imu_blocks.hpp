#pragma once
// Internal to liespline::fit: the IMU's parameter blocks besides the trajectory, whatever the
// trajectory model — the gyroscope and accelerometer bias control points, gravity, the
// IMU-to-body rotation R_BI and the clock offset δτ — with their start values, manifolds,
// constants, random-walk priors and report.
//
// Both bias models share one residual type (bias_blocks.hpp). Blocks that are not estimated are
// passed and held constant: one residual type per sensor.

#include <ceres/problem.h>
#include <ceres/sphere_manifold.h>

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "bias_blocks.hpp"
#include "liespline/optimisation/lie_group_manifold.hpp"
#include "liespline/optimisation/residuals/segment_location.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "prepared_fit.hpp"

namespace liespline::fitting {

/// Sums over the IMU samples inside the poses' time range, under the pose-initialised
/// trajectory: Σ(ω_meas − R_BIᵀω) and Σ(p̈ − R·R_BI·(a_meas − b_a)), for the start values.
struct ImuStartSums {
  std::size_t samples = 0;
  Eigen::Vector3d rate_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
};

class ImuBlocks {
 public:
  ImuBlocks(const ImuFitOptions& imu, const PreparedFit& prepared);

  /// Gyroscope bias b_g = mean offset and gravity along the mean of the sums (unless given).
  void initialise(const ImuStartSums& sums);

  const ImuFitOptions& options() const { return imu_; }
  /// τ₀ [ns]: where the IMU residuals are placed on the trajectory (t + τ₀).
  TimeNs time_offset_ns() const { return seconds_to_ns(tau0_s_); }
  double time_offset_s() const { return tau0_s_ + delta_tau_s_; }
  double delta_time_offset_s() const { return delta_tau_s_; }
  void absorb_time_offset();
  /// Whether set_manifolds_and_constants holds δτ constant although it is estimated.
  void hold_time_offset(bool hold) { hold_time_offset_ = hold; }

  /// Where an IMU stamp falls on the bias spline (a constant bias: u = 0 of segment 0).
  SegmentLocation bias_location(TimeNs t) const;
  /// The bias, gravity (accelerometer), R_BI and δτ blocks after the trajectory blocks.
  void append_gyroscope_blocks(const SegmentLocation& bias_at, std::vector<double*>& blocks);
  void append_accelerometer_blocks(const SegmentLocation& bias_at, std::vector<double*>& blocks);
  /// The bias random walk between consecutive bias control points (random-walk spline only).
  void add_random_walk_priors(ceres::Problem& problem);
  void set_manifolds_and_constants(ceres::Problem& problem);

  /// Biases (and bias splines), gravity, τ with its σ (from `problem`, the last solve's) and R_BI into the result.
  void report(ceres::Problem& problem, FitResult& result) const;

 private:
  std::optional<double> time_offset_sigma(ceres::Problem& problem) const;

  ImuFitOptions imu_;
  BiasBlocks gyroscope_bias_, accelerometer_bias_;
  Eigen::Vector3d gravity_;
  Eigen::Vector4d imu_rotation_;
  double tau0_s_ = 0.0, delta_tau_s_ = 0.0;
  bool hold_time_offset_ = false;
  ceres::SphereManifold<3> sphere_manifold_;
  LieGroupManifold<SO3d> so3_manifold_;
};

}  // namespace liespline::fitting
