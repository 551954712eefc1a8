#pragma once
// One Ceres residual block for many measurements that share their parameter blocks — all samples
// of one sensor inside one knot interval (same K control points, same bias and calibration
// blocks):
//
//   std::vector<GyroscopeResidual<SplitPoseModel<4>>> samples = ...;   // same segment
//   problem.AddResidualBlock(new SegmentBatchCostFunction(std::move(samples), &huber), nullptr, blocks);
//
// Per Evaluate the u-independent work is done once — the control points are read, the increments
// d_j = Log(X_{j−1}⁻¹X_j) and their J_r⁻¹ are formed (R::prepare_segment), and each block's
// minus Jacobian (cost_functions.hpp) is formed — and per sample only the u-dependent part runs
// (R::evaluate_with_jacobians from the prepared segment); consecutive samples at the same u (the
// corners of one image: SharedTrajectoryResidual) share the trajectory and its Jacobians as well,
// evaluated once for all of them. The Jacobians are written as dense rows
// straight into Ceres' buffers. A 200 Hz IMU on 50 ms knots puts ~10 samples in a block, so
// Ceres also handles ~10× fewer residual blocks (its per-block bookkeeping and JᵀJ scatter).
//
// Robust loss per sample. Ceres applies a loss function to a whole residual block, which would
// turn a per-measurement loss into a per-segment one. The block therefore takes the loss ρ itself
// and returns, for each sample's residual r (s = ‖r‖²),
//   r̂ = g(s)·r,   g(s) = √(ρ(s)/s),   ∂r̂ = (g·𝟙 + 2g′(s)·r rᵀ)·∂r,   g′ = (ρ′s − ρ)/(2s²g),
// so that ½‖r̂‖² = ½ρ(s) and ∂r̂ᵀr̂ = ρ′(s)·∂rᵀr: cost and gradient are exactly those of the
// per-measurement problem with the loss on every block, and so is its minimum. (The Gauss–Newton
// Hessian approximation differs from the one ceres::Corrector forms, so iterates may differ
// within the solver's tolerance.) Register the block without a Ceres loss.
//
// A residual definition R (cost_functions.hpp) is batchable when it also provides
//   using Segment = ...;                                             // the u-independent part
//   static Segment prepare_segment(const double* const* parameters);
//   bool evaluate_with_jacobians(const Segment&, const double* const* parameters, double* residual,
//                                TangentJacobian<R>& jacobian) const;

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>

#include "liespline/core/errors.hpp"
#include "liespline/optimisation/residuals/cost_functions.hpp"

namespace liespline {

template <class R>
concept SegmentResidual =
    ResidualDefinition<R> && requires(const R& r, const typename R::Segment& segment, const double* const* p,
                                      double* out, TangentJacobian<R>& J) {
      { R::prepare_segment(p) } -> std::same_as<typename R::Segment>;
      { r.evaluate_with_jacobians(segment, p, out, J) } -> std::same_as<bool>;
    };

/// A batchable residual whose trajectory part (the spline and its Jacobians at the residual's u)
/// can be evaluated once for consecutive samples at the same u: the corners of one image.
template <class R>
concept SharedTrajectoryResidual =
    SegmentResidual<R> && requires(const R& r, const typename R::Segment& segment,
                                   const typename R::TrajectoryEvaluation& trajectory, const double* const* p,
                                   double* out, TangentJacobian<R>& J) {
      { r.trajectory_u(p) } -> std::same_as<double>;
      { r.evaluate_trajectory(segment, p) } -> std::same_as<typename R::TrajectoryEvaluation>;
      { r.evaluate_with_jacobians(trajectory, p, out, J) } -> std::same_as<bool>;
      { r.residual(r.trajectory_kinematics(p), p, out) } -> std::same_as<bool>;
    };

/// The per-sample factor g(s) = √(ρ(s)/s) of a robust loss and its derivative g′(s) (see above),
/// for a squared whitened residual norm s ≥ 0.
struct RobustScale {
  double g = 1.0;
  double dg_ds = 0.0;
};

inline RobustScale robust_scale(const ceres::LossFunction& loss, double s) {
  double rho[3];
  loss.Evaluate(s, rho);
  // ρ(s) carries a round-off of ~ε absolute (Cauchy's log(1 + s) is 0 for s < 1e-16), so ρ/s is
  // inaccurate for small s. There, from ρ(0) = 0: ρ(s) = ρ′(s)·s − ½ρ″(s)·s² + O(s³), so
  //   g² = ρ′ − ½ρ″s,   g′ = ρ″/(4g),
  // which keeps the gradient factor g² + 2gg′s = ρ′ exact and ½g²s = ½ρ to O(s³).
  constexpr double kSeriesBelow = 1e-5;
  if (s < kSeriesBelow) {
    const double g = std::sqrt(std::max(rho[1] - 0.5 * rho[2] * s, 0.0));
    return {g, g > 0.0 ? rho[2] / (4.0 * g) : 0.0};
  }
  const double g = std::sqrt(rho[0] / s);
  return {g, g > 0.0 ? (rho[1] * s - rho[0]) / (2.0 * s * s * g) : 0.0};
}

namespace detail {

template <class Layout>
struct MinusJacobians;
template <class... Blocks>
struct MinusJacobians<BlockLayout<Blocks...>> {
  using type = std::tuple<typename Blocks::MinusJacobian...>;
};

// The trajectory with its Jacobians (Evaluation) and without (Value) of a SharedTrajectoryResidual;
// placeholders for other residuals.
template <class R>
struct SharedTrajectoryTypes {
  using Evaluation = int;
  using Value = int;
};
template <SharedTrajectoryResidual R>
struct SharedTrajectoryTypes<R> {
  using Evaluation = typename R::TrajectoryEvaluation;
  using Value = decltype(std::declval<const R&>().trajectory_kinematics(std::declval<const double* const*>()));
};

// The last trajectory evaluation of a batch and its u: consecutive samples at the same u (in one
// segment) have the same kinematics and Jacobians, bit for bit, and reuse it.
template <class Trajectory>
class LastTrajectory {
 public:
  template <class Evaluate>
  const Trajectory& at(double u, Evaluate&& evaluate) {
    if (!trajectory_ || u != u_) {
      trajectory_.emplace(evaluate());
      u_ = u;
    }
    return *trajectory_;
  }

