#include "imu_blocks.hpp"

#include <ceres/covariance.h>

#include <cmath>
#include <utility>

#include "liespline/optimisation/residuals/random_walk_residual.hpp"
#include "liespline/optimisation/sqrt_information.hpp"
#include "liespline/spline/uniform_spline.hpp"

namespace liespline::fitting {

ImuBlocks::ImuBlocks(const ImuFitOptions& imu, const PreparedFit& prepared)
    : imu_(imu),
      t_min_ns_(prepared.t_min_ns),
      t_max_ns_(prepared.t_max_ns),
      gravity_(imu.gravity),
      imu_rotation_(imu.imu_to_body.parameters()),
      tau0_s_(imu.initial_time_offset_s) {
  std::size_t bias_points = kBiasSplineOrder;
  if (imu.bias_model == BiasModel::kRandomWalkSpline) {
    bias_grid_ = KnotGrid::covering(t_min_ns_, t_max_ns_, imu.bias_knot_spacing_ns, kBiasSplineOrder);
    bias_points = bias_grid_->num_control_points;
  }
  gyroscope_bias_.assign(bias_points, imu.initial_gyroscope_bias.value_or(Eigen::Vector3d::Zero()));
  accelerometer_bias_.assign(bias_points, imu.initial_accelerometer_bias.value_or(Eigen::Vector3d::Zero()));
}

void ImuBlocks::initialise(const ImuStartSums& sums) {
  if (sums.samples == 0) return;
  const auto n = static_cast<double>(sums.samples);
  if (imu_.estimate_gyroscope_bias && !imu_.initial_gyroscope_bias) {
    for (auto& b : gyroscope_bias_) b = sums.rate_offset / n;
  }
  if (imu_.estimate_gravity && imu_.use_accelerometer && sums.gravity.norm() > 1e-9 * n) {
    gravity_ = sums.gravity.normalized() * imu_.gravity.norm();
  }
}

void ImuBlocks::absorb_time_offset() {
  tau0_s_ += delta_tau_s_;
  delta_tau_s_ = 0.0;
}

SegmentLocation ImuBlocks::bias_location(TimeNs t) const {
  return bias_grid_ ? locate(*bias_grid_, t) : SegmentLocation{0, 0.0, 1.0};
}

void ImuBlocks::append_gyroscope_blocks(std::size_t bias_first, std::vector<double*>& blocks) {
  for (int b = 0; b < kBiasSplineOrder; ++b) blocks.push_back(gyroscope_bias_[bias_first + b].data());
  blocks.push_back(imu_rotation_.data());
  blocks.push_back(&delta_tau_s_);
}

void ImuBlocks::append_accelerometer_blocks(std::size_t bias_first, std::vector<double*>& blocks) {
  for (int b = 0; b < kBiasSplineOrder; ++b) blocks.push_back(accelerometer_bias_[bias_first + b].data());
  blocks.push_back(gravity_.data());
  blocks.push_back(imu_rotation_.data());
  blocks.push_back(&delta_tau_s_);
}

void ImuBlocks::add_random_walk_priors(ceres::Problem& problem) {
  if (!bias_grid_) return;
  const double dt_b = ns_to_seconds(imu_.bias_knot_spacing_ns);
  const auto add = [&](std::vector<Eigen::Vector3d>& bias, double random_walk, bool used) {
    if (!used) return;
    const auto W = sqrt_information_from_sigma<3>(random_walk_sigma(random_walk, dt_b));
    for (std::size_t m = 0; m + 1 < bias.size(); ++m) {
      problem.AddResidualBlock(make_analytic_cost_function(RandomWalkResidual<3>(W)).release(), nullptr,
                               bias[m].data(), bias[m + 1].data());
    }
  };
  add(gyroscope_bias_, imu_.noise.gyroscope_random_walk, imu_.use_gyroscope && imu_.estimate_gyroscope_bias);
  add(accelerometer_bias_, imu_.noise.accelerometer_random_walk,
      imu_.use_accelerometer && imu_.estimate_accelerometer_bias);
}

void ImuBlocks::set_manifolds_and_constants(ceres::Problem& problem) {
  const auto constant = [&](double* block, bool is_constant) {
    if (is_constant && problem.HasParameterBlock(block)) problem.SetParameterBlockConstant(block);
  };
  for (std::size_t m = 0; m < gyroscope_bias_.size(); ++m) {
    const bool dummy = !bias_grid_ && m > 0;  // constant bias: only the first block is used
    constant(gyroscope_bias_[m].data(), dummy || !imu_.estimate_gyroscope_bias);
    constant(accelerometer_bias_[m].data(), dummy || !imu_.estimate_accelerometer_bias);
  }
  if (problem.HasParameterBlock(gravity_.data())) problem.SetManifold(gravity_.data(), &sphere_manifold_);
  constant(gravity_.data(), !imu_.estimate_gravity);
  if (problem.HasParameterBlock(imu_rotation_.data())) problem.SetManifold(imu_rotation_.data(), &so3_manifold_);
  constant(imu_rotation_.data(), !imu_.estimate_imu_rotation);
  if (!problem.HasParameterBlock(&delta_tau_s_)) return;
  if (imu_.estimate_time_offset && !hold_time_offset_) {
    problem.SetParameterLowerBound(&delta_tau_s_, 0, -imu_.max_time_offset_s - tau0_s_);
    problem.SetParameterUpperBound(&delta_tau_s_, 0, imu_.max_time_offset_s - tau0_s_);
  } else {
    problem.SetParameterBlockConstant(&delta_tau_s_);
  }
}

/// The constant bias, or the bias spline (and its time average, sampled eight times per knot
/// interval).
Eigen::Vector3d ImuBlocks::bias_result(const std::vector<Eigen::Vector3d>& bias,
                                       std::optional<io::SplineDescription>& spline) const {
  if (!bias_grid_) return bias.front();
  io::SplineDescription d;
  d.group = io::GroupKind::kRn;
  d.dim = 3;
  d.order = kBiasSplineOrder;
  d.t0_ns = bias_grid_->t0_ns;
  d.dt_ns = bias_grid_->dt_ns;
  d.source = "fit_trajectory (bias)";
  std::vector<R3d> points;
  for (const auto& b : bias) {
    d.control_points.push_back(b);
    points.emplace_back(b);
  }
  spline = std::move(d);
  const UniformSpline<R3d, kBiasSplineOrder> bias_spline(bias_grid_->t0_ns, bias_grid_->dt_ns, points);
  const std::size_t samples = 8 * bias_spline.num_segments();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const double step = static_cast<double>(t_max_ns_ - t_min_ns_) / static_cast<double>(samples);
  for (std::size_t n = 0; n < samples; ++n) {
    sum += bias_spline.value(t_min_ns_ + static_cast<TimeNs>(std::llround((static_cast<double>(n) + 0.5) * step)))
               .vector();
  }
  return sum / static_cast<double>(samples);
}

/// σ of τ: the δτ entry of the covariance (JᵀJ)⁻¹ of the whitened residuals at the solution.
/// Robust losses are applied (Ceres' default), so that rejected outliers do not shrink it.
std::optional<double> ImuBlocks::time_offset_sigma(ceres::Problem& problem) const {
  if (!imu_.estimate_time_offset || hold_time_offset_ || !problem.HasParameterBlock(&delta_tau_s_)) return std::nullopt;
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(options);
  const std::vector<std::pair<const double*, const double*>> blocks{{&delta_tau_s_, &delta_tau_s_}};
  double variance = 0.0;
  if (!covariance.Compute(blocks, &problem) || !covariance.GetCovarianceBlock(&delta_tau_s_, &delta_tau_s_, &variance) ||
      !std::isfinite(variance) || variance < 0.0) {
    return std::nullopt;  // rank-deficient: τ is not observable from these data
  }
  return std::sqrt(variance);
}

void ImuBlocks::report(ceres::Problem& problem, FitResult& result) const {
  FitReport& report = result.report;
  report.imu_time_offset_sigma_s = time_offset_sigma(problem);
  if (imu_.use_gyroscope) report.gyroscope_bias = bias_result(gyroscope_bias_, result.gyroscope_bias_spline);
  if (imu_.use_accelerometer) {
    report.accelerometer_bias = bias_result(accelerometer_bias_, result.accelerometer_bias_spline);
    report.gravity = gravity_;
  }
  report.imu_time_offset_s = time_offset_s();
  report.imu_to_body = SO3d::from_parameters_projected(imu_rotation_);
}

}  // namespace liespline::fitting
