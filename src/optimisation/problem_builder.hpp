#pragma once
// Internal to liespline::fit: the one template of the fit layer. ProblemBuilder<Trajectory> turns
// the prepared measurements into Ceres residual blocks on a trajectory model
// (trajectory_models.hpp) and the IMU blocks (imu_blocks.hpp): poses, gyroscope, accelerometer,
// smoothness priors and the bias random walk, each sensor a ResidualStream (per segment or per
// measurement, residual_stream.hpp). Solving and reporting are fit_solver.cpp's.

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <ceres/ceres.h>

#include "fit_problem.hpp"
#include "imu_blocks.hpp"
#include "liespline/optimisation/fit_orders.hpp"
#include "liespline/optimisation/residuals/imu_residuals.hpp"
#include "liespline/optimisation/sqrt_information.hpp"
#include "liespline/spline/split_spline.hpp"
#include "liespline/spline/uniform_spline.hpp"
#include "residual_statistics.hpp"
#include "residual_stream.hpp"
#include "trajectory_models.hpp"

namespace liespline::fitting {

/// ImuBlocks' start values, from the pose-initialised trajectory (interpolated poses) over the IMU
/// samples inside the poses' time range, placed at t + τ₀.
template <int K>
ImuStartSums imu_start_sums(const PreparedFit& in, const ImuFitOptions& imu, TimeNs tau0_ns) {
  ImuStartSums sums;
  if (in.poses.empty()) return sums;
  const SplitSpline<K> initial = split_spline<K>(in.grid, in.initial_points);
  const Eigen::Vector3d b_a = imu.initial_accelerometer_bias.value_or(Eigen::Vector3d::Zero());
  for (const ImuSample& s : in.imu) {
    const TimeNs t = s.t_ns + tau0_ns;
    if (t < in.poses.front().t_ns || t > in.poses.back().t_ns) continue;
    const auto k = pose_kinematics<kAcceleration>(initial, t);
    sums.rate_offset += s.gyro - imu.imu_to_body.inverse().act(k.body_angular_velocity);
    sums.gravity += k.world_linear_acceleration - k.rotation.act(imu.imu_to_body.act(s.accel - b_a));
    ++sums.samples;
  }
  return sums;
}

/// The fitted spline as a description (group, order, knots, control points [q, t] or [q]).
inline io::SplineDescription spline_description(io::GroupKind group, const KnotGrid& grid,
                                                const std::vector<PoseSample>& points) {
  io::SplineDescription spline;
  spline.group = group;
  spline.order = grid.order;
  spline.t0_ns = grid.t0_ns;
  spline.dt_ns = grid.dt_ns;
  spline.source = "fit_trajectory";
  for (const PoseSample& p : points) {
    if (group == io::GroupKind::kSO3) {
      spline.control_points.push_back(p.rotation.parameters());
    } else {
      Eigen::Matrix<double, 7, 1> c;
      c << p.rotation.parameters(), p.position;
      spline.control_points.push_back(c);
    }
  }
  return spline;
}

template <template <int> class Trajectory, int K>
class ProblemBuilder final : public FitProblem {
  using Model = typename Trajectory<K>::PoseModel;
  // Every IMU residual takes all optional blocks (bias spline, gravity, R_BI, δτ); those that are
  // not estimated are held constant (ImuBlocks), so each sensor is one residual type.
  static constexpr ResidualOptions kGyroscopeOptions{
      .bias_order = kBiasSplineOrder, .estimate_imu_rotation = true, .estimate_time_offset = true};
  static constexpr ResidualOptions kAccelerometerOptions{.bias_order = kBiasSplineOrder, .estimate_gravity = true,
                                                         .estimate_imu_rotation = true, .estimate_time_offset = true};
  using Gyroscope = GyroscopeResidual<Model, kGyroscopeOptions>;
  using Accelerometer = AccelerometerResidual<Model, kAccelerometerOptions>;
  static constexpr bool kHasAccelerometer = Trajectory<K>::kHasPosition;  // f = Rᵀ(p̈ − g) needs p
  struct NoStream {};

 public:
  ProblemBuilder(const PreparedFit& in, const FitOptions& options)
      : in_(in), options_(options), trajectory_(in.initial_points) {
    if (options.imu) {
      imu_.emplace(*options.imu, in);
      imu_->initialise(imu_start_sums<K>(in, *options.imu, imu_->time_offset_ns()));
    }
    const PoseWeights weights{options.pose_noise.position_sigma_m, options.pose_noise.rotation_sigma_rad,
                              options.use_pose_position && Trajectory<K>::kHasPosition, options.use_pose_rotation};
    for (const PoseSample& pose : in.poses) trajectory_.add_pose(locate(in.grid, pose.t_ns), pose, weights);
    if (options.smoothness) {
      if (options.smoothness->derivative == kAcceleration) add_priors<kAcceleration>(*options.smoothness);
      else add_priors<kJerk>(*options.smoothness);
    }
    switch (options.loss) {
      case RobustLoss::kNone: break;
      case RobustLoss::kHuber: loss_ = std::make_unique<ceres::HuberLoss>(options.loss_scale); break;
      case RobustLoss::kCauchy: loss_ = std::make_unique<ceres::CauchyLoss>(options.loss_scale); break;
    }
  }

