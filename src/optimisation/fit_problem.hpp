#pragma once
// Internal to liespline::fit: what the solve loop (fit_solver.cpp, an ordinary translation unit)
// needs of a fit, so that only the problem builder (problem_builder.hpp) is a template over the
// trajectory model and the order.
//
// The IMU clock offset: IMU residuals are located at t + τ₀ and estimate δτ (τ = τ₀ + δτ,
// bounded). The first solve holds δτ at 0, so that the free solve starts from the minimum
// without the offset and can only lower its cost. When δτ moves a sample out of the segment it
// was placed in, τ₀ absorbs δτ and the problem is built and solved again from the current estimate.

#include <memory>

#include <ceres/problem.h>

#include "liespline/optimisation/trajectory_fitter.hpp"
#include "prepared_fit.hpp"

namespace liespline::fitting {

class FitProblem {
 public:
  virtual ~FitProblem() = default;
  /// A new Ceres problem on the current parameter values.
  virtual std::unique_ptr<ceres::Problem> build() = 0;
  /// Whether the estimated δτ moved an IMU sample out of the segment its residual was built for.
  virtual bool time_offset_moved_samples() const = 0;
  /// τ₀ ← τ₀ + δτ, δτ ← 0 (before the next build).
  virtual void absorb_time_offset() = 0;
  /// Whether the next build holds δτ constant (the first solve of a fit with the time offset).
  virtual void hold_time_offset(bool hold) = 0;
  /// The spline, the bias splines and what only the model knows of the report (residual RMS,
  /// biases, gravity, τ and its σ from `problem`, the last solve's, R_BI), at the current
  /// parameter values; the held-out measurements' residuals.
  virtual void finish(ceres::Problem& problem, FitOutcome& outcome) const = 0;
};

/// Solves (and re-solves for the time offset) and reports.
FitOutcome run_fit(FitProblem& problem, const PreparedFit& prepared, const FitOptions& options);

// The trajectory models (trajectory_models.hpp).
template <int K>
class SplitTrajectory;
template <int K>
class SE3Trajectory;
template <int K>
class SO3Trajectory;

/// The fit of one trajectory model and order (problem_builder.hpp), explicitly instantiated in
/// the generated translation units fit_<model>_order_<K>.cpp.
template <template <int> class Trajectory, int K>
FitOutcome fit_model(const PreparedFit& prepared, const FitOptions& options);

}  // namespace liespline::fitting
