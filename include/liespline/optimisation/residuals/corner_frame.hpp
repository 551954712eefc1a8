#pragma once
// All corners of one global-shutter image as one Ceres residual block of 7 rows, whatever the
// number of corners: the Gauss–Newton model of the frame, compressed.
//
//   problem.AddResidualBlock(new CornerFrameCostFunction(std::move(corners), &huber), nullptr, blocks);
//
// Why it is exact. Every corner c of the frame sees the trajectory, T_c_i and τ_c only through
// one rigid motion ξ = (ρ, φ) of the IMU-frame point, ∂p_i = ρ + φ × p_i, and the frame's ξ is
// the same linear map B (6 × n, n the frame's tangent columns) of the parameters for all its
// corners (they share the time):
//   trajectory  ρ = −Rᵀ·∂p,  φ = −∂φ_traj     (right perturbation of R_w_i, p_i = Rᵀ(p_w − p))
//   T_c_i       (ρ, φ) = its own perturbation (T_c_i·Exp(ρ, φ))
//   τ_c         ρ = −Rᵀv,    φ = −ω            (∂p_i/∂t = −ω × p_i − Rᵀv)
// so its whitened Jacobian is J_c = N_c·B with N_c = W·Π_c·R_c_i·[𝟙, −p_i∧] (2 × 6, Π_c = ∂π/∂p_c).
// With a robust loss ρ per corner, s_c = ‖r_c‖² and the weight w_c = ρ′(s_c) (Ceres' corrector
// for ρ″ ≤ 0: Huber, Cauchy, soft-L1, Tukey), the frame's cost, gradient and Gauss–Newton matrix
// are
//   ½Σρ(s_c),   Bᵀ·b with b = Σ w_c N_cᵀ r_c,   Bᵀ·A·B with A = Σ w_c N_cᵀ N_c = L·Lᵀ (6 × 6).
// The block returns r̃ = [L⁻¹b; e] and J̃ = [Lᵀ·B; 0] with e² = Σρ(s_c) − ‖L⁻¹b‖² (≥ 0 for a
// concave ρ, ρ(0) = 0): ½‖r̃‖² is the cost, J̃ᵀr̃ the gradient and J̃ᵀJ̃ the Gauss–Newton matrix,
// so Levenberg–Marquardt takes the same steps as with one block per corner and the loss on each
// (ceres::LossFunction per residual block), from 7 rows instead of 2 per corner. A residual-only
// evaluation returns [√Σρ, 0, …]. Register the block without a Ceres loss.
//
// For CornerResidual with T_c_i and τ_c estimated and nothing else (the calibration's setting);
// other options use SegmentBatchCostFunction.

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "liespline/core/errors.hpp"
#include "liespline/optimisation/residuals/corner_residual.hpp"
#include "liespline/optimisation/residuals/segment_batch.hpp"

namespace liespline {

/// A corner residual whose frame CornerFrameCostFunction can compress.
template <class R>
concept CompressibleCornerResidual =
    SharedTrajectoryResidual<R> && requires(const R& r, const typename R::TrajectoryEvaluation& trajectory,
                                            const double* const* p, Eigen::Vector2d& e,
                                            Eigen::Matrix<double, 2, 6>& N) {
      { r.point_motion_jacobian(trajectory.kinematics, p, e, N) } -> std::same_as<bool>;
    };

template <CompressibleCornerResidual Residual>
class CornerFrameCostFunction final : public ceres::CostFunction {
  using Layout = typename Residual::Layout;
  static constexpr int kTangent = Layout::tangent_size;

 public:
  static constexpr int kRows = 7;

  /// @param corners  the frame's corners, at least one, all at the same time on the same blocks
  /// @param loss     the robust loss of each corner (not owned, may be null, must outlive this)
  /// @throws InvalidArgument without corners or with corners at different times.
  explicit CornerFrameCostFunction(std::vector<Residual> corners, const ceres::LossFunction* loss = nullptr)
      : corners_(std::move(corners)), loss_(loss) {
    if (corners_.empty()) throw InvalidArgument("CornerFrameCostFunction: no corners");
    for (const Residual& c : corners_) {
      if (c.location().index != corners_.front().location().index || c.location().u != corners_.front().location().u)
        throw InvalidArgument("CornerFrameCostFunction: the corners of a frame must share its time");
    }
    set_num_residuals(kRows);
    for (int size : Layout::ambient_sizes) mutable_parameter_block_sizes()->push_back(size);
  }

