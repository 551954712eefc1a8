#pragma once
// Internal to liespline::fit: per-axis statistics of one sensor's normalised residuals z = e/σ,
// taken in time order, for the report's SensorResidualRms (and so for noise_model_warnings).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "liespline/optimisation/trajectory_fitter.hpp"

namespace liespline::fitting {

class ResidualStatistics {
 public:
  /// The next residual of the sensor (in time order), divided by its σ.
  void add(const Eigen::Vector3d& z) {
    sum_of_squares_ += z.cwiseAbs2();
    if (count_ > 0) sum_of_lag1_products_ += z.cwiseProduct(previous_);
    if ((z.array().abs() > kOutlierSigmas).any()) ++outliers_;
    for (int a = 0; a < 3; ++a) magnitudes_[a].push_back(std::abs(z[a]));
    previous_ = z;
    ++count_;
  }

  std::size_t count() const { return count_; }

  /// The report entry; sigma is the noise model's σ of one measurement [unit] (isotropic).
  SensorResidualRms result(std::string sensor, std::string unit, double sigma) const {
    SensorResidualRms s;
    s.sensor = std::move(sensor);
    s.unit = std::move(unit);
    s.count = count_;
    if (count_ == 0) return s;
    s.sigma = Eigen::Vector3d::Constant(sigma);
    s.normalised_rms = (sum_of_squares_ / static_cast<double>(count_)).cwiseSqrt();
    s.rms = sigma * s.normalised_rms;
    // Σ z_i z_(i-1) / Σ z_i², not mean-centred: a constant offset is a systematic error too.
    for (int a = 0; a < 3; ++a) {
      s.lag1_correlation[a] = sum_of_squares_[a] > 0.0 ? sum_of_lag1_products_[a] / sum_of_squares_[a] : 0.0;
    }
    s.outlier_fraction = static_cast<double>(outliers_) / static_cast<double>(count_);
    for (int a = 0; a < 3; ++a) {
      std::vector<double> m = magnitudes_[a];
      const auto middle = m.begin() + static_cast<std::ptrdiff_t>(m.size() / 2);
      std::nth_element(m.begin(), middle, m.end());
      s.normalised_robust_scale[a] = 1.482602218505602 * *middle;  // 1 / Φ⁻¹(3/4)
    }
    return s;
  }

 private:
  Eigen::Vector3d sum_of_squares_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_of_lag1_products_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_ = Eigen::Vector3d::Zero();
  std::size_t count_ = 0;
  std::size_t outliers_ = 0;
  std::array<std::vector<double>, 3> magnitudes_;  // |z| per axis, for the median
};

}  // namespace liespline::fitting
