#include "imu_blocks.hpp"

#include <ceres/covariance.h>

#include <cmath>
#include <utility>

namespace liespline::fitting {

ImuBlocks::ImuBlocks(const ImuFitOptions& imu, const PreparedFit& prepared)
    : imu_(imu),
      gyroscope_bias_(imu.bias_model, prepared.t_min_ns, prepared.t_max_ns, imu.bias_knot_spacing_ns,
                      imu.initial_gyroscope_bias.value_or(Eigen::Vector3d::Zero())),
      accelerometer_bias_(imu.bias_model, prepared.t_min_ns, prepared.t_max_ns, imu.bias_knot_spacing_ns,
                          imu.initial_accelerometer_bias.value_or(Eigen::Vector3d::Zero())),
      gravity_(imu.gravity),
      imu_rotation_(imu.imu_to_body.parameters()),
      tau0_s_(imu.initial_time_offset_s) {}

void ImuBlocks::initialise(const ImuStartSums& sums) {
  if (sums.samples == 0) return;
  const auto n = static_cast<double>(sums.samples);
  if (imu_.estimate_gyroscope_bias && !imu_.initial_gyroscope_bias) {
    gyroscope_bias_.set(sums.rate_offset / n);
  }
  if (imu_.estimate_gravity && imu_.use_accelerometer && sums.gravity.norm() > 1e-9 * n) {
    gravity_ = sums.gravity.normalized() * imu_.gravity.norm();
  }
}

void ImuBlocks::absorb_time_offset() {
  tau0_s_ += delta_tau_s_;
  delta_tau_s_ = 0.0;
}

SegmentLocation ImuBlocks::bias_location(TimeNs t) const { return gyroscope_bias_.location(t); }

void ImuBlocks::append_gyroscope_blocks(const SegmentLocation& bias_at, std::vector<double*>& blocks) {
  gyroscope_bias_.append(bias_at, blocks);
  blocks.push_back(imu_rotation_.data());
  blocks.push_back(&delta_tau_s_);
}

void ImuBlocks::append_accelerometer_blocks(const SegmentLocation& bias_at, std::vector<double*>& blocks) {
  accelerometer_bias_.append(bias_at, blocks);
  blocks.push_back(gravity_.data());
  blocks.push_back(imu_rotation_.data());
  blocks.push_back(&delta_tau_s_);
}

void ImuBlocks::add_random_walk_priors(ceres::Problem& problem) {
  if (imu_.use_gyroscope && imu_.estimate_gyroscope_bias) {
    gyroscope_bias_.add_random_walk_prior(problem, imu_.noise.gyroscope_random_walk);
  }
  if (imu_.use_accelerometer && imu_.estimate_accelerometer_bias) {
    accelerometer_bias_.add_random_walk_prior(problem, imu_.noise.accelerometer_random_walk);
  }
}

void ImuBlocks::set_manifolds_and_constants(ceres::Problem& problem) {
  const auto constant = [&](double* block, bool is_constant) {
    if (is_constant && problem.HasParameterBlock(block)) problem.SetParameterBlockConstant(block);
  };
  gyroscope_bias_.set_constants(problem, imu_.estimate_gyroscope_bias);
  accelerometer_bias_.set_constants(problem, imu_.estimate_accelerometer_bias);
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
  if (imu_.use_gyroscope) report.gyroscope_bias = gyroscope_bias_.result(result.gyroscope_bias_spline);
  if (imu_.use_accelerometer) {
    report.accelerometer_bias = accelerometer_bias_.result(result.accelerometer_bias_spline);
    report.gravity = gravity_;
  }
  report.imu_time_offset_s = time_offset_s();
  report.imu_to_body = SO3d::from_parameters_projected(imu_rotation_);
}

}  // namespace liespline::fitting
