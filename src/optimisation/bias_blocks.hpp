#pragma once
// Internal to liespline::fit: one IMU sensor's bias as Ceres parameter blocks, shared by the
// trajectory fitter (imu_blocks.hpp) and the camera–IMU calibration (camera_imu_problem.hpp).
//
// The bias is read through a linear R³ spline's two control points (bias_order =
// kBiasSplineOrder in the IMU residuals), whatever the model (BiasModel, trajectory_fitter.hpp):
//  - kConstant: the first control point at u = 0 (coefficients 1, 0); the second is a dummy
//    block held constant, so that one residual type serves both models;
//  - kRandomWalkSpline: a spline covering the interval with knots every Δt_b, and the random-walk
//    prior b_{m+1} − b_m ~ N(0, σ_b²·Δt_b·𝟙) between consecutive control points.

#include <ceres/problem.h>

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "liespline/io/spline_description.hpp"
#include "liespline/optimisation/residuals/segment_location.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "liespline/spline/knot_grid.hpp"

namespace liespline::fitting {

class BiasBlocks {
 public:
  /// A constant zero bias.
  BiasBlocks() = default;
  /// The bias over [t_min_ns, t_max_ns] (the trajectory's interval), every control point at `initial`.
  BiasBlocks(BiasModel model, TimeNs t_min_ns, TimeNs t_max_ns, TimeNs knot_spacing_ns, const Eigen::Vector3d& initial);

  /// Every control point to `bias`.
  void set(const Eigen::Vector3d& bias);
  /// Where a time in [t_min_ns, t_max_ns] falls on the bias spline (a constant bias: u = 0 of segment 0).
  SegmentLocation location(TimeNs t) const;
  /// The kBiasSplineOrder blocks a residual at `at` (from location()) reads.
  void append(const SegmentLocation& at, std::vector<double*>& blocks);
  /// The random-walk prior between consecutive control points (kRandomWalkSpline only), for a
  /// random walk σ_b [unit/s/√Hz] (ImuNoise).
  void add_random_walk_prior(ceres::Problem& problem, double random_walk);
  /// Holds the dummy block constant, and every block unless `estimated`.
  void set_constants(ceres::Problem& problem, bool estimated);

  /// The blocks Ceres estimates (for the covariance): the constant bias, or every control point.
  std::vector<double*> estimated_blocks();
  /// The constant bias, or the spline's time average over the interval (sampled eight times per
  /// knot interval) with the spline itself in `spline` (Rn, dim 3, order kBiasSplineOrder).
  Eigen::Vector3d result(std::optional<io::SplineDescription>& spline) const;

 private:
  TimeNs t_min_ns_ = 0, t_max_ns_ = 0;
  std::optional<KnotGrid> grid_;  // kRandomWalkSpline
  std::vector<Eigen::Vector3d> points_ = std::vector<Eigen::Vector3d>(kBiasSplineOrder, Eigen::Vector3d::Zero());
};

}  // namespace liespline::fitting
