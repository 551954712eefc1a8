#pragma once
// Internal to liespline::fit: the joint Ceres problem of the camera–IMU calibration
// (camera_imu_calibration.hpp, steps 4 and 5), templated so that the paper's Table 3 benchmark
// (bench/bench_camera_imu_calibration.cpp) solves the library's own problem with each way of
// differentiating it:
//
//   CalibrationStart start = initialise_calibration(input, options, result);   // steps 1–3
//   solve_calibration<SplitPoseModel<5>>(input, options, start, AnalyticBlocks{}, result);
//   finish_calibration(input, options, start.x, result);                        // T_c_i, τ_c, statistics
//
// Model is the trajectory's pose model (pose_models.hpp, or a baseline one in bench/), Costs how
// a list of residuals on the same blocks becomes Ceres residual blocks (residual_stream.hpp:
// AnalyticBlocks, AutodiffBlocks; frame_autodiff_blocks.hpp: FrameAutodiffBlocks, what
// solve_calibration_by_autodiff uses), Cameras the camera models the problem can hold (all by
// default; the benchmark compiles its one).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/sphere_manifold.h>

#include <Eigen/Core>

#include "liespline/optimisation/camera_imu_calibration.hpp"
#include "liespline/optimisation/lie_group_manifold.hpp"
#include "liespline/optimisation/residuals/corner_residual.hpp"
#include "liespline/optimisation/residuals/imu_residuals.hpp"
#include "liespline/optimisation/sqrt_information.hpp"
#include "liespline/spline/knot_grid.hpp"
#include "bias_blocks.hpp"
#include "residual_statistics.hpp"
#include "residual_stream.hpp"
#include "solver_support.hpp"

namespace liespline::fitting {

template <class Model>
using CalibrationGyroscope = GyroscopeResidual<Model, ResidualOptions{.bias_order = kBiasSplineOrder}>;
template <class Model>
using CalibrationAccelerometer =
    AccelerometerResidual<Model, ResidualOptions{.bias_order = kBiasSplineOrder, .estimate_gravity = true}>;
/// A corner of the calibration: T_c_i, the intrinsics and τ_c are blocks; the problem holds the
/// intrinsics constant unless CameraImuCalibrationOptions::estimate_intrinsics, so that one type
/// serves both (the frame's rows follow: residual_stream.hpp).
template <class Model, class Camera>
using CalibrationCorner = CornerResidual<Model, Camera, CameraResidualOptions{.estimate_intrinsics = true}>;

/// A camera frame with its target pose from the planar-pose step.
struct PosedFrame {
  const io::CornerFrame* frame;
  SE3d world_from_camera;  // T_w_c = T_c_t⁻¹ (world = target)
};

/// What the initialisation found for one camera.
struct CameraStart {
  std::vector<PosedFrame> frames;  // time order
  std::size_t rejected = 0;
  SE3d camera_from_imu;
  double time_offset_s = 0.0;
  Eigen::Vector3d gyroscope_bias = Eigen::Vector3d::Zero();
};

/// The unknowns: the spline's control points and the calibration blocks.
struct CalibrationUnknowns {
  KnotGrid grid;
  bool se3 = false;                         // the joint SE(3) model: `poses`; the split model: the other two
  std::vector<Eigen::Matrix<double, 7, 1>> poses;  // SE3 control points [q, t]
  std::vector<Eigen::Vector4d> rotations;  // SO3 control points [q]
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Matrix<double, 7, 1>> camera_from_imu;  // per camera [q, t]
  std::vector<Eigen::VectorXd> intrinsics;                   // per camera, Kalibr's order
  std::vector<double> tau0_s, delta_tau_s;                   // τ_c = τ0 + δτ; frames placed at t + τ0
  BiasBlocks gyroscope_bias, accelerometer_bias;  // constant or random-walk splines (bias_blocks.hpp)
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();

