#pragma once
// All corners of one global-shutter image as one Ceres residual block of 7 rows (7 + P with the
// camera's P intrinsics estimated), whatever the number of corners: the Gauss–Newton model of the
// frame, compressed.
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
// Estimated intrinsics θ are shared by the corners too: with M_c = W·∂π/∂θ, the corner's
// Jacobian is [N_c, M_c]·B̄, B̄ = blockdiag(B, 𝟙_P) (D = 6 + P rows); below, N_c and B stand for
// these when the intrinsics are estimated.
// With a robust loss ρ per corner, s_c = ‖r_c‖² and the weight w_c = ρ′(s_c) (Ceres' corrector
// for ρ″ ≤ 0: Huber, Cauchy, soft-L1, Tukey), the frame's cost, gradient and Gauss–Newton matrix
// are
//   ½Σρ(s_c),   Bᵀ·b with b = Σ w_c N_cᵀ r_c,   Bᵀ·A·B with A = Σ w_c N_cᵀ N_c (D × D).
// With A = V·Λ·Vᵀ and F = Λ^½·Vᵀ over the eigenvalues above round-off (one frame does not
// determine the intrinsics, so A may be singular; b lies in its range; the eigenvalues are those
// of A scaled to a unit diagonal, below 1e-12 of the largest dropped), the block returns
// r̃ = [Λ^-½·Vᵀb; e] and J̃ = [F·B; 0] with e² = Σρ(s_c) − ‖Λ^-½·Vᵀb‖² (≥ 0 for a concave ρ,
// ρ(0) = 0): ½‖r̃‖² is the cost, J̃ᵀr̃ the gradient and J̃ᵀJ̃ the Gauss–Newton matrix, so
// Levenberg–Marquardt takes the same steps as with one block per corner and the loss on each
// (ceres::LossFunction per residual block), from D + 1 rows instead of 2 per corner. A
// residual-only evaluation returns [√Σρ, 0, …]. Register the block without a Ceres loss.
//
// For CornerResidual with T_c_i and τ_c estimated, the intrinsics optionally, and nothing else
// (the calibration's setting); other options use SegmentBatchCostFunction. A residual type that
// estimates the intrinsics can still leave them out of the rows (with_intrinsics = false: 7 rows,
// the Table 3 setting), for a problem that holds the intrinsics block constant.

#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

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
      { R::kFrameIntrinsics } -> std::convertible_to<int>;
      { r.template frame_jacobian<6>(trajectory.kinematics, p, e, N) } -> std::same_as<bool>;
    };

template <CompressibleCornerResidual Residual>
class CornerFrameCostFunction final : public ceres::CostFunction {
  using Layout = typename Residual::Layout;
  static constexpr int kTangent = Layout::tangent_size;
  static constexpr int kIntrinsics = Residual::kFrameIntrinsics;

 public:
  /// @param corners          the frame's corners, at least one, all at the same time on the same blocks
  /// @param loss             the robust loss of each corner (not owned, may be null, must outlive this)
  /// @param with_intrinsics  rows for the intrinsics block (if the residual has one); without, the
  ///                         problem must hold it constant (Evaluate fails if asked for its Jacobian)
  /// @throws InvalidArgument without corners or with corners at different times.
  explicit CornerFrameCostFunction(std::vector<Residual> corners, const ceres::LossFunction* loss = nullptr,
                                   bool with_intrinsics = kIntrinsics > 0)
      : corners_(std::move(corners)), loss_(loss), with_intrinsics_(with_intrinsics && kIntrinsics > 0) {
    if (corners_.empty()) throw InvalidArgument("CornerFrameCostFunction: no corners");
    for (const Residual& c : corners_) {
      if (c.location().index != corners_.front().location().index || c.location().u != corners_.front().location().u)
        throw InvalidArgument("CornerFrameCostFunction: the corners of a frame must share its time");
    }
    set_num_residuals(with_intrinsics_ ? 7 + kIntrinsics : 7);
    for (int size : Layout::ambient_sizes) mutable_parameter_block_sizes()->push_back(size);
  }

  const std::vector<Residual>& corners() const { return corners_; }

  bool Evaluate(const double* const* parameters, double* residuals, double** jacobians) const override {
    return detail::without_exceptions([&] {
      if (jacobians == nullptr) {
        const auto trajectory = corners_.front().trajectory_kinematics(parameters);
        double cost = 0.0;
        for (const Residual& corner : corners_) {
          Eigen::Vector2d e;
          if (!corner.residual(trajectory, parameters, e.data())) return false;
          cost += robust(e.squaredNorm())[0];
        }
        Eigen::Map<Eigen::VectorXd>(residuals, num_residuals()).setZero();
        residuals[0] = std::sqrt(cost);
        return true;
      }
      if constexpr (kIntrinsics > 0) {
        if (with_intrinsics_) return compressed<6 + kIntrinsics>(parameters, residuals, jacobians);
        if (jacobians[Residual::kIntrinsicsBlock] != nullptr) return false;  // its rows were left out
      }
      return compressed<6>(parameters, residuals, jacobians);
    });
  }

