// The paper's camera–IMU calibration experiment (Table 3, docs/mathematics.md §5.2) on a simulated
// recording shaped like TUM-VI's calib-imu1: two 512×512 double-sphere cameras at 20 Hz
// (tum_vi_like_rig), 51.85 s, a 6×6 AprilGrid (0.088 m tags, spacing 0.3), an IMU at 200 Hz with
// TUM-VI's BMI160 noise, 0.5 px corners. The spline is of order K = 5 with Δt = 10 ms; one thread;
// intrinsics fixed; T_c_i, τ_c, gravity and the biases estimated.
//
// One benchmark iteration is one calibration solve: the library's own problem
// (src/optimisation/camera_imu_problem.hpp) built and solved from the same start (the
// initialisation, steps 1–3, runs once, untimed), without the covariance. Names are
// MODEL/DIFFERENTIATION with MODEL split or se3 and DIFFERENTIATION one of
//   analytic            our analytic Jacobians, one block per camera frame (CornerFrameCostFunction)
//                       and per IMU knot interval (what calibrate_camera_imu runs)
//   analytic_huber      the same with the library's default Huber loss per corner (every other
//                       configuration runs without a loss, as the paper's Ceres variants do)
//   analytic_per_residual  our analytic Jacobians, one block per corner and per IMU sample
//   autodiff            ceres::Jet through our O(k) recurrences, with the paper's blocks: one
//                       per camera frame (the trajectory evaluated once per frame, every
//                       derivative in one pass, the Huber loss per corner inside) and one
//                       fixed-size ceres::AutoDiffCostFunction per IMU sample (the library's
//                       FrameAutodiffBlocks, src/optimisation/frame_autodiff_blocks.hpp, what
//                       CameraImuCalibrationOptions::jacobians = autodiff runs)
//   baseline_autodiff   the same with the trajectory evaluated by the prior work's product rule
//                       (bench/baseline/baseline_pose_models.hpp)
// Counters: solve_s (the whole solve_calibration), jacobian_s, linear_solver_s (Ceres' split),
// iterations, final_cost, and the calibration's difference from split/analytic's: the largest
// over the cameras of |Δp| [mm], |ΔR| [deg] and |Δτ| [µs], also in units of split/analytic's
// posterior σ (max_difference_sigma); and the error against the simulated truth, the largest over
// the cameras (truth_error_mm, _deg, _ms). A configuration whose calibration differs from it by more
// than 0.1σ in some component fails with SkipWithError.
// covariance/marginal_information and covariance/sparse_qr: split/analytic's solve with the
// posterior σ by each CovarianceAlgorithm; covariance_s is the time of the σ alone, which must
// equal the reference's (the default, sparse QR) to 1e-6 relative.
// bench/calibration_table.py turns the JSON output into the table of docs/benchmarks.md.
//
// Build: cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DLIESPLINE_BUILD_BENCHMARKS=ON
//        -DLIESPLINE_BUILD_TESTS=OFF [-DLIESPLINE_NATIVE=ON]

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "baseline/baseline_pose_models.hpp"
#include "camera_imu_problem.hpp"
#include "frame_autodiff_blocks.hpp"
#include "liespline/simulation/calibration_simulator.hpp"

