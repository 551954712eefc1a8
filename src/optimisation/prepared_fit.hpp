#pragma once
// Internal to liespline::fit: the validated measurements and knots that trajectory_fitter.cpp
// hands to the per-(model, order) fitting code (problem_builder.hpp, instantiated in one
// generated translation unit per model and order so that builds parallelise).

#include <cstddef>
#include <vector>

#include "liespline/measurements/samples.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "liespline/spline/knot_grid.hpp"

namespace liespline::fitting {

struct PreparedFit {
  std::vector<PoseSample> poses;           ///< used: sorted, finite, unit, inside the interval
  std::vector<ImuSample> imu;              ///< used (empty without FitOptions::imu)
  std::vector<PoseSample> initial_points;  ///< one (rotation, position) per control point
  KnotGrid grid;                           ///< the trajectory's knots
  TimeNs t_min_ns = 0, t_max_ns = 0;       ///< the spline's valid interval
  bool imu_only = false;                   ///< no poses: the orientation gauge is held at control point 0
  std::size_t dropped_poses = 0, dropped_imu = 0;
  std::size_t duplicate_poses = 0, duplicate_imu = 0;
  std::vector<MeasurementGap> gaps;        ///< of the poses, then of the IMU
  /// The automatic knot spacing's trials: measurements left out of the fit, whose residuals the
  /// fit reports (FitOutcome::held_out) without adding them to the problem.
  std::vector<PoseSample> held_out_poses;
  std::vector<ImuSample> held_out_imu;
};

/// A fit and, when PreparedFit has held-out measurements, their residuals against the noise model.
struct FitOutcome {
  FitResult result;
  std::vector<SensorResidualRms> held_out;
};

}  // namespace liespline::fitting
