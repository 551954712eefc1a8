// The solve loop of every fit (fit_problem.hpp): Ceres Levenberg–Marquardt with the options of
// FitOptions, progress forwarded per iteration; with the IMU time offset a first solve that holds
// it, then re-solves while it moves samples across knots; and the report's solver part.

#include <ceres/ceres.h>

#include <algorithm>
#include <exception>
#include <functional>
#include <memory>
#include <vector>

#include "fit_problem.hpp"
#include "solver_support.hpp"

namespace liespline::fitting {
namespace {

// The gaps as the spline file keeps them: clipped to the valid interval, sorted by their start.
std::vector<MeasurementGap> gaps_inside(std::vector<MeasurementGap> gaps, TimeNs t_min_ns, TimeNs t_max_ns) {
  for (MeasurementGap& gap : gaps) {
    gap.begin_ns = std::max(gap.begin_ns, t_min_ns);
    gap.end_ns = std::min(gap.end_ns, t_max_ns);
  }
  gaps.erase(std::remove_if(gaps.begin(), gaps.end(), [](const MeasurementGap& g) { return g.begin_ns >= g.end_ns; }),
             gaps.end());
  std::stable_sort(gaps.begin(), gaps.end(),
                   [](const MeasurementGap& a, const MeasurementGap& b) { return a.begin_ns < b.begin_ns; });
  return gaps;
}

/// Adds one solve's summary to the report (times and iterations sum over solves).
void add_summary(const ceres::Solver::Summary& summary, bool first, FitReport& report) {
  if (first) report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.iterations += static_cast<int>(summary.iterations.size()) - 1;  // iteration 0 is the start
  report.solves += 1;
  report.solve_time_s += summary.total_time_in_seconds;
  report.solve_times += SolveTimes{summary.residual_evaluation_time_in_seconds,
                                   summary.jacobian_evaluation_time_in_seconds, summary.linear_solver_time_in_seconds,
                                   summary.total_time_in_seconds - summary.residual_evaluation_time_in_seconds -
                                       summary.jacobian_evaluation_time_in_seconds -
                                       summary.linear_solver_time_in_seconds};
  report.termination = summary.message;
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  report.num_residual_blocks = static_cast<std::size_t>(summary.num_residual_blocks);
  report.num_parameters = static_cast<std::size_t>(summary.num_effective_parameters_reduced);
}

}  // namespace

FitOutcome run_fit(FitProblem& fit, const PreparedFit& prepared, const FitOptions& options) {
  ceres::Solver::Options solver = solver_options(options);
  std::unique_ptr<ProgressCallback> callback;
  if (options.progress) {
    callback = std::make_unique<ProgressCallback>(options.progress);
    solver.callbacks.push_back(callback.get());
  }

  FitOutcome outcome;
  FitReport& report = outcome.result.report;
  // The time offset: first its start value held (the fit without it), then free from there, so
  // that Levenberg–Marquardt, which accepts only steps that lower the cost, cannot end above it.
  bool holding_time_offset = options.imu && options.imu->estimate_time_offset;
  fit.hold_time_offset(holding_time_offset);
  constexpr int kMaxSolves = 6;
  std::unique_ptr<ceres::Problem> problem;
  for (int round = 0; round < kMaxSolves; ++round) {
    problem = fit.build();
    ceres::Solver::Summary summary;
    ceres::Solve(solver, problem.get(), &summary);
    if (callback && callback->error) std::rethrow_exception(callback->error);
    add_summary(summary, round == 0, report);
    if (!summary.IsSolutionUsable()) throw InvalidArgument("the solver failed: " + summary.message);
    if (holding_time_offset) {
      report.final_cost_without_time_offset = summary.final_cost;
      holding_time_offset = false;
      fit.hold_time_offset(false);
      continue;
    }
    if (round + 1 == kMaxSolves || !fit.time_offset_moved_samples()) break;
    fit.absorb_time_offset();
  }

  report.order = prepared.grid.order;
  report.t_min_ns = prepared.t_min_ns;
  report.t_max_ns = prepared.t_max_ns;
  report.dt_ns = prepared.grid.dt_ns;
  report.num_control_points = prepared.grid.num_control_points;
  report.dropped_poses = prepared.dropped_poses;
  report.dropped_imu = prepared.dropped_imu;
  report.duplicate_poses = prepared.duplicate_poses;
  report.duplicate_imu = prepared.duplicate_imu;
  report.gaps = prepared.gaps;
  fit.finish(*problem, outcome);
  outcome.result.spline.measurement_gaps = gaps_inside(report.gaps, report.t_min_ns, report.t_max_ns);
  report.warnings = noise_model_warnings(report.residual_rms);
  return outcome;
}

}  // namespace liespline::fitting