 private:
  std::optional<Trajectory> trajectory_;
  double u_ = 0.0;
};

}  // namespace detail

template <SegmentResidual Residual>
class SegmentBatchCostFunction final : public ceres::CostFunction {
  using Layout = typename Residual::Layout;
  static constexpr int kRows = Residual::kResiduals;

 public:
  /// @param samples  the residuals, at least one, all on the same parameter blocks in the same order
  /// @param loss     the robust loss applied to each sample (not owned, may be null, must outlive
  ///                 the cost function); register the block itself without a Ceres loss
  /// @throws InvalidArgument without samples.
  explicit SegmentBatchCostFunction(std::vector<Residual> samples, const ceres::LossFunction* loss = nullptr)
      : samples_(std::move(samples)), loss_(loss) {
    if (samples_.empty()) throw InvalidArgument("SegmentBatchCostFunction: no samples");
    set_num_residuals(kRows * static_cast<int>(samples_.size()));
    for (int size : Layout::ambient_sizes) mutable_parameter_block_sizes()->push_back(size);
  }

  const std::vector<Residual>& samples() const { return samples_; }

  bool Evaluate(const double* const* parameters, double* residuals, double** jacobians) const override {
    return detail::without_exceptions([&] {
      if (jacobians == nullptr) return evaluate_residuals(parameters, residuals);
      const typename Residual::Segment segment = Residual::prepare_segment(parameters);
      typename detail::MinusJacobians<Layout>::type minus;
      Layout::for_each([&]<int b, class G>() {
        if constexpr (!VectorSpaceGroup<G>) {
          if (jacobians[b] != nullptr)
            std::get<b>(minus) =
                G::from_parameters_projected(Eigen::Map<const typename G::Parameters>(parameters[b])).minus_jacobian();
        }
      });
      TangentJacobian<Residual> J;
      [[maybe_unused]] detail::LastTrajectory<typename detail::SharedTrajectoryTypes<Residual>::Evaluation> last;
      for (std::size_t n = 0; n < samples_.size(); ++n) {
        const Residual& sample = samples_[n];
        double* r = residuals + kRows * n;
        if constexpr (SharedTrajectoryResidual<Residual>) {
          const auto& trajectory =
              last.at(sample.trajectory_u(parameters), [&] { return sample.evaluate_trajectory(segment, parameters); });
          if (!sample.evaluate_with_jacobians(trajectory, parameters, r, J)) return false;
        } else if (!sample.evaluate_with_jacobians(segment, parameters, r, J)) {
          return false;
        }
        if (loss_ != nullptr) robustify(r, J);
        Layout::for_each([&]<int b, class G>() {
          if (jacobians[b] == nullptr) return;
          Eigen::Map<detail::CeresJacobian<kRows, G::num_parameters>> rows(jacobians[b] + kRows * G::num_parameters * n);
          const auto tangent = J.template middleCols<G::DoF>(Layout::tangent_offsets[b]);
          if constexpr (VectorSpaceGroup<G>) rows = tangent;
          else rows = tangent * std::get<b>(minus);
        });
      }
      return true;
    });
  }

 private:
  bool evaluate_residuals(const double* const* parameters, double* residuals) const {
    [[maybe_unused]] detail::LastTrajectory<typename detail::SharedTrajectoryTypes<Residual>::Value> last;
    for (std::size_t n = 0; n < samples_.size(); ++n) {
      const Residual& sample = samples_[n];
      double* r = residuals + kRows * n;
      if constexpr (SharedTrajectoryResidual<Residual>) {
        const auto& trajectory =
            last.at(sample.trajectory_u(parameters), [&] { return sample.trajectory_kinematics(parameters); });
        if (!sample.residual(trajectory, parameters, r)) return false;
      } else if (!sample(parameters, r)) {
        return false;
      }
      if (loss_ != nullptr) {
        Eigen::Map<Eigen::Matrix<double, kRows, 1>> rn(r);
        rn *= robust_scale(*loss_, rn.squaredNorm()).g;
      }
    }
    return true;
  }

  void robustify(double* r, TangentJacobian<Residual>& J) const {
    Eigen::Map<Eigen::Matrix<double, kRows, 1>> rn(r);
    const RobustScale scale = robust_scale(*loss_, rn.squaredNorm());
    const Eigen::Matrix<double, kRows, kRows> M =
        scale.g * Eigen::Matrix<double, kRows, kRows>::Identity() + (2.0 * scale.dg_ds) * rn * rn.transpose();
    J = (M * J).eval();
    rn *= scale.g;
  }

  std::vector<Residual> samples_;
  const ceres::LossFunction* loss_;
};

}  // namespace liespline