  /// The trajectory blocks of the segment whose first control point is `first`.
  void append_trajectory(std::size_t first, bool rotation, bool position, std::vector<double*>& blocks) {
    constexpr int K = kCalibrationOrder;
    if (se3) {  // one block per control point, whatever the residual reads
      for (int j = 0; j < K; ++j) blocks.push_back(poses[first + j].data());
      return;
    }
    for (int j = 0; rotation && j < K; ++j) blocks.push_back(rotations[first + j].data());
    for (int j = 0; position && j < K; ++j) blocks.push_back(positions[first + j].data());
  }
};

/// Steps 1–3: the posed frames, τ_c and R_c_i per camera, and the start of every unknown.
struct CalibrationStart {
  std::vector<CameraStart> cameras;
  CalibrationUnknowns x;
};

/// Checks the input (camera_imu_calibration.hpp lists what it refuses), runs steps 1–3 and fills
/// result.cameras' frame counts and start values and result.initialisation_time_s.
CalibrationStart initialise_calibration(const CameraImuCalibrationInput& input,
                                        const CameraImuCalibrationOptions& options,
                                        CameraImuCalibrationResult& result);

/// Step 5: the posterior σ of T_c_i (tangent) and τ_c per camera; left unset where the
/// covariance is rank-deficient.
void posterior_sigmas(ceres::Problem& problem, CalibrationUnknowns& x, std::vector<CalibratedCamera>& cameras,
                      CovarianceAlgorithm algorithm);

/// After the solve: T_c_i, τ_c, biases, gravity, the spline's interval and the warnings.
void finish_calibration(const CameraImuCalibrationInput& input, const CameraImuCalibrationOptions& options,
                        const CalibrationUnknowns& x, CameraImuCalibrationResult& result);

/// The corner residuals of one camera frame, with the blocks they read.
template <class Model, class Camera>
struct FrameBlock {
  int camera;
  std::vector<CalibrationCorner<Model, Camera>> corners;
  std::vector<double*> blocks;
  const io::CornerFrame* frame = nullptr;  // its corners in the order of `corners`
};

/// The residuals of the problem, as built for the current τ0 (rebuilt when frames change segment).
template <class Model, class Costs, class Cameras = CameraModelTypes>
class CalibrationProblem {
 public:
  CalibrationProblem(const CameraImuCalibrationInput& input, const CameraImuCalibrationOptions& options,
                     const std::vector<CameraStart>& starts, CalibrationUnknowns& x, Costs costs)
      : input_(input), options_(options), starts_(starts), x_(x), costs_(std::move(costs)), huber_(options.huber_scale) {}

  /// Builds the problem; per camera the frames used, dropped and the corners.
  void build(std::vector<CalibratedCamera>& cameras) {
    // The manifolds and the loss are members shared by many blocks: the problem must not delete them.
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_ = std::make_unique<ceres::Problem>(problem_options);
    add_imu();
    for (std::size_t c = 0; c < input_.cameras.size(); ++c) {
      cameras[c].frames_used = cameras[c].frames_outside = cameras[c].corners = 0;
      // Before the frames: whether it is constant decides their rows (residual_stream.hpp).
      Eigen::VectorXd& intrinsics = x_.intrinsics[c];
      problem_->AddParameterBlock(intrinsics.data(), static_cast<int>(intrinsics.size()));
      if (!options_.estimate_intrinsics) problem_->SetParameterBlockConstant(intrinsics.data());
      visit_camera_model(input_.cameras[c].intrinsics.kind, [&]<class Camera>() {
        if constexpr (Cameras::template contains<Camera>) add_camera<Camera>(int(c), cameras[c]);
        else throw InvalidArgument("camera-IMU calibration: this problem is not compiled for camera " + std::to_string(c) + "'s model");
      });
    }
    for (auto& R : x_.rotations) {
      if (problem_->HasParameterBlock(R.data())) problem_->SetManifold(R.data(), &so3_manifold_);
    }
    for (auto& X : x_.poses) {
      if (problem_->HasParameterBlock(X.data())) problem_->SetManifold(X.data(), &se3_manifold_);
    }
    problem_->SetManifold(x_.gravity.data(), &sphere_manifold_);
    x_.gyroscope_bias.set_constants(*problem_, true);
    x_.accelerometer_bias.set_constants(*problem_, true);
    x_.gyroscope_bias.add_random_walk_prior(*problem_, input_.imu_noise.gyroscope_random_walk);
    x_.accelerometer_bias.add_random_walk_prior(*problem_, input_.imu_noise.accelerometer_random_walk);
    for (std::size_t c = 0; c < input_.cameras.size(); ++c) {
      if (!problem_->HasParameterBlock(x_.camera_from_imu[c].data())) continue;
      problem_->SetManifold(x_.camera_from_imu[c].data(), &se3_manifold_);
      problem_->SetParameterLowerBound(&x_.delta_tau_s[c], 0, -options_.max_time_offset_s - x_.tau0_s[c]);
      problem_->SetParameterUpperBound(&x_.delta_tau_s[c], 0, options_.max_time_offset_s - x_.tau0_s[c]);
    }
  }

