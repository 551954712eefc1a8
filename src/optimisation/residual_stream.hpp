#pragma once
// Internal to liespline::fit: the residuals of one sensor stream (one residual type, e.g. the
// gyroscope) and how they become Ceres residual blocks:
//
//   AnalyticBlocks, per segment      one SegmentBatchCostFunction per run of consecutive residuals
//                                    on the same parameter blocks (all samples of the stream in one
//                                    knot interval and bias segment), the robust loss inside it; the
//                                    corners of one camera frame as a CornerFrameCostFunction
//   AnalyticBlocks, per measurement  one AnalyticCostFunction per residual, the loss through Ceres
//   AutodiffBlocks                   one DynamicAutoDiffCostFunction per residual, the loss through Ceres
//
// The stream keeps its residuals (the cost functions hold copies), so that the report can
// evaluate the unweighted errors without the loss, whatever the blocks.

#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "liespline/optimisation/fitting/dynamic_autodiff.hpp"
#include "liespline/optimisation/residuals/corner_frame.hpp"
#include "liespline/optimisation/residuals/cost_functions.hpp"
#include "liespline/optimisation/residuals/segment_batch.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"

namespace liespline::fitting {

/// Analytic Jacobians: one block per run of residuals on the same blocks (per segment), the loss
/// inside it per residual; or one block per residual, the loss through Ceres.
struct AnalyticBlocks {
  ResidualBlocks grouping = ResidualBlocks::kPerSegment;

  template <class Residual>
  void add(ceres::Problem& problem, const std::vector<Residual>& residuals, const std::vector<double*>& blocks,
           ceres::LossFunction* loss) const {
    if (grouping == ResidualBlocks::kPerSegment) {
      if constexpr (CompressibleCornerResidual<Residual>) {
        // Rows for the intrinsics only where they are estimated: a block the problem holds
        // constant (before the frames are added) keeps the frame at 7 rows.
        bool with_intrinsics = false;
        if constexpr (Residual::kFrameIntrinsics > 0) {
          double* intrinsics = blocks[Residual::kIntrinsicsBlock];
          with_intrinsics = !(problem.HasParameterBlock(intrinsics) && problem.IsParameterBlockConstant(intrinsics));
        }
        problem.AddResidualBlock(new CornerFrameCostFunction<Residual>(residuals, loss, with_intrinsics), nullptr, blocks);
      } else {
        problem.AddResidualBlock(new SegmentBatchCostFunction<Residual>(residuals, loss), nullptr, blocks);
      }
      return;
    }
    for (const Residual& r : residuals) problem.AddResidualBlock(make_analytic_cost_function(r).release(), loss, blocks);
  }
};

/// ceres::Jet through the residuals' templated operator(), one block per residual: the check of
/// the analytic Jacobians (JacobianMode::kAutodiff).
struct AutodiffBlocks {
  template <class Residual>
  void add(ceres::Problem& problem, const std::vector<Residual>& residuals, const std::vector<double*>& blocks,
           ceres::LossFunction* loss) const {
    for (const Residual& r : residuals)
      problem.AddResidualBlock(make_dynamic_autodiff_cost_function(r).release(), loss, blocks);
  }
};

template <SegmentResidual Residual>
class ResidualStream {
  static constexpr int kRows = Residual::kResiduals;

 public:
  /// A residual on `blocks`; consecutive residuals on the same blocks share a segment block.
  void add(Residual residual, std::vector<double*> blocks) {
    if (runs_.empty() || runs_.back().blocks != blocks) runs_.push_back({std::move(blocks), {}});
    runs_.back().residuals.push_back(std::move(residual));
    ++size_;
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  /// Adds the stream's residual blocks through `blocks` (AnalyticBlocks or AutodiffBlocks);
  /// `loss` (not owned, may be null) acts per residual.
  template <class CostFunctions>
  void add_to(ceres::Problem& problem, const CostFunctions& blocks, ceres::LossFunction* loss) const {
    for (const Run& run : runs_) blocks.add(problem, run.residuals, run.blocks, loss);
  }

  /// Calls visit(r) for each residual r (Eigen vector, weighted, without the loss) at the current
  /// parameters, in the order they were added.
  template <class Visit>
  void for_each_residual(Visit&& visit) const {
    Eigen::Matrix<double, kRows, 1> r;
    for (const Run& run : runs_) {
      for (const Residual& residual : run.residuals) {
        residual(run.blocks.data(), r.data());
        visit(std::as_const(r));
      }
    }
  }

 private:
  struct Run {
    std::vector<double*> blocks;
    std::vector<Residual> residuals;
  };
  std::vector<Run> runs_;
  std::size_t size_ = 0;
};

}  // namespace liespline::fitting