  std::unique_ptr<ceres::Problem> build() override {
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    auto problem = std::make_unique<ceres::Problem>(problem_options);
    if (imu_) add_imu_residuals();  // their segments depend on τ₀
    if (options_.jacobians == JacobianMode::kAnalytic) {
      add_residual_blocks(*problem, AnalyticBlocks{options_.residual_blocks});
    } else if constexpr (is_autodiff_fit_order(K)) {
      add_residual_blocks(*problem, AutodiffBlocks{});
    } else {
      throw InvalidArgument("internal: autodiff is not compiled for order " + std::to_string(K));
    }
    if (imu_) {
      imu_->add_random_walk_priors(*problem);
      imu_->set_manifolds_and_constants(*problem);
    }
    trajectory_.set_manifolds(*problem, manifolds_, in_.imu_only);  // imu_only: hold the orientation gauge
    return problem;
  }

  /// Whether δτ moved an IMU sample out of its segment by more than 1 % of a knot interval (past
  /// the interval's ends the end segment's continuation is the model). Up to there the segment's
  /// polynomial, continued past its knot, differs from the neighbouring segment by
  /// O(|Δu|^(K−1)) ≤ 1e-4 relative (segment_location.hpp), far below any noise, and the slack
  /// stops samples that sit on a knot from forcing a re-solve each time.
  bool time_offset_moved_samples() const override {
    if (!imu_ || !imu_->options().estimate_time_offset) return false;
    constexpr double kSlack = 0.01;
    const double delta_tau = imu_->delta_time_offset_s();
    const std::size_t last = in_.grid.num_segments() - 1;
    return std::any_of(imu_locations_.begin(), imu_locations_.end(), [&](const SegmentLocation& at) {
      const double u = at.u_at(delta_tau);
      return (u < -kSlack && at.index != 0) || (u > 1.0 + kSlack && at.index != last);
    });
  }

  void absorb_time_offset() override { imu_->absorb_time_offset(); }
  void hold_time_offset(bool hold) override {
    if (imu_) imu_->hold_time_offset(hold);
  }

  void finish(ceres::Problem& problem, FitOutcome& outcome) const override {
    FitResult& result = outcome.result;
    result.spline = spline_description(Trajectory<K>::kGroup, in_.grid, trajectory_.control_points());
    report_pose_rms(in_.poses, result.report.residual_rms);
    report_pose_rms(in_.held_out_poses, outcome.held_out);
    if (!imu_) return;
    report_imu_rms(gyroscope_, "gyroscope", "rad/s", options_.imu->noise.gyroscope_noise_density,
                   result.report.residual_rms);
    report_imu_rms(held_out_gyroscope_, "gyroscope", "rad/s", options_.imu->noise.gyroscope_noise_density,
                   outcome.held_out);
    if constexpr (kHasAccelerometer) {
      report_imu_rms(accelerometer_, "accelerometer", "m/s^2", options_.imu->noise.accelerometer_noise_density,
                     result.report.residual_rms);
      report_imu_rms(held_out_accelerometer_, "accelerometer", "m/s^2",
                     options_.imu->noise.accelerometer_noise_density, outcome.held_out);
    }
    imu_->report(problem, result);
  }

 private:
  template <class CostFunctions>
  void add_residual_blocks(ceres::Problem& problem, const CostFunctions& blocks) const {
    trajectory_.add_to(problem, blocks, loss_.get());
    gyroscope_.add_to(problem, blocks, loss_.get());
    if constexpr (kHasAccelerometer) accelerometer_.add_to(problem, blocks, loss_.get());
  }

  template <int D>
  void add_priors(const SmoothnessPrior& prior) {
    const double spacing_s = prior.rate_hz > 0.0 ? 1.0 / prior.rate_hz : 0.25 * ns_to_seconds(in_.grid.dt_ns);
    const double span_s = ns_to_seconds(in_.t_max_ns - in_.t_min_ns);
    const auto samples = std::max<long long>(1, static_cast<long long>(std::floor(span_s / spacing_s)));
    const PriorSigmas sigma{random_walk_derivative_sigma(prior.rotation_density, spacing_s),
                            random_walk_derivative_sigma(prior.position_density, spacing_s)};
    for (long long n = 0; n < samples; ++n) {
      const TimeNs t = in_.t_min_ns + seconds_to_ns((static_cast<double>(n) + 0.5) * spacing_s);
      trajectory_.template add_prior<D>(locate(in_.grid, std::min(t, in_.t_max_ns)), sigma);
    }
  }

