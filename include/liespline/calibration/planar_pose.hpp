#pragma once
// The pose of a planar calibration target from unit bearing vectors: T_c_t, which maps target
// points (x, y, 0) into the camera frame (p_c = R·p_t + t).
//
// Bearings rather than pixels keep this independent of any camera model: the caller unprojects.
// The linear step uses cross(b, R·p + t) = 0, which for planar points is linear in the 3 × 3
// matrix M = [r1 r2 t] (a homography up to scale) and holds for every bearing, including
// fisheye bearings at or beyond 90° from the optical axis (a z = 1 homography would need b.z > 0).
// Then: Hartley normalisation of the target points, SVD null vector, scale and sign (points in
// front, b·(R p + t) > 0), nearest rotation, and Levenberg–Marquardt on the angular residual
// over the right perturbation T·Exp(δ), δ = (ρ, φ).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "liespline/calibration/input_checks.hpp"
#include "liespline/core/errors.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"

namespace liespline::calibration {

/// Target points must lie on z = 0 within this [m] (the target frame is the world frame).
inline constexpr double kTargetPlaneTolerance = 1e-9;
/// Bearings must be unit vectors within this (an unnormalised pixel is a caller's bug).
inline constexpr double kBearingUnitTolerance = 1e-6;

struct PlanarPoseOptions {
  int max_iterations = 20;        ///< Levenberg–Marquardt iterations at most (0: the linear estimate)
  double step_tolerance = 1e-12;  ///< stop once a step |δ| is below this
  /// Stop once a step decreases (or would by the linear model) the cost by less than this
  /// fraction: the pose is then within ~1e-6 of its noise-level uncertainty of the minimum.
  double relative_cost_tolerance = 1e-12;
};

struct PlanarPoseResult {
  SE3d camera_from_target;            ///< T_c_t: p_c = R·p_t + t
  double rms_angular_residual_rad = 0.0;  ///< √(mean ∠(b, R p + t)²) at the returned pose
  int iterations = 0;                 ///< Levenberg–Marquardt iterations run
  bool valid = false;
  std::string why_not;  ///< empty when valid; otherwise what is wrong with the solution
};

/// Residual of one correspondence and its Jacobian with respect to δ = (ρ, φ) of T·Exp(δ).
/// r = Eᵀ·normalise(R p + t), E an orthonormal basis of the plane ⟂ b: |r| = sin ∠(b, R p + t)
/// on the side of b, so least squares on r is least squares on the angle for small errors.
struct BearingResidual {
  Eigen::Vector2d residual;
  Eigen::Matrix<double, 2, 6> jacobian;
};

namespace detail {

/// Orthonormal basis (as columns) of the plane perpendicular to the unit vector b.
inline Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& b) {
  // The coordinate axis least aligned with b keeps the cross product well conditioned.
  Eigen::Index axis;
  b.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d e1 = b.cross(Eigen::Vector3d::Unit(axis)).normalized();
  Eigen::Matrix<double, 3, 2> basis;
  basis.col(0) = e1;
  basis.col(1) = b.cross(e1);
  return basis;
}

inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

inline void check_planar_pose_input(const std::vector<Eigen::Vector3d>& target_points,
                                    const std::vector<Eigen::Vector3d>& bearings) {
  check_paired_sizes({"planar pose", "target points", "bearings", "they must correspond one to one", "correspondences"},
                     target_points.size(), bearings.size(), 4);
  for (std::size_t i = 0; i < target_points.size(); ++i) {
    const Eigen::Vector3d& p = target_points[i];
    if (!p.allFinite() || !(std::abs(p.z()) <= kTargetPlaneTolerance)) {
      std::ostringstream msg;
      msg << "planar pose: target point " << i << " = " << vector_text(p)
          << " is not a finite point of the target plane (|z| must be <= " << kTargetPlaneTolerance << " m)";
      throw InvalidArgument(msg.str());
    }
    const Eigen::Vector3d& b = bearings[i];
    if (!b.allFinite() || !(std::abs(b.norm() - 1.0) <= kBearingUnitTolerance)) {
      std::ostringstream msg;
      msg << "planar pose: bearing " << i << " = " << vector_text(b) << " has norm " << b.norm()
          << "; bearings must be finite unit vectors (norm within " << kBearingUnitTolerance << " of 1)";
      throw InvalidArgument(msg.str());
    }
  }
}

/// Hartley normalisation of the target's (x, y): centroid to the origin, mean distance √2.
/// Throws when the points are collinear (or coincide), since then no pose is determined.
inline Eigen::Matrix3d normalising_transform(const std::vector<Eigen::Vector3d>& target_points) {
  const double n = static_cast<double>(target_points.size());
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : target_points) centroid += p.head<2>();
  centroid /= n;
  double mean_distance = 0.0;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : target_points) {
    const Eigen::Vector2d d = p.head<2>() - centroid;
    mean_distance += d.norm();
    scatter += d * d.transpose();
  }
  mean_distance /= n;
  const Eigen::Vector2d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter / n).eigenvalues();
  // RMS width across the best-fit line against the RMS length along it.
  const double width = std::sqrt(std::max(spread(0), 0.0));
  const double length = std::sqrt(std::max(spread(1), 0.0));
  if (!(length > 0.0) || !(width > 1e-6 * length)) {
    std::ostringstream msg;
    msg << "planar pose: the target points are collinear (RMS extent " << length << " m along their line, "
        << width << " m across it; the width must exceed 1e-6 of the length): they do not determine a pose";
    throw InvalidArgument(msg.str());
  }
  const double s = std::sqrt(2.0) / mean_distance;
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  T(0, 0) = s;
  T(1, 1) = s;
  T(0, 2) = -s * centroid.x();
  T(1, 2) = -s * centroid.y();
  return T;
}

