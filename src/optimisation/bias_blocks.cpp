#include "bias_blocks.hpp"

#include <cmath>
#include <utility>

#include "liespline/optimisation/residuals/random_walk_residual.hpp"
#include "liespline/optimisation/sqrt_information.hpp"
#include "liespline/spline/uniform_spline.hpp"

namespace liespline::fitting {

BiasBlocks::BiasBlocks(BiasModel model, TimeNs t_min_ns, TimeNs t_max_ns, TimeNs knot_spacing_ns,
                       const Eigen::Vector3d& initial)
    : t_min_ns_(t_min_ns), t_max_ns_(t_max_ns) {
  std::size_t points = kBiasSplineOrder;
  if (model == BiasModel::kRandomWalkSpline) {
    grid_ = KnotGrid::covering(t_min_ns_, t_max_ns_, knot_spacing_ns, kBiasSplineOrder);
    points = grid_->num_control_points;
  }
  points_.assign(points, initial);
}

void BiasBlocks::set(const Eigen::Vector3d& bias) {
  for (auto& b : points_) b = bias;
}

SegmentLocation BiasBlocks::location(TimeNs t) const {
  return grid_ ? locate(*grid_, t) : SegmentLocation{0, 0.0, 1.0};
}

void BiasBlocks::append(const SegmentLocation& at, std::vector<double*>& blocks) {
  for (int b = 0; b < kBiasSplineOrder; ++b) blocks.push_back(points_[at.index + b].data());
}

void BiasBlocks::add_random_walk_prior(ceres::Problem& problem, double random_walk) {
  if (!grid_) return;
  const auto W = sqrt_information_from_sigma<3>(random_walk_sigma(random_walk, ns_to_seconds(grid_->dt_ns)));
  for (std::size_t m = 0; m + 1 < points_.size(); ++m) {
    problem.AddResidualBlock(make_analytic_cost_function(RandomWalkResidual<3>(W)).release(), nullptr,
                             points_[m].data(), points_[m + 1].data());
  }
}

void BiasBlocks::set_constants(ceres::Problem& problem, bool estimated) {
  for (std::size_t m = 0; m < points_.size(); ++m) {
    const bool dummy = !grid_ && m > 0;  // constant bias: only the first block is read
    if ((dummy || !estimated) && problem.HasParameterBlock(points_[m].data())) {
      problem.SetParameterBlockConstant(points_[m].data());
    }
  }
}

std::vector<double*> BiasBlocks::estimated_blocks() {
  std::vector<double*> blocks;
  for (std::size_t m = 0; m < (grid_ ? points_.size() : 1); ++m) blocks.push_back(points_[m].data());
  return blocks;
}

Eigen::Vector3d BiasBlocks::result(std::optional<io::SplineDescription>& spline) const {
  if (!grid_) return points_.front();
  io::SplineDescription d;
  d.group = io::GroupKind::kRn;
  d.dim = 3;
  d.order = kBiasSplineOrder;
  d.t0_ns = grid_->t0_ns;
  d.dt_ns = grid_->dt_ns;
  d.source = "liespline (bias)";
  std::vector<R3d> points;
  for (const auto& b : points_) {
    d.control_points.push_back(b);
    points.emplace_back(b);
  }
  spline = std::move(d);
  const UniformSpline<R3d, kBiasSplineOrder> bias_spline(grid_->t0_ns, grid_->dt_ns, points);
  const std::size_t samples = 8 * bias_spline.num_segments();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const double step = static_cast<double>(t_max_ns_ - t_min_ns_) / static_cast<double>(samples);
  for (std::size_t n = 0; n < samples; ++n) {
    sum += bias_spline.value(t_min_ns_ + static_cast<TimeNs>(std::llround((static_cast<double>(n) + 0.5) * step)))
               .vector();
  }
  return sum / static_cast<double>(samples);
}

}  // namespace liespline::fitting
