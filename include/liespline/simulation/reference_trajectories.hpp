#pragma once
// Built-in realistic trajectories for simulations and the demo, in a motion-capture room
// (about 5 m × 4 m × 3 m, z up, floor at z = 0), as split R^3 × SO(3) splines:
//
//  * kHandheld: a person walks an elliptical loop (2.0 m × 1.3 m semi-axes, ~0.75 m/s, one lap in
//    ~14 s) holding the sensor at chest height; the hand rises and falls slowly and bobs with the
//    steps (1.8 Hz, 1.5 cm); the sensor faces roughly along the path while the person looks around
//    (yaw ±0.5 rad) and the wrist pitches and rolls (±0.25, ±0.2 rad).
//  * kDrone: a multicopter flies a figure of eight (Lissajous 1.6 m × 1.1 m, one loop in 14 s,
//    up to ~1.3 m/s) at 1.2–1.9 m height; its attitude follows the thrust, z_body ∥ p̈ − g, with a
//    slowly swinging yaw and a small controller wobble (±0.015 rad at ~1 Hz).
//
// The motion is a sum of sinusoids whose phases come from the seed; the control points sample it
// at the centres of their basis functions' supports, t0 + (m + 1 − K/2)·Δt. The spline is the
// ground truth: its derivatives, not the closed form's, define what an IMU measures.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liespline/core/errors.hpp"
#include "liespline/simulation/gaussian_noise.hpp"
#include "liespline/spline/split_spline.hpp"

namespace liespline::simulation {

enum class ReferenceMotion { kHandheld, kDrone };

struct ReferenceTrajectoryOptions {
  ReferenceMotion motion = ReferenceMotion::kHandheld;
  TimeNs t0_ns = 1'700'000'000'000'000'000;  ///< a Unix-epoch time, as sensors record it
  double duration_s = 60.0;                  ///< rounded up to whole knot intervals
  TimeNs knot_spacing_ns = 50'000'000;       ///< Δt of the ground-truth spline
  std::uint64_t seed = 1;                    ///< phases of the motion
};

namespace detail {

/// a·sin(2π f t + φ) and its second derivative.
struct Wave {
  double amplitude, hz, phase;
  double value(double t) const { return amplitude * std::sin(2.0 * std::numbers::pi * hz * t + phase); }
  double second_derivative(double t) const {
    const double w = 2.0 * std::numbers::pi * hz;
    return -w * w * value(t);
  }
};

class PhaseSource {
 public:
  explicit PhaseSource(std::uint64_t seed) : noise_(stream_seed(seed, 20)) {}
  double next() { return 2.0 * std::numbers::pi * noise_.uniform(); }

 private:
  GaussianNoise noise_;
};

inline SO3d yaw_pitch_roll(double yaw, double pitch, double roll) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return SO3d(q.normalized());
}

struct Pose {
  SO3d rotation;
  Eigen::Vector3d position;
};

class HandheldMotion {
 public:
  explicit HandheldMotion(std::uint64_t seed) {
    PhaseSource phase(seed);
    speed_wobble_ = {0.25, 0.05, phase.next()};
    sway_ = {0.05, 0.9, phase.next()};
    height_ = {0.12, 0.07, phase.next()};
    const double step_phase = phase.next();
    bob_ = {0.015, 1.8, step_phase};
    look_ = {0.5, 0.09, phase.next()};
    glance_ = {0.1, 0.6, phase.next()};
    pitch_ = {0.25, 0.21, phase.next()};
    step_pitch_ = {0.03, 1.8, step_phase};
    roll_ = {0.2, 0.33, phase.next()};
    tremor_ = {0.02, 1.1, phase.next()};
  }

  Pose operator()(double t) const {
    constexpr double kLapSeconds = 14.0;
    const double theta = 2.0 * std::numbers::pi * t / kLapSeconds + speed_wobble_.value(t);
    const Eigen::Vector3d position(2.0 * std::cos(theta) + sway_.value(t) * std::cos(theta),
                                   1.3 * std::sin(theta) + sway_.value(t) * std::sin(theta),
                                   1.3 + height_.value(t) + bob_.value(t));
    const double yaw = theta + 0.5 * std::numbers::pi + look_.value(t) + glance_.value(t);
    return {yaw_pitch_roll(yaw, pitch_.value(t) + step_pitch_.value(t), roll_.value(t) + tremor_.value(t)),
            position};
  }

