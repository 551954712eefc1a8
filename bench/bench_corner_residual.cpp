// One camera frame's reprojection residuals (CornerResidual), evaluated with Jacobians as Ceres
// does inside the calibration solve: 36 corners of one image (a 6×6 AprilGrid seen in part), the
// split and the SE(3) pose model at K = 5 (the paper's Table 3 setting), a double-sphere camera,
// T_c_i and τ_c estimated, intrinsics fixed.
//
//   analytic_frame        : the frame as one SegmentBatchCostFunction block (what the calibration uses)
//   analytic_per_corner   : one analytic cost function per corner
//   autodiff_per_corner   : one ceres::AutoDiffCostFunction per corner (fixed-size Jets over the
//                           ambient parameters, then Ceres applies the manifolds)
//
// Time per frame; the ratios autodiff / analytic are what the Table 3 benchmark builds on.
// Build: cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DLIESPLINE_BUILD_BENCHMARKS=ON
//        -DLIESPLINE_BUILD_TESTS=OFF [-DLIESPLINE_NATIVE=ON]

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "liespline/camera/camera_models.hpp"
#include "liespline/optimisation/residuals/corner_residual.hpp"
#include "liespline/optimisation/residuals/cost_functions.hpp"
#include "liespline/optimisation/residuals/segment_batch.hpp"

namespace liespline::bench {
namespace {

constexpr int kCorners = 36;
constexpr int kOrder = 5;

// A frame: the blocks (trajectory around a rig 0.8 m above the board, T_c_i, τ_c), and corners
// where the camera sees them, measured 0.5 px off.
template <class Model>
struct Frame {
  using Residual = CornerResidual<Model, DoubleSphereCamera>;
  std::vector<std::vector<double>> blocks;
  std::vector<Residual> corners;

  Frame() {
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    const auto random_vector = [&](double scale) { return Eigen::Vector3d(n(rng), n(rng), n(rng)) * scale; };
    std::vector<SE3d> control_points;
    for (int m = 0; m < kOrder; ++m) {
      control_points.push_back(SE3d(SO3d::exp(random_vector(0.05)), Eigen::Vector3d(0, 0, -0.8) + random_vector(0.01)));
    }
    if constexpr (std::is_same_v<Model, SplitPoseModel<kOrder>>) {
      for (const SE3d& X : control_points) {
        const auto q = X.rotation().parameters();
        blocks.emplace_back(q.data(), q.data() + 4);
      }
      for (const SE3d& X : control_points) blocks.emplace_back(X.translation().data(), X.translation().data() + 3);
    } else {
      for (const SE3d& X : control_points) {
        const auto p = X.parameters();
        blocks.emplace_back(p.data(), p.data() + 7);
      }
    }
    CameraCalibration<DoubleSphereCamera> fixed;
    fixed.intrinsics << -0.2, 0.6, 190.0, 190.0, 255.0, 255.0;
    const auto extrinsics = fixed.camera_from_imu.parameters();
    blocks.emplace_back(extrinsics.data(), extrinsics.data() + 7);
    blocks.push_back({0.003});
    const SegmentLocation at{0, 0.4, 100.0};  // Δt = 10 ms
    std::vector<const double*> pointers;
    for (const auto& b : blocks) pointers.push_back(b.data());
    constexpr PoseNeeds kNeeds{.rotation = true, .position = true};
    const PoseKinematics<double> k = Model::template kinematics<kNeeds>(pointers.data(), at.u + 0.003 * at.inv_dt,
                                                                       at.inv_dt);
    const SE3d T_w_i(k.rotation, k.position);
    for (int c = 0; c < kCorners; ++c) {
      const Eigen::Vector3d p_c(0.1 * (c % 6) - 0.25, 0.1 * (c / 6) - 0.25, 0.8);
      const Eigen::Vector3d corner = (T_w_i * fixed.camera_from_imu.inverse()).act(p_c);
      Eigen::Vector2d pixel;
      DoubleSphereCamera::project(fixed.intrinsics, p_c, &pixel);
      corners.emplace_back(at, corner, pixel + Eigen::Vector2d(0.5, -0.5), SqrtInformation<2>::Identity(), fixed);
    }
  }

  std::vector<const double*> pointers() const {
    std::vector<const double*> p;
    for (const auto& b : blocks) p.push_back(b.data());
    return p;
  }
};

// Evaluates the cost functions with every Jacobian, as Ceres does once per iteration.
void evaluate(benchmark::State& state, const std::vector<std::unique_ptr<ceres::CostFunction>>& costs,
              const std::vector<const double*>& parameters) {
  std::vector<std::vector<double>> storage;
  std::vector<double*> jacobians;
  const auto& sizes = costs.front()->parameter_block_sizes();
  const int rows = costs.front()->num_residuals();
  for (int size : sizes) storage.emplace_back(static_cast<std::size_t>(rows * size));
  for (auto& s : storage) jacobians.push_back(s.data());
  std::vector<double> residuals(static_cast<std::size_t>(rows));
  for (auto _ : state) {
    for (const auto& cost : costs) {
      cost->Evaluate(parameters.data(), residuals.data(), jacobians.data());
      benchmark::DoNotOptimize(residuals.data());
      benchmark::ClobberMemory();
    }
  }
  state.SetLabel("per frame of " + std::to_string(kCorners) + " corners");
}

template <class Model>
void analytic_frame(benchmark::State& state) {
  const Frame<Model> frame;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  costs.push_back(std::make_unique<SegmentBatchCostFunction<typename Frame<Model>::Residual>>(frame.corners));
  evaluate(state, costs, frame.pointers());
}

template <class Model>
void analytic_per_corner(benchmark::State& state) {
  const Frame<Model> frame;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  for (const auto& corner : frame.corners) costs.push_back(make_analytic_cost_function(corner));
  evaluate(state, costs, frame.pointers());
}

template <class Model>
void autodiff_per_corner(benchmark::State& state) {
  const Frame<Model> frame;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  for (const auto& corner : frame.corners) costs.push_back(make_autodiff_cost_function(corner));
  evaluate(state, costs, frame.pointers());
}

BENCHMARK_TEMPLATE(analytic_frame, SplitPoseModel<kOrder>);
BENCHMARK_TEMPLATE(analytic_per_corner, SplitPoseModel<kOrder>);
BENCHMARK_TEMPLATE(autodiff_per_corner, SplitPoseModel<kOrder>);
BENCHMARK_TEMPLATE(analytic_frame, SE3PoseModel<kOrder>);
BENCHMARK_TEMPLATE(analytic_per_corner, SE3PoseModel<kOrder>);
BENCHMARK_TEMPLATE(autodiff_per_corner, SE3PoseModel<kOrder>);

}  // namespace
}  // namespace liespline::bench

BENCHMARK_MAIN();
