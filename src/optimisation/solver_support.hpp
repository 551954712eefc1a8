#pragma once
// Internal to liespline::fit: what the fitter's and the camera–IMU calibration's solves share —
// Levenberg–Marquardt options from FitOptions and Ceres' iterations forwarded to a FitProgress
// callback.

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include <exception>
#include <functional>

#include "liespline/optimisation/trajectory_fitter.hpp"

namespace liespline::fitting {

/// Levenberg–Marquardt with the sparse normal-equation solver (banded spline problems), silent,
/// with FitOptions' threads, iteration limit and tolerances.
inline ceres::Solver::Options solver_options(const FitOptions& options) {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.num_threads = options.threads;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.logging_type = ceres::SILENT;
  return solver;
}

/// Forwards Ceres' iterations to a progress function; an exception from it aborts the solve and
/// is kept in `error`, to be rethrown after it (it must not cross Ceres' frames).
class ProgressCallback final : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(const std::function<void(const FitProgress&)>& progress) : progress_(progress) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    try {
      progress_(FitProgress{s.iteration, s.cost, s.cost_change, s.gradient_max_norm, s.cumulative_time_in_seconds,
                            s.step_is_successful});
      return ceres::SOLVER_CONTINUE;
    } catch (...) {
      error = std::current_exception();
      return ceres::SOLVER_ABORT;
    }
  }
  std::exception_ptr error;

 private:
  const std::function<void(const FitProgress&)>& progress_;
};

}  // namespace liespline::fitting