namespace liespline::bench {
namespace {

constexpr int K = kCalibrationOrder;
using Cameras = CameraModelList<DoubleSphereCamera>;

struct Recording {
  simulation::CalibrationSimulationOptions options;
  CameraImuCalibrationInput input;
  CameraImuCalibrationOptions calibration;
  std::vector<simulation::SimulatedCamera> truth;
};

const Recording& recording() {
  static const Recording r = [] {
    Recording r;
    r.options.motion.duration_s = 51.85;
    r.options.camera_rate_hz = 20.0;
    r.options.pixel_sigma_px = 0.5;
    r.options.imu.rate_hz = 200.0;
    // TUM-VI's BMI160 (its published imu_config): densities [·/√Hz] and random walks.
    r.options.imu.noise = {.gyroscope_noise_density = 0.00016,
                           .gyroscope_random_walk = 0.000022,
                           .accelerometer_noise_density = 0.0028,
                           .accelerometer_random_walk = 0.00086};
    const auto sim = simulation::simulate_calibration(r.options);
    const auto& n = r.options.imu.noise;
    r.input = {sim.frames, r.options.target, {}, sim.imu.measurements,
               ImuNoise{n.gyroscope_noise_density, n.gyroscope_random_walk, n.accelerometer_noise_density,
                        n.accelerometer_random_walk, r.options.imu.rate_hz, std::nullopt}};
    for (const auto& camera : sim.cameras) r.input.cameras.push_back({camera.intrinsics, std::nullopt, std::nullopt});
    r.truth = sim.cameras;
    r.calibration.threads = 1;
    r.calibration.compute_covariance = false;
    // The paper's Ceres variants have no robust loss; without one every configuration takes the
    // same Gauss–Newton steps, so the times differ by the differentiation alone. split/analytic_huber
    // is the library's default (Huber per corner) for reference.
    r.calibration.huber = false;
    return r;
  }();
  return r;
}

/// Steps 1–3 for a model, once.
const fitting::CalibrationStart& start(TrajectoryModel model) {
  static std::map<TrajectoryModel, fitting::CalibrationStart> starts;
  auto it = starts.find(model);
  if (it == starts.end()) {
    CameraImuCalibrationOptions options = recording().calibration;
    options.model = model;
    CameraImuCalibrationResult ignored;
    it = starts.emplace(model, fitting::initialise_calibration(recording().input, options, ignored)).first;
  }
  return it->second;
}

template <class Model, class Costs>
CameraImuCalibrationResult calibrate(TrajectoryModel model, Costs costs, bool covariance, bool huber = false,
                                     CovarianceAlgorithm algorithm = CovarianceAlgorithm::kCeresSparseQR) {
  CameraImuCalibrationOptions options = recording().calibration;
  options.model = model;
  options.compute_covariance = covariance;
  options.covariance_algorithm = algorithm;
  options.huber = huber;
  CameraImuCalibrationResult result;
  result.cameras.resize(recording().input.cameras.size());
  fitting::CalibrationStart x = start(model);
  fitting::solve_calibration<Model, Costs, Cameras>(recording().input, options, x, std::move(costs), result);
  fitting::finish_calibration(recording().input, options, x.x, result);
  return result;
}

/// split/analytic with the posterior σ, the reference of every configuration (untimed).
const CameraImuCalibrationResult& reference() {
  static const CameraImuCalibrationResult r =
      calibrate<SplitPoseModel<K>>(TrajectoryModel::kSplit, fitting::AnalyticBlocks{}, true);
  return r;
}

struct Difference {
  double position_mm = 0.0, rotation_deg = 0.0, time_offset_us = 0.0, sigma = 0.0;
};

Difference difference(const CameraImuCalibrationResult& result, const CameraImuCalibrationResult& ref) {
  Difference d;
  for (std::size_t c = 0; c < ref.cameras.size(); ++c) {
    const CalibratedCamera &a = result.cameras[c], &b = ref.cameras[c];
    const Eigen::Matrix<double, 6, 1> e = (b.camera_from_imu.inverse() * a.camera_from_imu).log();
    d.position_mm = std::max(d.position_mm, 1e3 * (a.camera_from_imu.translation() - b.camera_from_imu.translation()).norm());
    d.rotation_deg = std::max(d.rotation_deg, e.tail<3>().norm() * 180.0 / std::numbers::pi);
    d.time_offset_us = std::max(d.time_offset_us, 1e6 * std::abs(a.time_offset_s - b.time_offset_s));
    if (b.camera_from_imu_sigma && b.time_offset_sigma_s) {
      d.sigma = std::max(d.sigma, e.cwiseQuotient(*b.camera_from_imu_sigma).cwiseAbs().maxCoeff());
      d.sigma = std::max(d.sigma, std::abs(a.time_offset_s - b.time_offset_s) / *b.time_offset_sigma_s);
    }
  }
  return d;
}

template <class Model, class Costs>
void solve(benchmark::State& state, TrajectoryModel model, Costs costs, bool huber = false) {
  const CameraImuCalibrationResult& ref = reference();
  CameraImuCalibrationResult result;
  for (auto _ : state) result = calibrate<Model>(model, costs, false, huber);
  state.counters["solve_s"] = result.solve_time_s;
  state.counters["jacobian_s"] = result.jacobian_evaluation_time_s;
  state.counters["linear_solver_s"] = result.linear_solver_time_s;
  state.counters["iterations"] = result.iterations;
  state.counters["solves"] = result.solves;
  state.counters["final_cost"] = result.final_cost;
  state.counters["corners"] = double(result.cameras[0].corners + result.cameras[1].corners);
  const Difference d = difference(result, ref);
  state.counters["max_difference_mm"] = d.position_mm;
  state.counters["max_difference_deg"] = d.rotation_deg;
  state.counters["max_difference_us"] = d.time_offset_us;
  state.counters["max_difference_sigma"] = d.sigma;
  // Against the simulated truth (largest over the cameras).
  double error_mm = 0.0, error_deg = 0.0, error_ms = 0.0;
  for (std::size_t c = 0; c < result.cameras.size(); ++c) {
    const SE3d& truth = recording().truth[c].T_c_i;
    const SE3d& estimate = result.cameras[c].camera_from_imu;
    error_mm = std::max(error_mm, 1e3 * (estimate.translation() - truth.translation()).norm());
    error_deg = std::max(error_deg, (estimate.rotation().inverse() * truth.rotation()).log().norm() * 180.0 / std::numbers::pi);
    error_ms = std::max(error_ms, 1e3 * std::abs(result.cameras[c].time_offset_s -
                                                 ns_to_seconds(recording().truth[c].time_offset_ns)));
  }
  state.counters["truth_error_mm"] = error_mm;
  state.counters["truth_error_deg"] = error_deg;
  state.counters["truth_error_ms"] = error_ms;
  if (!result.converged) state.SkipWithError(("did not converge: " + result.termination).c_str());
  else if (!(d.sigma <= 0.1)) state.SkipWithError("the calibration differs from split/analytic's by more than 0.1 sigma");
}

/// The posterior σ of split/analytic's solve by each algorithm: covariance_s is the time of the σ
/// alone; they must equal the reference's (the default, sparse QR) to 1e-6 relative.
void covariance(benchmark::State& state, CovarianceAlgorithm algorithm) {
  const CameraImuCalibrationResult& ref = reference();
  CameraImuCalibrationResult result;
  for (auto _ : state) {
    result = calibrate<SplitPoseModel<K>>(TrajectoryModel::kSplit, fitting::AnalyticBlocks{}, true, false, algorithm);
  }
  state.counters["covariance_s"] = result.covariance_time_s;
  state.counters["solve_s"] = result.solve_time_s;
  double largest = 0.0;  // relative difference of the σ from the reference's
  for (std::size_t c = 0; c < ref.cameras.size(); ++c) {
    const CalibratedCamera &a = result.cameras[c], &b = ref.cameras[c];
    if (!a.camera_from_imu_sigma || !a.time_offset_sigma_s) return state.SkipWithError("no posterior sigma");
    largest = std::max(largest, (*a.camera_from_imu_sigma - *b.camera_from_imu_sigma)
                                    .cwiseQuotient(*b.camera_from_imu_sigma).cwiseAbs().maxCoeff());
    largest = std::max(largest, std::abs(*a.time_offset_sigma_s / *b.time_offset_sigma_s - 1.0));
  }
  state.counters["max_sigma_difference"] = largest;
  if (!(largest <= 1e-6)) state.SkipWithError("the posterior sigma differ from the default algorithm's");
}

template <template <int> class Model>
void register_model(const char* name, TrajectoryModel model, auto baseline) {
  using Baseline = typename decltype(baseline)::template Model<K>;
  const auto add = [&](const char* differentiation, auto run) {
    benchmark::RegisterBenchmark((std::string(name) + "/" + differentiation).c_str(), run)
        ->Iterations(1)
        ->Unit(benchmark::kSecond)
        ->UseRealTime();
  };
  add("analytic", [model](benchmark::State& s) { solve<Model<K>>(s, model, fitting::AnalyticBlocks{}); });
  add("analytic_huber", [model](benchmark::State& s) { solve<Model<K>>(s, model, fitting::AnalyticBlocks{}, true); });
  add("analytic_per_residual", [model](benchmark::State& s) {
    solve<Model<K>>(s, model, fitting::AnalyticBlocks{ResidualBlocks::kPerMeasurement});
  });
  const fitting::FrameAutodiffBlocks autodiff{CameraImuCalibrationOptions{}.huber_scale};  // recording().calibration's
  add("autodiff", [model, autodiff](benchmark::State& s) { solve<Model<K>>(s, model, autodiff); });
  add("baseline_autodiff", [model, autodiff](benchmark::State& s) { solve<Baseline>(s, model, autodiff); });
}

template <template <int> class M>
struct BaselineOf {
  template <int N>
  using Model = M<N>;
};

const bool registered = [] {
  register_model<SplitPoseModel>("split", TrajectoryModel::kSplit, BaselineOf<BaselineSplitPoseModel>{});
  register_model<SE3PoseModel>("se3", TrajectoryModel::kSE3, BaselineOf<BaselineSE3PoseModel>{});
  for (const auto& [name, algorithm] : {std::pair{"covariance/marginal_information", CovarianceAlgorithm::kMarginalInformation},
                                        std::pair{"covariance/sparse_qr", CovarianceAlgorithm::kCeresSparseQR}}) {
    benchmark::RegisterBenchmark(name, [algorithm](benchmark::State& s) { covariance(s, algorithm); })
        ->Iterations(1)
        ->Unit(benchmark::kSecond)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace
}  // namespace liespline::bench

BENCHMARK_MAIN();
