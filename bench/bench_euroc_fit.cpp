// The EuRoC V1_01 full fit through the library's fitter (fit_trajectory): ground-truth poses
// (200 Hz, 143.5 s) + the full IMU (200 Hz) of ../shared/data/euroc-v1_01_easy, split R^3 × SO(3),
// K = 5, Δt = 50 ms, constant biases and gravity estimated, Levenberg–Marquardt with sparse normal
// Cholesky, one thread, 50 iterations at most. One benchmark iteration is one fit; the reported
// time is Ceres' total solve time (manual time; loading, checks, initialisation and problem
// construction excluded), summed over the fitter's solves.
//
//   analytic_per_segment      our analytic Jacobians, one residual block per sensor and knot
//                             interval (the fitter's default, ResidualBlocks::kPerSegment)
//   analytic_per_measurement  our analytic Jacobians, one residual block per measurement
//   autodiff                  ceres::DynamicAutoDiffCostFunction (stride 8) through our
//                             recurrences, one block per measurement
//
// Counters: final_cost, initial_cost, iterations, residual_blocks, parameters, wall_s (the whole
// fit_trajectory call), Ceres' breakdown of the solve (jacobian_s, residual_s, linear_solver_s,
// other_s) and estimate_difference, the largest difference of a control point (m or rad), a bias
// or gravity from the per-measurement analytic fit (run once, untimed). Every mode must reach that
// fit's final cost (relative 1e-6) and its estimates (to 1e-6) or the benchmark fails with
// SkipWithError. Without the shared
// data (LIESPLINE_SHARED_DIR, default ../shared next to the source tree) it skips with a message.
//
// Build: cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DLIESPLINE_BUILD_BENCHMARKS=ON
//        -DLIESPLINE_BUILD_TESTS=OFF

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "liespline/io/euroc.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/tum.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"

namespace liespline {
namespace {

namespace fs = std::filesystem;

fs::path euroc_dir() {
  const char* shared = std::getenv("LIESPLINE_SHARED_DIR");
  return fs::path(shared ? shared : LIESPLINE_DEFAULT_SHARED_DIR) / "data/euroc-v1_01_easy";
}

struct EurocProblem {
  FitInput input;
  FitOptions options;
};

/// The data and options, loaded once; std::nullopt without the data.
const std::optional<EurocProblem>& euroc_problem() {
  static const std::optional<EurocProblem> problem = []() -> std::optional<EurocProblem> {
    const fs::path dir = euroc_dir();
    if (!fs::is_regular_file(dir / "imu0.csv")) return std::nullopt;
    EurocProblem p;
    const io::ReadOptions rounded{.quaternion_norm_tolerance = io::kRoundedQuaternionTolerance};
    p.input.poses = io::read_tum_trajectory(dir / "groundtruth_tum.txt", rounded).samples;
    p.input.imu = io::read_euroc_imu(dir / "imu0.csv").samples;
    p.options.model = TrajectoryModel::kSplit;
    p.options.order = 5;
    p.options.knot_spacing_ns = 50'000'000;
    // The overlap of both streams; the IMU samples outside it are dropped (counted).
    p.options.interval_begin_ns = std::max(p.input.poses.front().t_ns, p.input.imu.front().t_ns);
    p.options.interval_end_ns = std::min(p.input.poses.back().t_ns, p.input.imu.back().t_ns);
    p.options.out_of_range = OutOfRangePolicy::kDrop;
    p.options.pose_noise = {0.001, 0.001};
    p.options.imu = ImuFitOptions{.noise = io::read_imu_noise(dir / "imu0_sensor.yaml")};
    p.options.estimate_noise = false;  // one solve per run: the benchmark compares the solve itself
    p.options.threads = 1;
    p.options.max_iterations = 50;
    return p;
  }();
  return problem;
}

struct Mode {
  JacobianMode jacobians;
  ResidualBlocks blocks;
};
constexpr Mode kPerMeasurement{JacobianMode::kAnalytic, ResidualBlocks::kPerMeasurement};

FitOptions with_mode(Mode mode) {
  FitOptions options = euroc_problem()->options;
  options.jacobians = mode.jacobians;
  options.residual_blocks = mode.blocks;
  return options;
}

const FitResult& reference_fit() {
  static const FitResult fit = fit_trajectory(euroc_problem()->input, with_mode(kPerMeasurement));
  return fit;
}

/// Largest difference of the control points (quaternion and position parameters), biases and gravity.
double estimate_difference(const FitResult& a, const FitResult& b) {
  double d = 0.0;
  for (std::size_t m = 0; m < a.spline.control_points.size(); ++m)
    d = std::max(d, (a.spline.control_points[m] - b.spline.control_points[m]).cwiseAbs().maxCoeff());
  for (const auto& [x, y] : {std::pair{a.report.gyroscope_bias, b.report.gyroscope_bias},
                             std::pair{a.report.accelerometer_bias, b.report.accelerometer_bias},
                             std::pair{a.report.gravity, b.report.gravity}}) {
    if (x && y) d = std::max(d, (*x - *y).cwiseAbs().maxCoeff());
  }
  return d;
}

void BM_EurocV101Fit(benchmark::State& state, Mode mode) {
  if (!euroc_problem()) {
    state.SkipWithError(("EuRoC V1_01 not found in " + euroc_dir().string() + " (set LIESPLINE_SHARED_DIR); skipped").c_str());
    return;
  }
  const FitOptions options = with_mode(mode);
  FitResult fit;
  double wall_s = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    fit = fit_trajectory(euroc_problem()->input, options);
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(fit.report.solve_time_s);
  }
  const FitReport& report = fit.report;
  const FitReport& reference = reference_fit().report;
  if (std::abs(report.final_cost - reference.final_cost) > 1e-6 * reference.final_cost) {
    state.SkipWithError(("final cost " + std::to_string(report.final_cost) +
                         " differs from the per-measurement analytic fit's " + std::to_string(reference.final_cost))
                            .c_str());
    return;
  }
  const double difference = estimate_difference(fit, reference_fit());
  if (!(difference <= 1e-6)) {
    state.SkipWithError(("the estimates differ from the per-measurement analytic fit's by " +
                         std::to_string(difference))
                            .c_str());
    return;
  }
  state.counters["estimate_difference"] = difference;
  state.counters["jacobian_s"] = report.solve_times.jacobian_evaluation_s;
  state.counters["residual_s"] = report.solve_times.residual_evaluation_s;
  state.counters["linear_solver_s"] = report.solve_times.linear_solver_s;
  state.counters["other_s"] = report.solve_times.other_s;
  state.counters["final_cost"] = report.final_cost;
  state.counters["initial_cost"] = report.initial_cost;
  state.counters["iterations"] = report.iterations;
  state.counters["residual_blocks"] = static_cast<double>(report.num_residual_blocks);
  state.counters["parameters"] = static_cast<double>(report.num_parameters);
  state.counters["wall_s"] = wall_s;
}

BENCHMARK_CAPTURE(BM_EurocV101Fit, analytic_per_segment, Mode{JacobianMode::kAnalytic, ResidualBlocks::kPerSegment})
    ->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_EurocV101Fit, analytic_per_measurement, kPerMeasurement)
    ->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_EurocV101Fit, autodiff, Mode{JacobianMode::kAutodiff, ResidualBlocks::kPerMeasurement})
    ->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);

}  // namespace
}  // namespace liespline

BENCHMARK_MAIN();