/// The linear estimate: M = [r1 r2 t] up to scale from cross(b, M·(x, y, 1)) = 0, then scale,
/// sign and nearest rotation.
inline SE3d linear_planar_pose(const std::vector<Eigen::Vector3d>& target_points,
                               const std::vector<Eigen::Vector3d>& bearings) {
  const Eigen::Matrix3d normalise = normalising_transform(target_points);
  const Eigen::Index n = static_cast<Eigen::Index>(target_points.size());
  // b∧ M q = [q_x b∧, q_y b∧, q_z b∧]·vec(M) with vec stacking M's columns.
  Eigen::MatrixXd A(3 * n, 9);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d q = normalise * Eigen::Vector3d(target_points[i].x(), target_points[i].y(), 1.0);
    const Eigen::Matrix3d b_hat = SO3d::hat(bearings[i]);
    for (int c = 0; c < 3; ++c) A.block<3, 3>(3 * i, 3 * c) = q(c) * b_hat;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  // A one-dimensional null space needs the 8th singular value clear of zero (4 points in general
  // position); 3 distinct points leave several solutions.
  if (!(sigma(7) > 1e-10 * sigma(0))) {
    std::ostringstream msg;
    msg << "planar pose: the correspondences do not determine the pose (second-smallest singular value "
        << sigma(7) << " of the linear system, largest " << sigma(0)
        << "); at least 4 distinct target points, no 3 of them collinear, are needed";
    throw InvalidArgument(msg.str());
  }
  const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  Eigen::Matrix3d M = Eigen::Map<const Eigen::Matrix3d>(h.data()) * normalise;
  // The null vector's sign is arbitrary: pick the one that puts most points in front.
  int in_front = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d y = M * Eigen::Vector3d(target_points[i].x(), target_points[i].y(), 1.0);
    in_front += bearings[i].dot(y) > 0.0 ? 1 : -1;
  }
  if (in_front < 0) M = -M;
  const double scale = 0.5 * (M.col(0).norm() + M.col(1).norm());
  const Eigen::Vector3d r1 = M.col(0) / scale, r2 = M.col(1) / scale;
  Eigen::Matrix3d R_approx;
  R_approx << r1, r2, r1.cross(r2);
  const Eigen::JacobiSVD<Eigen::Matrix3d> polar(R_approx, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (polar.matrixU() * polar.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = polar.matrixU() * D * polar.matrixV().transpose();
  return SE3d(SO3d::from_matrix(R), Eigen::Vector3d(M.col(2) / scale));
}

}  // namespace detail

/// r and ∂r/∂δ for T·Exp(δ): with y = R p + t, u = y/|y|, ∂y/∂δ = [R, −R p∧] and
/// ∂u/∂y = (𝟙 − u uᵀ)/|y|.
inline BearingResidual bearing_residual(const SE3d& camera_from_target, const Eigen::Vector3d& target_point,
                                        const Eigen::Vector3d& bearing) {
  const Eigen::Matrix3d R = camera_from_target.rotation().matrix();
  const Eigen::Vector3d y = R * target_point + camera_from_target.translation();
  const double range = y.norm();
  const Eigen::Vector3d u = y / range;
  const Eigen::Matrix<double, 3, 2> E = detail::tangent_basis(bearing);
  const Eigen::Matrix<double, 2, 3> d_r_d_y = E.transpose() * (Eigen::Matrix3d::Identity() - u * u.transpose()) / range;
  BearingResidual out;
  out.residual = E.transpose() * u;
  out.jacobian.leftCols<3>() = d_r_d_y * R;
  out.jacobian.rightCols<3>() = -d_r_d_y * R * SO3d::hat(target_point);
  return out;
}