 private:
  // The file comment's r̃ and J̃ with D = 6 (ξ) or 6 + P (ξ and the intrinsics) columns of N_c.
  template <int D>
  bool compressed(const double* const* parameters, double* residuals, double** jacobians) const {
    using MatrixD = Eigen::Matrix<double, D, D>;
    const auto segment = Residual::prepare_segment(parameters);
    const auto trajectory = corners_.front().evaluate_trajectory(segment, parameters);
    MatrixD A = MatrixD::Zero();
    Eigen::Matrix<double, D, 1> b = Eigen::Matrix<double, D, 1>::Zero();
    double cost = 0.0;
    for (const Residual& corner : corners_) {
      Eigen::Vector2d e;
      Eigen::Matrix<double, 2, D> N;
      if (!corner.template frame_jacobian<D>(trajectory.kinematics, parameters, e, N)) return false;
      const Eigen::Vector3d rho = robust(e.squaredNorm());
      cost += rho[0];
      A.noalias() += rho[1] * N.transpose() * N;
      b.noalias() += rho[1] * N.transpose() * e;
    }
    // A = S⁻¹·(S·A·S)·S⁻¹ with S = diag(A)^-½: the eigenvalues of the scaled matrix compare
    // directions whatever the units (pixels per radian, per metre, per focal length). Directions
    // at round-off level carry no information (and b has no part in them): dropped.
    const Eigen::Matrix<double, D, 1> S = A.diagonal().cwiseMax(std::numeric_limits<double>::min()).cwiseSqrt().cwiseInverse();
    const Eigen::SelfAdjointEigenSolver<MatrixD> eigen(S.asDiagonal() * A * S.asDiagonal());
    if (eigen.info() != Eigen::Success) return false;
    const Eigen::Matrix<double, D, 1> lambda = eigen.eigenvalues();
    const double floor = 1e-12 * lambda.cwiseAbs().maxCoeff();
    Eigen::Matrix<double, D, 1> top = eigen.eigenvectors().transpose() * S.asDiagonal() * b;
    MatrixD F = eigen.eigenvectors().transpose() * S.cwiseInverse().asDiagonal();
    for (int i = 0; i < D; ++i) {
      const double scale = lambda[i] > floor ? std::sqrt(lambda[i]) : 0.0;
      top[i] = scale > 0.0 ? top[i] / scale : 0.0;
      F.row(i) *= scale;
    }
    Eigen::Map<Eigen::VectorXd> r(residuals, num_residuals());
    r.setZero();
    r.template head<D>() = top;
    r[D] = std::sqrt(std::max(cost - top.squaredNorm(), 0.0));

    const Eigen::Matrix<double, D, kTangent> J = F * motion_map<D>(trajectory);
    Layout::for_each([&]<int blk, class G>() {
      if (jacobians[blk] == nullptr) return;
      Eigen::Map<detail::CeresJacobian<Eigen::Dynamic, G::num_parameters>> rows(jacobians[blk], num_residuals(),
                                                                                G::num_parameters);
      rows.setZero();
      const auto tangent = J.template middleCols<G::DoF>(Layout::tangent_offsets[blk]);
      if constexpr (VectorSpaceGroup<G>) {
        rows.template topRows<D>() = tangent;
      } else {
        const G X = G::from_parameters_projected(Eigen::Map<const typename G::Parameters>(parameters[blk]));
        rows.template topRows<D>() = tangent * X.minus_jacobian();
      }
    });
    return true;
  }

  // ρ(s), ρ′(s), ρ″(s) of the loss (the identity without one).
  Eigen::Vector3d robust(double s) const {
    Eigen::Vector3d rho(s, 1.0, 0.0);
    if (loss_ != nullptr) loss_->Evaluate(s, rho.data());
    return rho;
  }

  // B (D = 6): the frame's point motion ξ = (ρ, φ) as a map of the tangent parameters; B̄
  // (D = 6 + P) adds the intrinsics as themselves (file comment).
  template <int D>
  Eigen::Matrix<double, D, kTangent> motion_map(const typename Residual::TrajectoryEvaluation& trajectory) const {
    const auto& k = trajectory.kinematics;
    const Eigen::Matrix3d Rt = k.rotation.matrix().transpose();
    Eigen::Matrix<double, D, kTangent> B = Eigen::Matrix<double, D, kTangent>::Zero();
    constexpr int kTrajectory = Residual::kTrajectoryTangent;
    B.template block<3, kTrajectory>(0, 0) = -Rt * trajectory.position;
    B.template block<3, kTrajectory>(3, 0) = -trajectory.rotation;
    B.template block<6, 6>(0, Layout::tangent_offsets[Residual::kExtrinsicsBlock]).setIdentity();
    const int tau = Layout::tangent_offsets[Residual::kTimeOffsetBlock];
    B.template block<3, 1>(0, tau) = -Rt * k.world_linear_velocity;
    B.template block<3, 1>(3, tau) = -k.body_angular_velocity;
    if constexpr (D > 6) B.template block<D - 6, D - 6>(6, Layout::tangent_offsets[Residual::kIntrinsicsBlock]).setIdentity();
    return B;
  }

  std::vector<Residual> corners_;
  const ceres::LossFunction* loss_;
  bool with_intrinsics_;
};

}  // namespace liespline