  ceres::Problem& problem() { return *problem_; }

  /// Whether some frame's t + τ_c left the segment it was placed on.
  bool frames_left_their_segments() const {
    bool left = false;
    for_each_frame([&](const auto& f) {
      left = left || !f.corners.front().location().contains(x_.delta_tau_s[f.camera]);
    });
    return left;
  }

  /// Reprojection RMS and outliers per camera; the IMU residuals against their noise model.
  void statistics(CameraImuCalibrationResult& result) const {
    std::vector<double> sum(input_.cameras.size(), 0.0);
    std::vector<std::size_t> components(input_.cameras.size(), 0);
    for (auto& camera : result.cameras) {
      camera.outliers = 0;
      camera.corner_errors.clear();
    }
    for_each_frame([&](const auto& f) {
      const auto trajectory = f.corners.front().trajectory_kinematics(f.blocks.data());  // the frame's time
      for (std::size_t n = 0; n < f.corners.size(); ++n) {
        const auto& corner = f.corners[n];
        Eigen::Vector2d r;
        if (!corner.residual(trajectory, f.blocks.data(), r.data())) continue;
        if (options_.keep_corner_errors) {
          result.cameras[f.camera].corner_errors.push_back(
              {f.frame->t_ns, f.frame->corners[n].corner_id, corner.measured(), r * options_.pixel_sigma_px});
        }
        sum[f.camera] += r.squaredNorm() * options_.pixel_sigma_px * options_.pixel_sigma_px;
        components[f.camera] += 2;
        if (r.cwiseAbs().maxCoeff() > kCornerOutlierSigmas) ++result.cameras[f.camera].outliers;
      }
    });
    for (std::size_t c = 0; c < sum.size(); ++c) {
      result.cameras[c].reprojection_rms_px = components[c] ? std::sqrt(sum[c] / double(components[c])) : 0.0;
    }
    const ImuWeights W = imu_weights(input_.imu_noise);
    result.imu_residual_rms = {imu_statistics(gyroscope_, "gyroscope", "rad/s", 1.0 / W.gyroscope(0, 0)),
                               imu_statistics(accelerometer_, "accelerometer", "m/s^2", 1.0 / W.accelerometer(0, 0))};
    const auto rms = [](const SensorResidualRms& s) { return std::sqrt(s.normalised_rms.squaredNorm() / 3.0); };
    result.gyroscope_normalised_rms = rms(result.imu_residual_rms[0]);
    result.accelerometer_normalised_rms = rms(result.imu_residual_rms[1]);
  }

 private:
  // The streams hold the samples in time order, so the statistics' lag-1 correlation sees them so.
  template <class Residual>
  static SensorResidualRms imu_statistics(const ResidualStream<Residual>& stream, std::string sensor, std::string unit,
                                          double sigma) {
    ResidualStatistics statistics;
    stream.for_each_residual([&](const Eigen::Vector3d& r) { statistics.add(r); });
    return statistics.result(std::move(sensor), std::move(unit), sigma);
  }