 private:
  Wave speed_wobble_, sway_, height_, bob_, look_, glance_, pitch_, step_pitch_, roll_, tremor_;
};

class DroneMotion {
 public:
  explicit DroneMotion(std::uint64_t seed) {
    PhaseSource phase(seed);
    constexpr double kLoopHz = 1.0 / 14.0;
    x_ = {1.6, kLoopHz, phase.next()};
    y_ = {1.1, 2.0 * kLoopHz, phase.next()};
    z_ = {0.25, 0.5 * kLoopHz, phase.next()};
    z_fast_ = {0.1, 1.3 * kLoopHz, phase.next()};
    yaw_ = {0.7, 0.04, phase.next()};
    yaw_fast_ = {0.25, 0.15, phase.next()};
    wobble_x_ = {0.015, 0.9, phase.next()};
    wobble_y_ = {0.015, 1.2, phase.next()};
  }

  Pose operator()(double t) const {
    const Eigen::Vector3d position(x_.value(t), y_.value(t), 1.55 + z_.value(t) + z_fast_.value(t));
    const Eigen::Vector3d acceleration(x_.second_derivative(t), y_.second_derivative(t),
                                       z_.second_derivative(t) + z_fast_.second_derivative(t));
    // Thrust along body z: z_b ∥ p̈ − g with g = (0, 0, −9.81); yaw sets the heading.
    const Eigen::Vector3d z_body = (acceleration + Eigen::Vector3d(0.0, 0.0, 9.81)).normalized();
    const double yaw = yaw_.value(t) + yaw_fast_.value(t);
    const Eigen::Vector3d heading(std::cos(yaw), std::sin(yaw), 0.0);
    const Eigen::Vector3d y_body = z_body.cross(heading).normalized();
    Eigen::Matrix3d R;
    R.col(0) = y_body.cross(z_body);
    R.col(1) = y_body;
    R.col(2) = z_body;
    const SO3d wobble = SO3d::exp(Eigen::Vector3d(wobble_x_.value(t), wobble_y_.value(t), 0.0));
    return {SO3d::from_matrix(R) * wobble, position};
  }

 private:
  Wave x_, y_, z_, z_fast_, yaw_, yaw_fast_, wobble_x_, wobble_y_;
};

}  // namespace detail

/// The longest built-in motion [s] (about 11.6 days).
inline constexpr double kMaxReferenceDurationS = 1e6;

namespace detail {

/// The split spline through motion(t) (a Pose of t in seconds from t0): control points at the
/// centres of their basis functions' supports, enough of them to cover duration_s in whole knot
/// intervals. Throws InvalidArgument for a duration that is not finite and in
/// (0, kMaxReferenceDurationS] s or a knot spacing <= 0.
template <int K, class Motion>
SplitSpline<K> spline_through_motion(TimeNs t0_ns, double duration_s, TimeNs knot_spacing_ns, const Motion& motion) {
  if (!std::isfinite(duration_s) || !(duration_s > 0.0) || duration_s > kMaxReferenceDurationS) {
    std::ostringstream msg;
    msg << "trajectory duration " << duration_s << " s is invalid; it must be in (0, 1e6] s";
    throw InvalidArgument(msg.str());
  }
  if (knot_spacing_ns <= 0) {
    throw InvalidArgument("knot spacing " + std::to_string(knot_spacing_ns) + " ns is invalid; it must be > 0");
  }
  const double dt_s = ns_to_seconds(knot_spacing_ns);
  const auto segments = static_cast<std::size_t>(std::ceil(duration_s / dt_s - 1e-9));
  const std::size_t count = std::max<std::size_t>(segments, 1) + K - 1;
  std::vector<SO3d> rotations;
  std::vector<Eigen::Vector3d> positions;
  rotations.reserve(count);
  positions.reserve(count);
  for (std::size_t m = 0; m < count; ++m) {
    const double t = (static_cast<double>(m) + 1.0 - 0.5 * K) * dt_s;  // support centre
    const Pose pose = motion(t);
    rotations.push_back(pose.rotation);
    positions.push_back(pose.position);
  }
  return SplitSpline<K>(t0_ns, knot_spacing_ns, std::move(rotations), positions);
}

}  // namespace detail

/// Throws InvalidArgument for a duration that is not finite and in (0, kMaxReferenceDurationS] s
/// or a knot spacing ≤ 0.
template <int K = 4>
SplitSpline<K> reference_trajectory(const ReferenceTrajectoryOptions& options) {
  const detail::HandheldMotion handheld(options.seed);
  const detail::DroneMotion drone(options.seed);
  return detail::spline_through_motion<K>(options.t0_ns, options.duration_s, options.knot_spacing_ns, [&](double t) {
    return options.motion == ReferenceMotion::kHandheld ? handheld(t) : drone(t);
  });
}

}  // namespace liespline::simulation
