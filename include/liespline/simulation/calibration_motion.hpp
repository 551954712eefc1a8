#pragma once
// A camera–IMU calibration motion: a person waves a rig in front of a calibration target lying in
// the world's z = 0 plane (on a table or the floor; z up, gravity along −z), as a split
// R^3 × SO(3) spline of the IMU pose T_w_i. The IMU frame is taken as the camera frame, z along
// the optical axis (a rig's camera–IMU rotation is a separate calibration parameter):
//
//  * position: above the board centre, 0.9 m away on average (0.62–1.18 m), swaying ±0.23 m in
//    x and y and ±0.28 m in distance, at 0.31–1.31 Hz;
//  * orientation: the optical axis points at the board centre (a look-at from the position),
//    then tilts about the camera's x and y axes by up to ±0.44 rad (±25°) each and turns about
//    the optical axis by up to ±0.58 rad (±33°), at 0.34–1.49 Hz. With the look-at's share the
//    rig turns by about ±0.65–0.75 rad (±37–43°) about each axis from facing straight down, and
//    the board centre stays within acos(cos 0.44 · cos 0.44) ≈ 35° of the optical axis.
//
// Two waves per axis (a slow sweep and a faster shake), phases from the seed, as the reference
// trajectories build theirs; the spline samples the closed form the same way, and its
// derivatives, not the closed form's, define what an IMU measures.

#include <cstdint>
#include <numbers>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liespline/simulation/reference_trajectories.hpp"

namespace liespline::simulation {

struct CalibrationMotionOptions {
  TimeNs t0_ns = 1'700'000'000'000'000'000;  ///< a Unix-epoch time, as sensors record it
  double duration_s = 60.0;                  ///< rounded up to whole knot intervals
  TimeNs knot_spacing_ns = 20'000'000;       ///< Δt of the ground-truth spline (≥ 30 knots per 1.5 Hz period)
  std::uint64_t seed = 1;                    ///< phases of the motion
  /// Where the rig looks on average, in the world (= target) frame: e.g. CalibrationTarget::centre().
  Eigen::Vector3d board_centre_w = Eigen::Vector3d::Zero();
};

namespace detail {

class CalibrationMotion {
 public:
  static constexpr double kMeanDistanceM = 0.9;

  CalibrationMotion(std::uint64_t seed, const Eigen::Vector3d& board_centre_w) : board_centre_w_(board_centre_w) {
    PhaseSource phase(seed);
    for (int axis = 0; axis < 3; ++axis) {
      sweep_[axis] = {kSweep[axis].amplitude, kSweep[axis].hz, phase.next()};
      shake_[axis] = {kShake[axis].amplitude, kShake[axis].hz, phase.next()};
      tilt_[axis] = {kTiltSweep[axis].amplitude, kTiltSweep[axis].hz, phase.next()};
      tilt_shake_[axis] = {kTiltShake[axis].amplitude, kTiltShake[axis].hz, phase.next()};
    }
  }

  Pose operator()(double t) const {
    Eigen::Vector3d offset, tilt;
    for (int axis = 0; axis < 3; ++axis) {
      offset(axis) = sweep_[axis].value(t) + shake_[axis].value(t);
      tilt(axis) = tilt_[axis].value(t) + tilt_shake_[axis].value(t);
    }
    const Eigen::Vector3d position = board_centre_w_ + Eigen::Vector3d(offset.x(), offset.y(), kMeanDistanceM + offset.z());
    // Look-at: camera z towards the board centre, camera x as close to world x as it can be (the
    // optical axis stays within ~30° of −z, so world x is never along it).
    const Eigen::Vector3d forward = (board_centre_w_ - position).normalized();
    const Eigen::Vector3d right = (Eigen::Vector3d::UnitX() - forward.x() * forward).normalized();
    Eigen::Matrix3d look_at;
    look_at.col(0) = right;
    look_at.col(1) = forward.cross(right);
    look_at.col(2) = forward;
    // Turn about the optical axis, then tilt about camera y and x (body-frame angles).
    return {SO3d::from_matrix(look_at) * yaw_pitch_roll(tilt.z(), tilt.y(), tilt.x()), position};
  }

 private:
  struct WaveShape {
    double amplitude, hz;
  };
  // Position offsets [m] (x, y, distance) and tilts [rad] (about camera x, y, z): distinct
  // frequencies, so that the axes do not move in lockstep.
  static constexpr WaveShape kSweep[3] = {{0.18, 0.31}, {0.18, 0.43}, {0.22, 0.37}};
  static constexpr WaveShape kShake[3] = {{0.05, 1.07}, {0.05, 1.31}, {0.06, 0.97}};
  static constexpr WaveShape kTiltSweep[3] = {{0.36, 0.53}, {0.36, 0.47}, {0.5, 0.34}};
  static constexpr WaveShape kTiltShake[3] = {{0.08, 1.41}, {0.08, 1.23}, {0.08, 1.49}};

  Eigen::Vector3d board_centre_w_;
  Wave sweep_[3], shake_[3], tilt_[3], tilt_shake_[3];
};

}  // namespace detail

/// The calibration motion as a split spline on [t0, t0 + duration]. Throws InvalidArgument for a
/// duration that is not finite and in (0, kMaxReferenceDurationS] s, a knot spacing ≤ 0 or a
/// non-finite board centre.
template <int K = 4>
SplitSpline<K> calibration_trajectory(const CalibrationMotionOptions& options) {
  if (!options.board_centre_w.allFinite()) {
    throw InvalidArgument("calibration motion board_centre_w has a non-finite coordinate; it must be finite [m]");
  }
  const detail::CalibrationMotion motion(options.seed, options.board_centre_w);
  return detail::spline_through_motion<K>(options.t0_ns, options.duration_s, options.knot_spacing_ns, motion);
}

}  // namespace liespline::simulation