  void add_imu() {
    const ImuWeights W = imu_weights(input_.imu_noise);
    ImuCalibration calibration{.gravity = x_.gravity};
    gyroscope_ = {};
    accelerometer_ = {};
    for (const ImuSample& s : input_.imu) {
      if (!x_.grid.contains(s.t_ns)) continue;
      const SegmentLocation at = locate(x_.grid, s.t_ns);
      calibration.bias_location = x_.gyroscope_bias.location(s.t_ns);
      std::vector<double*> blocks;
      x_.append_trajectory(at.index, true, false, blocks);
      x_.gyroscope_bias.append(calibration.bias_location, blocks);
      gyroscope_.add(CalibrationGyroscope<Model>(at, s.gyro, W.gyroscope, calibration), blocks);
      blocks.clear();
      x_.append_trajectory(at.index, true, true, blocks);
      x_.accelerometer_bias.append(calibration.bias_location, blocks);
      blocks.push_back(x_.gravity.data());
      accelerometer_.add(CalibrationAccelerometer<Model>(at, s.accel, W.accelerometer, calibration), std::move(blocks));
    }
    gyroscope_.add_to(*problem_, costs_, nullptr);
    accelerometer_.add_to(*problem_, costs_, nullptr);
  }

  template <class Camera>
  void add_camera(int c, CalibratedCamera& out) {
    auto& frames = std::get<std::vector<FrameBlock<Model, Camera>>>(frames_);
    std::erase_if(frames, [c](const FrameBlock<Model, Camera>& f) { return f.camera == c; });
    CameraCalibration<Camera> fixed;
    fixed.camera_from_imu = SE3d::from_parameters(x_.camera_from_imu[c]);
    fixed.intrinsics = input_.cameras[c].intrinsics.template fixed_size_parameters<Camera>();
    const auto W = sqrt_information_from_sigma<2>(options_.pixel_sigma_px);
    const TimeNs tau0_ns = seconds_to_ns(x_.tau0_s[c]);
    for (const PosedFrame& posed : starts_[c].frames) {
      const TimeNs t = posed.frame->t_ns + tau0_ns;
      if (!x_.grid.contains(t)) {
        ++out.frames_outside;
        continue;
      }
      FrameBlock<Model, Camera> f{c, {}, {}};
      const SegmentLocation at = locate(x_.grid, t);
      for (const io::CornerPixel& corner : posed.frame->corners) {
        f.corners.emplace_back(at, input_.target.corner_position(corner.corner_id), corner.pixel, W, fixed);
      }
      f.frame = posed.frame;
      x_.append_trajectory(at.index, true, true, f.blocks);
      f.blocks.push_back(x_.camera_from_imu[c].data());
      f.blocks.push_back(x_.intrinsics[c].data());
      f.blocks.push_back(&x_.delta_tau_s[c]);
      costs_.add(*problem_, f.corners, f.blocks, options_.huber ? &huber_ : nullptr);
      ++out.frames_used;
      out.corners += f.corners.size();
      frames.push_back(std::move(f));
    }
  }

  template <class Visitor>
  void for_each_frame(Visitor&& visit) const {
    std::apply([&](const auto&... lists) { (..., [&] { for (const auto& f : lists) visit(f); }()); }, frames_);
  }

  template <class List>
  struct FrameListsOf;
  template <class... Models>
  struct FrameListsOf<CameraModelList<Models...>> {
    using type = std::tuple<std::vector<FrameBlock<Model, Models>>...>;
  };

