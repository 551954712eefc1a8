#pragma once
// Internal to liespline::fit: the calibration's residuals differentiated by ceres::Jet, with the
// blocks the paper's Ceres variants have (CameraImuCalibrationOptions::jacobians =
// JacobianMode::kAutodiff, and the Table 3 benchmark's autodiff configurations):
//
//   a camera frame   one ceres::DynamicAutoDiffCostFunction over all its corners (FrameFunctor:
//                    the trajectory evaluated once at the frame's time, every derivative in one
//                    pass), the Huber loss applied inside per corner as Ceres would apply it
//   an IMU sample    one fixed-size ceres::AutoDiffCostFunction, the loss (none) through Ceres
//
// Unlike residual_stream.hpp's AutodiffBlocks (one dynamic block per residual, the fitter's check),
// a frame here is one block like the analytic CornerFrameCostFunction, so that the two solves
// differ in how the Jacobians are computed and in nothing else.

#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "liespline/core/errors.hpp"
#include "liespline/optimisation/residuals/cost_functions.hpp"
#include "liespline/optimisation/residuals/segment_batch.hpp"

namespace liespline::fitting {

/// The value of a scalar or of a ceres::Jet's real part.
template <class T>
double real_part(const T& x) {
  if constexpr (std::is_same_v<T, double>) return x;
  else return x.a;
}

/// The corners of one frame as one functor for ceres::DynamicAutoDiffCostFunction: the
/// trajectory evaluated once (the corners share the frame's time), then every corner. With a
/// Huber loss the rows are those of Ceres' loss on each corner, as CornerFrameCostFunction gives
/// them, so that both take the same Levenberg–Marquardt steps: Ceres' corrector for Huber (ρ″ ≤ 0
/// beyond the threshold) scales a corner's residual and Jacobian by √ρ′(s), s = ‖r‖², a factor
/// that is not differentiated (here: a constant taken from the real part), and counts the cost
/// ½ρ(s), not ½ρ′(s)·s; one more row per frame, constant, √Σ(ρ(s) − ρ′(s)·s), makes up the
/// difference. (Differentiating √(ρ(s)/s)·r instead would give the same cost and gradient but
/// another Gauss–Newton matrix, and so other steps.)
template <class Residual>
struct FrameFunctor {
  std::vector<Residual> corners;
  double huber_scale;  // Ceres' HuberLoss(a): ρ(s) = s for s ≤ a², 2a√s − a² beyond; 0: no loss

  /// Rows: two per corner, and the cost row with a loss.
  int rows() const { return static_cast<int>(2 * corners.size()) + (huber_scale > 0.0 ? 1 : 0); }

  template <class T>
  bool operator()(const T* const* p, T* r) const {
    using std::sqrt;
    const auto trajectory = corners.front().trajectory_kinematics(p);
    const double a = huber_scale, b = a * a;
    double missing_cost = 0.0;  // Σ ρ(s) − ρ′(s)·s over the corners beyond the threshold
    for (std::size_t n = 0; n < corners.size(); ++n) {
      T* rn = r + 2 * n;
      if (!corners[n].residual(trajectory, p, rn)) return false;
      const double s = real_part(rn[0]) * real_part(rn[0]) + real_part(rn[1]) * real_part(rn[1]);
      if (a > 0.0 && s > b) {
        const double root_s = std::sqrt(s), rho1 = a / root_s;  // ρ′(s)
        rn[0] *= T(std::sqrt(rho1));
        rn[1] *= T(std::sqrt(rho1));
        missing_cost += (2.0 * a * root_s - b) - rho1 * s;  // = a√s − a² ≥ 0
      }
    }
    if (a > 0.0) r[2 * corners.size()] = T(std::sqrt(std::max(missing_cost, 0.0)));
    return true;
  }
};

/// The Costs of CalibrationProblem (camera_imu_problem.hpp) by ceres::Jet: one block per camera
/// frame (FrameFunctor) and one per IMU sample. `loss` must be null or the problem's
/// HuberLoss(huber_scale): a frame's loss is applied inside its functor, where Ceres cannot see it.
struct FrameAutodiffBlocks {
  double huber_scale;

  template <class Residual>
  void add(ceres::Problem& problem, const std::vector<Residual>& residuals, const std::vector<double*>& blocks,
           ceres::LossFunction* loss) const {
    if constexpr (SharedTrajectoryResidual<Residual>) {
      for (const Residual& r : residuals) {
        if (r.location().u != residuals.front().location().u) throw InvalidArgument("a frame's corners at different times");
      }
      constexpr int kStride = [] {
        int sum = 0;
        for (int size : Residual::Layout::ambient_sizes) sum += size;
        return sum;
      }();
      using Functor = FrameFunctor<Residual>;
      auto* functor = new Functor{residuals, loss != nullptr ? huber_scale : 0.0};
      auto* cost = new ceres::DynamicAutoDiffCostFunction<Functor, kStride>(functor);
      for (int size : Residual::Layout::ambient_sizes) cost->AddParameterBlock(size);
      cost->SetNumResiduals(functor->rows());
      problem.AddResidualBlock(cost, nullptr, blocks);
    } else {
      for (const Residual& r : residuals) problem.AddResidualBlock(make_autodiff_cost_function(r).release(), loss, blocks);
    }
  }
};

}  // namespace liespline::fitting
