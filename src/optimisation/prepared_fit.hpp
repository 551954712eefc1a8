#pragma once
// Internal to liespline::fit: the validated measurements and knots that trajectory_fitter.cpp
// hands to the per-(model, order) fitting code (fit_spline_model.hpp, instantiated in one
// generated translation unit per model and order so that builds parallelise).

#include <cstddef>
#include <vector>

#include "liespline/core/samples.hpp"
#include "liespline/optimisation/initialisation.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"

namespace liespline::fitting {

struct PreparedFit {
  std::vector<PoseSample> poses;           ///< used: sorted, finite, unit, inside the interval
  std::vector<ImuSample> imu;              ///< used (empty without FitOptions::imu)
  std::vector<PoseSample> initial_points;  ///< one (rotation, position) per control point
  KnotLayout layout{};
  TimeNs t_min_ns = 0, t_max_ns = 0;       ///< the spline's valid interval
  bool imu_only = false;                   ///< no poses: the orientation gauge is held at control point 0
  std::size_t dropped_poses = 0, dropped_imu = 0;
  std::size_t duplicate_poses = 0, duplicate_imu = 0;
  std::size_t imu_outside_time_offset_margin = 0;
};

/// The fit for one model and order, defined in fit_spline_model.hpp. Joint: SE(3); otherwise
/// split R^3 × SO(3), or SO(3) alone for TrajectoryModel::kSO3.
template <bool Joint, int K>
FitResult fit_spline_model(const PreparedFit& prepared, const FitOptions& options);

}  // namespace liespline::fitting