  const CameraImuCalibrationInput& input_;
  const CameraImuCalibrationOptions& options_;
  const std::vector<CameraStart>& starts_;  // the posed frames per camera
  CalibrationUnknowns& x_;
  Costs costs_;
  ceres::HuberLoss huber_;
  LieGroupManifold<SO3d> so3_manifold_;
  LieGroupManifold<SE3d> se3_manifold_;
  ceres::SphereManifold<3> sphere_manifold_;
  std::unique_ptr<ceres::Problem> problem_;
  typename FrameListsOf<Cameras>::type frames_;
  ResidualStream<CalibrationGyroscope<Model>> gyroscope_;
  ResidualStream<CalibrationAccelerometer<Model>> accelerometer_;
};

/// The Levenberg–Marquardt options of the calibration's solves.
inline ceres::Solver::Options calibration_solver_options(const CameraImuCalibrationOptions& options) {
  FitOptions solve;
  solve.threads = options.threads;
  solve.max_iterations = options.max_iterations;
  solve.function_tolerance = options.function_tolerance;
  solve.gradient_tolerance = options.gradient_tolerance;
  solve.parameter_tolerance = options.parameter_tolerance;
  return solver_options(solve);
}

/// Steps 4 and 5 on the trajectory model: the solves (result: costs, iterations, termination,
/// the time split), the posterior σ and the residual statistics. start.x holds the solution.
template <class Model, class Costs, class Cameras = CameraModelTypes>
void solve_calibration(const CameraImuCalibrationInput& input, const CameraImuCalibrationOptions& options,
                       CalibrationStart& start, Costs costs, CameraImuCalibrationResult& result) {
  using Clock = std::chrono::steady_clock;
  const auto seconds_since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  ceres::Solver::Options solver = calibration_solver_options(options);
  std::unique_ptr<ProgressCallback> callback;
  if (options.progress) {
    callback = std::make_unique<ProgressCallback>(options.progress);
    solver.callbacks.push_back(callback.get());
  }

  CalibrationUnknowns& x = start.x;
  const Clock::time_point solve_start = Clock::now();
  CalibrationProblem<Model, Costs, Cameras> problem(input, options, start.cameras, x, std::move(costs));
  result.iterations = 0;
  result.jacobian_evaluation_time_s = result.residual_evaluation_time_s = result.linear_solver_time_s = 0.0;
  for (result.solves = 1;; ++result.solves) {
    problem.build(result.cameras);
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem.problem(), &summary);
    if (callback && callback->error) std::rethrow_exception(callback->error);
    if (result.solves == 1) result.initial_cost = summary.initial_cost;
    result.final_cost = summary.final_cost;
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    result.jacobian_evaluation_time_s += summary.jacobian_evaluation_time_in_seconds;
    result.residual_evaluation_time_s += summary.residual_evaluation_time_in_seconds;
    result.linear_solver_time_s += summary.linear_solver_time_in_seconds;
    result.termination = summary.message;
    result.converged = summary.termination_type == ceres::CONVERGENCE;
    if (result.solves >= kMaxCalibrationSolves || !problem.frames_left_their_segments()) break;
    // Frames placed on a segment their time no longer lies in: place them again at the new τ_c.
    for (std::size_t c = 0; c < x.tau0_s.size(); ++c) {
      x.tau0_s[c] += x.delta_tau_s[c];
      x.delta_tau_s[c] = 0.0;
    }
  }
  result.solve_time_s = seconds_since(solve_start);

  const Clock::time_point covariance_start = Clock::now();
  if (options.compute_covariance) posterior_sigmas(problem.problem(), x, result.cameras, options.covariance_algorithm);
  result.covariance_time_s = seconds_since(covariance_start);

  problem.statistics(result);
}

/// Steps 4 and 5 with JacobianMode::kAutodiff (frame_autodiff_blocks.hpp) on start.x's model:
/// compiled in camera_imu_calibration_autodiff.cpp, beside the analytic solve's unit.
void solve_calibration_by_autodiff(const CameraImuCalibrationInput& input, const CameraImuCalibrationOptions& options,
                                   CalibrationStart& start, CameraImuCalibrationResult& result);

}  // namespace liespline::fitting