  const std::vector<Residual>& corners() const { return corners_; }

  bool Evaluate(const double* const* parameters, double* residuals, double** jacobians) const override {
    return detail::without_exceptions([&] {
      Eigen::Map<Eigen::Matrix<double, kRows, 1>> r(residuals);
      if (jacobians == nullptr) {
        const auto trajectory = corners_.front().trajectory_kinematics(parameters);
        double cost = 0.0;
        for (const Residual& corner : corners_) {
          Eigen::Vector2d e;
          if (!corner.residual(trajectory, parameters, e.data())) return false;
          cost += robust(e.squaredNorm())[0];
        }
        r.setZero();
        r[0] = std::sqrt(cost);
        return true;
      }
      const auto segment = Residual::prepare_segment(parameters);
      const auto trajectory = corners_.front().evaluate_trajectory(segment, parameters);
      Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
      double cost = 0.0;
      for (const Residual& corner : corners_) {
        Eigen::Vector2d e;
        Eigen::Matrix<double, 2, 6> N;
        if (!corner.point_motion_jacobian(trajectory.kinematics, parameters, e, N)) return false;
        const Eigen::Vector3d rho = robust(e.squaredNorm());
        cost += rho[0];
        A.noalias() += rho[1] * N.transpose() * N;
        b.noalias() += rho[1] * N.transpose() * e;
      }
      const Eigen::LLT<Eigen::Matrix<double, 6, 6>> L(A);
      if (L.info() != Eigen::Success) return false;  // fewer than three corners off one line
      const Eigen::Matrix<double, 6, 1> top = L.matrixL().solve(b);
      r.template head<6>() = top;
      r[6] = std::sqrt(std::max(cost - top.squaredNorm(), 0.0));

      const Eigen::Matrix<double, 6, kTangent> J = L.matrixU() * motion_map(trajectory);
      Layout::for_each([&]<int blk, class G>() {
        if (jacobians[blk] == nullptr) return;
        Eigen::Map<detail::CeresJacobian<kRows, G::num_parameters>> rows(jacobians[blk]);
        rows.setZero();
        const auto tangent = J.template middleCols<G::DoF>(Layout::tangent_offsets[blk]);
        if constexpr (VectorSpaceGroup<G>) {
          rows.template topRows<6>() = tangent;
        } else {
          const G X = G::from_parameters_projected(Eigen::Map<const typename G::Parameters>(parameters[blk]));
          rows.template topRows<6>() = tangent * X.minus_jacobian();
        }
      });
      return true;
    });
  }

 private:
  // ρ(s), ρ′(s), ρ″(s) of the loss (the identity without one).
  Eigen::Vector3d robust(double s) const {
    Eigen::Vector3d rho(s, 1.0, 0.0);
    if (loss_ != nullptr) loss_->Evaluate(s, rho.data());
    return rho;
  }

  // B: the frame's point motion ξ = (ρ, φ) as a map of the tangent parameters (file comment).
  Eigen::Matrix<double, 6, kTangent> motion_map(const typename Residual::TrajectoryEvaluation& trajectory) const {
    const auto& k = trajectory.kinematics;
    const Eigen::Matrix3d Rt = k.rotation.matrix().transpose();
    Eigen::Matrix<double, 6, kTangent> B = Eigen::Matrix<double, 6, kTangent>::Zero();
    constexpr int kTrajectory = Residual::kTrajectoryTangent;
    B.template block<3, kTrajectory>(0, 0) = -Rt * trajectory.position;
    B.template block<3, kTrajectory>(3, 0) = -trajectory.rotation;
    B.template block<6, 6>(0, Layout::tangent_offsets[Residual::kExtrinsicsBlock]).setIdentity();
    const int tau = Layout::tangent_offsets[Residual::kTimeOffsetBlock];
    B.template block<3, 1>(0, tau) = -Rt * k.world_linear_velocity;
    B.template block<3, 1>(3, tau) = -k.body_angular_velocity;
    return B;
  }

  std::vector<Residual> corners_;
  const ceres::LossFunction* loss_;
};

}  // namespace liespline