  /// The IMU residuals at t + τ₀ (the held-out ones too: the report evaluates them, the problem
  /// does not see them).
  void add_imu_residuals() {
    gyroscope_ = {};
    accelerometer_ = {};
    imu_locations_.clear();
    add_imu_samples(in_.imu, gyroscope_, accelerometer_, &imu_locations_);
    held_out_gyroscope_ = {};
    held_out_accelerometer_ = {};
    add_imu_samples(in_.held_out_imu, held_out_gyroscope_, held_out_accelerometer_, nullptr);
  }

  template <class AccelerometerStream>
  void add_imu_samples(const std::vector<ImuSample>& samples, ResidualStream<Gyroscope>& gyroscope,
                       AccelerometerStream& accelerometer, std::vector<SegmentLocation>* locations) {
    const ImuFitOptions& imu = options_.imu.value();
    const ImuWeights W = imu_weights(imu.noise);
    const TimeNs tau0_ns = imu_->time_offset_ns();
    for (const ImuSample& s : samples) {
      const SegmentLocation at = locate_continued(in_.grid, s.t_ns + tau0_ns);
      if (locations) locations->push_back(at);
      ImuCalibration calibration;
      calibration.bias_location = imu_->bias_location(s.t_ns);
      if (imu.use_gyroscope) {
        std::vector<double*> blocks = trajectory_.blocks(at.index, GyroscopeSensor::needs);
        imu_->append_gyroscope_blocks(calibration.bias_location, blocks);
        gyroscope.add(Gyroscope(at, s.gyro, W.gyroscope, calibration), std::move(blocks));
      }
      if constexpr (kHasAccelerometer) {
        if (imu.use_accelerometer) {
          std::vector<double*> blocks = trajectory_.blocks(at.index, AccelerometerSensor::needs);
          imu_->append_accelerometer_blocks(calibration.bias_location, blocks);
          accelerometer.add(Accelerometer(at, s.accel, W.accelerometer, calibration), std::move(blocks));
        }
      }
    }
  }

  void report_pose_rms(const std::vector<PoseSample>& poses, std::vector<SensorResidualRms>& out) const {
    if (poses.empty()) return;
    const double sigma_p = options_.pose_noise.position_sigma_m, sigma_r = options_.pose_noise.rotation_sigma_rad;
    ResidualStatistics position, rotation;
    const auto spline = trajectory_.spline(in_.grid);
    for (const PoseSample& pose : poses) {
      const auto k = pose_kinematics<kValue>(spline, pose.t_ns);
      rotation.add((pose.rotation.inverse() * k.rotation).log() / sigma_r);
      position.add((k.position - pose.position) / sigma_p);
    }
    if (options_.use_pose_position && Trajectory<K>::kHasPosition) out.push_back(position.result("position", "m", sigma_p));
    if (options_.use_pose_rotation) out.push_back(rotation.result("rotation", "rad", sigma_r));
  }

  template <class Stream>
  void report_imu_rms(const Stream& stream, const char* sensor, const char* unit, double density,
                      std::vector<SensorResidualRms>& out) const {
    if (stream.empty()) return;
    ResidualStatistics statistics;
    stream.for_each_residual([&](const Eigen::Vector3d& r) { statistics.add(r); });  // r = e/σ (isotropic W)
    out.push_back(statistics.result(sensor, unit, discrete_sigma(density, options_.imu->noise.rate_hz)));
  }

  const PreparedFit& in_;
  const FitOptions& options_;
  Trajectory<K> trajectory_;
  std::optional<ImuBlocks> imu_;
  using AccelerometerStream = std::conditional_t<kHasAccelerometer, ResidualStream<Accelerometer>, NoStream>;
  ResidualStream<Gyroscope> gyroscope_, held_out_gyroscope_;
  [[no_unique_address]] AccelerometerStream accelerometer_, held_out_accelerometer_;
  std::vector<SegmentLocation> imu_locations_;
  std::unique_ptr<ceres::LossFunction> loss_;
  TrajectoryManifolds manifolds_;
};

template <template <int> class Trajectory, int K>
FitOutcome fit_model(const PreparedFit& prepared, const FitOptions& options) {
  ProblemBuilder<Trajectory, K> builder(prepared, options);
  return run_fit(builder, prepared, options);
}

}  // namespace liespline::fitting