/// T_c_t from N ≥ 4 correspondences (target point (x, y, 0) [m], unit bearing in the camera
/// frame). Throws InvalidArgument for malformed or degenerate input (sizes, fewer than 4 points,
/// non-finite values, points off the plane, non-unit bearings, collinear points). A solution that
/// puts points behind the camera (b·(R p + t) ≤ 0) is returned with valid = false and why_not.
inline PlanarPoseResult estimate_planar_pose(const std::vector<Eigen::Vector3d>& target_points,
                                             const std::vector<Eigen::Vector3d>& bearings,
                                             const PlanarPoseOptions& options = {}) {
  detail::check_planar_pose_input(target_points, bearings);
  if (options.max_iterations < 0 || !(options.step_tolerance >= 0.0) || !(options.relative_cost_tolerance >= 0.0)) {
    std::ostringstream msg;
    msg << "planar pose: options out of range (max_iterations = " << options.max_iterations
        << " must be >= 0, step_tolerance = " << options.step_tolerance
        << " >= 0, relative_cost_tolerance = " << options.relative_cost_tolerance << " >= 0)";
    throw InvalidArgument(msg.str());
  }
  PlanarPoseResult result;
  SE3d T = detail::linear_planar_pose(target_points, bearings);

  const auto cost_of = [&](const SE3d& pose) {
    double cost = 0.0;
    const Eigen::Matrix3d R = pose.rotation().matrix();
    for (std::size_t i = 0; i < target_points.size(); ++i) {
      const Eigen::Vector3d u = (R * target_points[i] + pose.translation()).normalized();
      cost += (detail::tangent_basis(bearings[i]).transpose() * u).squaredNorm();
    }
    return cost;
  };

  double cost = cost_of(T);
  double damping = 1e-6;
  for (int iteration = 0; iteration < options.max_iterations && std::isfinite(cost); ++iteration) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t i = 0; i < target_points.size(); ++i) {
      const BearingResidual r = bearing_residual(T, target_points[i], bearings[i]);
      H.noalias() += r.jacobian.transpose() * r.jacobian;
      g.noalias() += r.jacobian.transpose() * r.residual;
    }
    result.iterations = iteration + 1;
    Eigen::Matrix<double, 6, 6> H_damped = H;
    H_damped.diagonal() += damping * H.diagonal();
    const Eigen::Matrix<double, 6, 1> step = -H_damped.ldlt().solve(g);
    if (!step.allFinite()) break;
    // The Gauss–Newton model's decrease: below the tolerance, nothing is left worth a step (with
    // noise the residuals are not zero and convergence is linear, ending in rounding noise).
    const double predicted_decrease = -(g.dot(step) + 0.5 * step.dot(H * step));
    if (!(predicted_decrease > options.relative_cost_tolerance * cost)) break;
    const SE3d candidate = T * SE3d::exp(step);
    const double candidate_cost = cost_of(candidate);
    if (candidate_cost <= cost) {
      const bool converged =
          step.norm() < options.step_tolerance || cost - candidate_cost <= options.relative_cost_tolerance * cost;
      T = candidate;
      cost = candidate_cost;
      damping = std::max(damping * 0.1, 1e-12);
      if (converged) break;
    } else {
      // A tiny step that does not descend: the minimum to rounding; else a shorter step.
      if (step.norm() < options.step_tolerance) break;
      damping *= 10.0;
      if (damping > 1e8) break;
    }
  }
  result.camera_from_target = T;

  double angle_sq = 0.0;
  std::size_t behind = 0, first_behind = 0;
  for (std::size_t i = 0; i < target_points.size(); ++i) {
    const Eigen::Vector3d y = T.act(target_points[i]);
    const double angle = detail::angle_between(bearings[i], y);
    angle_sq += angle * angle;
    if (!(bearings[i].dot(y) > 0.0)) {
      if (behind == 0) first_behind = i;
      ++behind;
    }
  }
  result.rms_angular_residual_rad = std::sqrt(angle_sq / static_cast<double>(target_points.size()));
  if (!std::isfinite(result.rms_angular_residual_rad)) {
    result.why_not = "planar pose: the refinement did not stay finite (a target point at the camera centre?)";
  } else if (behind > 0) {
    std::ostringstream msg;
    msg << "planar pose: " << behind << " of " << target_points.size()
        << " target points lie behind their bearings (b·(R p + t) <= 0), the first is point " << first_behind
        << "; bearings that point away from their target points (a sign or frame error?) do not fit one pose";
    result.why_not = msg.str();
  } else {
    result.valid = true;
  }
  return result;
}

}  // namespace liespline::calibration
