#pragma once
// A simulated camera–IMU calibration recording: a rig of cameras and an IMU waved in front of a
// calibration target, giving what a corner detector and the IMU driver would record, and the truth.
//
// Frames (world = target frame, the board in the z = 0 plane, its pattern facing +z, where
// calibration_motion holds the rig; gravity (0, 0, −9.81) m/s², the board lying face up):
//
//  * Exposure k of every camera starts at the IMU time t_k = t_min + margin + k·P (P = round(1e9 /
//    camera rate) ns; all cameras triggered together), for every t_k ≤ t_max − margin − readout
//    of the IMU trajectory T_w_i (readout = the longest round(δ_c·(H_c − 1)·1e9) ns). Camera c
//    stamps it in its own clock, t_cam = t_k − τ_c (Kalibr's timeshift_cam_imu: t_imu = t_cam + τ_c).
//  * Corner j of the target at p_t (target frame = world) is seen in camera c as
//      p_c = T_c_i · T_w_i(t)⁻¹ · p_t,   pixel = project(intrinsics, p_c) + n,  n ~ N(0, σ² I₂),
//    at t = t_k + llround(v·δ_c·1e9) ns with v the true pixel's row and δ_c the line delay [s/row]
//    (the corner residual's t_image + τ_c + row·δ; 0 for a global shutter, the default). With
//    δ_c > 0, v and t are solved together by fixed-point iteration (each step moves v by the
//    image motion over the readout, a contraction); a corner whose integer time does not settle
//    within 10 steps (flipping between neighbouring nanoseconds) is left out.
//  * A corner is detected if, at its time: the camera centre is on the pattern's side of the board
//    (z > 0); the angle between the optical axis and the board normal facing the camera (−z) is
//    at most max_view_angle_rad (the same for the whole frame with a global shutter: steeper views
//    detect nothing); the model projects it (inside its domain); and both the true and the noisy
//    pixel lie in [0, W − 1] × [0, H − 1]. A frame is kept if it has at least
//    ⌈min_visible_fraction · corner_count⌉ corners (and one).
//  * Noise streams: pixel noise of camera c from stream_seed(seed, 30 + c), one 2-D draw per
//    corner that passes the true-pixel checks (so σ = 0 and σ > 0 with one seed see the same
//    draws); the IMU (simulate_imu) from imu.seed's streams; the motion's phases from motion.seed.
//
// Header-only, Eigen only (io::CornerFrame and io::CameraImuCalibration are plain structs; writing
// them needs liespline::io).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/camera/camera_models.hpp"
#include "liespline/core/errors.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/io/corner_observations.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/simulation/calibration_motion.hpp"
#include "liespline/simulation/gaussian_noise.hpp"
#include "liespline/simulation/imu_simulator.hpp"
#include "liespline/simulation/sample_grid.hpp"
#include "liespline/spline/pose_kinematics.hpp"

namespace liespline::simulation {

/// One camera of the rig, with its true calibration.
struct SimulatedCamera {
  CameraIntrinsics intrinsics;
  SE3d T_c_i;                 ///< maps IMU-frame points into this camera's frame
  TimeNs time_offset_ns = 0;  ///< τ_c, Kalibr's timeshift_cam_imu: t_imu = t_cam + τ_c
  double line_delay_s = 0.0;  ///< δ_c [s/row], rolling shutter; 0: global shutter
};

/// The largest |τ_c| accepted [ns] (10 s; real offsets are milliseconds).
inline constexpr TimeNs kMaxCameraTimeOffsetNs = 10 * kNanosecondsPerSecond;

/// A stereo rig shaped like TUM-VI's (Usenko et al. 2018): two double-sphere cameras, 512 × 512,
/// intrinsics near TUM-VI's calibration, 0.101 m baseline along the cameras' x, both looking along
/// the IMU's z (calibration_motion points the IMU's z at the board). The IMU is mounted turned by
/// 180° about the optical axis and off by about 1–2° (T_c_i's rotation Rz(π)·Exp(0.02, −0.015,
/// 0.01) for cam0), 5 cm beside and 2 cm behind cam0; τ_c = 3.0 and 3.2 ms.
inline std::vector<SimulatedCamera> tum_vi_like_rig() {
  SimulatedCamera cam0, cam1;
  cam0.intrinsics = {CameraModelKind::kDoubleSphere, {-0.2, 0.6, 190.98, 190.97, 254.93, 256.90}, 512, 512};
  cam1.intrinsics = {CameraModelKind::kDoubleSphere, {-0.19, 0.59, 190.44, 190.46, 252.60, 254.92}, 512, 512};
  const SO3d imu_turned = SO3d::exp(Eigen::Vector3d(0.0, 0.0, std::numbers::pi));
  cam0.T_c_i = SE3d(imu_turned * SO3d::exp(Eigen::Vector3d(0.02, -0.015, 0.01)), Eigen::Vector3d(0.047, -0.048, -0.02));
  // cam1 0.101 m to the right of cam0 (along cam0's x), turned by about 0.3°.
  const SE3d T_c1_c0(SO3d::exp(Eigen::Vector3d(0.003, 0.004, -0.002)), Eigen::Vector3d(-0.101, 0.0005, 0.0007));
  cam1.T_c_i = T_c1_c0 * cam0.T_c_i;
  cam0.time_offset_ns = 3'000'000;
  cam1.time_offset_ns = 3'200'000;
  return {cam0, cam1};
}

struct CalibrationSimulationOptions {
  std::vector<SimulatedCamera> cameras = tum_vi_like_rig();
  double camera_rate_hz = 20.0;  ///< every camera's frame rate
  calibration::CalibrationTarget target{calibration::AprilGrid{}};
  /// The motion of the overload without a trajectory: calibration_trajectory<K>(motion). Its
  /// board_centre_w is the default target's centre; set it again when changing the target.
  CalibrationMotionOptions motion{.board_centre_w = target.centre()};
  /// Time between the trajectory's ends and the first and last exposure (IMU clock), ≥ 0: room for
  /// a calibration to move τ_c.
  TimeNs frame_margin_ns = 100'000'000;

  /// The IMU: rate, noise densities and random walks, initial biases, gravity in the world (=
  /// target) frame, (0, 0, −9.81) m/s² by default (board face up, z up, as calibration_motion
  /// has it), and the seed of its noise. imu_to_body must stay the identity: the trajectory is the
  /// IMU's own pose T_w_i.
  ImuSimulationOptions imu;

  double pixel_sigma_px = 0.5;          ///< σ per pixel axis [px], ≥ 0
  double min_visible_fraction = 0.1;    ///< of the target's corners, per frame, in [0, 1]
  double max_view_angle_rad = 70.0 * std::numbers::pi / 180.0;  ///< in (0, π/2]
  std::uint64_t seed = 1;               ///< pixel noise
};

/// The recording and its truth.
template <class PoseSpline>
struct SimulatedCalibration {
  /// Detected corners, one CornerFrame per (camera, exposure) kept, sorted by (time, camera); the
  /// times are each camera's own clock. write_corner_observations accepts them as they are.
  std::vector<io::CornerFrame> frames;
  /// The same frames and corners (same order) with the noise-free pixels.
  std::vector<io::CornerFrame> ideal_frames;
  /// Exposure times in the IMU clock, each seen by every camera (kept or not).
  std::vector<TimeNs> exposure_times_ns;
  SimulatedImu imu;                     ///< measurements, ideal readings and the true biases
  PoseSpline trajectory;                ///< T_w_i, world = target frame
  std::vector<SimulatedCamera> cameras; ///< the truth: intrinsics, T_c_i, τ_c, δ_c
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< world frame [m/s²]

  /// The truth as calibrate writes it (T_cam_imu, timeshift_cam_imu), one per camera.
  std::vector<io::CameraImuCalibration> camera_imu_calibrations() const {
    std::vector<io::CameraImuCalibration> out;
    for (const SimulatedCamera& camera : cameras) out.push_back({camera.T_c_i, camera.time_offset_ns});
    return out;
  }
};

namespace detail {

inline void check_calibration_simulation(const CalibrationSimulationOptions& o) {
  if (o.cameras.empty()) throw InvalidArgument("calibration simulation: no cameras; at least one is needed");
  const TimeNs period = sample_period_ns(o.camera_rate_hz, "camera rate");
  for (std::size_t c = 0; c < o.cameras.size(); ++c) {
    const auto refuse = [c](const std::string& what) {
      throw InvalidArgument("camera " + std::to_string(c) + ": " + what);
    };
    const SimulatedCamera& camera = o.cameras[c];
    try {
      camera.intrinsics.check();
    } catch (const InvalidArgument& e) {
      refuse(e.what());
    }
    if (!camera.T_c_i.translation().allFinite() || !camera.T_c_i.rotation().quaternion().coeffs().allFinite()) {
      refuse("T_c_i is not finite; it must be a finite rigid transform");
    }
    if (camera.time_offset_ns < -kMaxCameraTimeOffsetNs || camera.time_offset_ns > kMaxCameraTimeOffsetNs) {
      refuse("time offset tau_c = " + std::to_string(camera.time_offset_ns) +
             " ns is invalid; it must be in [-1e10, 1e10] ns");
    }
    const int last_row = std::max(1, camera.intrinsics.height - 1);
    if (!std::isfinite(camera.line_delay_s) || camera.line_delay_s < 0.0 ||
        camera.line_delay_s * last_row * 1e9 > double(period)) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "line delay " << camera.line_delay_s
          << " s/row is invalid; it must be finite, >= 0 and read the image's rows out within a frame period ("
          << ns_to_seconds(period) / last_row << " s/row at most)";
      refuse(msg.str());
    }
  }
  sample_period_ns(o.imu.rate_hz, "IMU rate");
  if (o.imu.imu_to_body.quaternion().coeffs() != SO3d().quaternion().coeffs()) {
    throw InvalidArgument("calibration simulation: imu.imu_to_body must be the identity; the trajectory is the IMU's "
                          "pose T_w_i (put a camera's mounting into its T_c_i)");
  }
  require_non_negative(o.pixel_sigma_px, "pixel sigma [px]");
  if (!(o.min_visible_fraction >= 0.0 && o.min_visible_fraction <= 1.0)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "min_visible_fraction = " << o.min_visible_fraction << " is invalid; it must be in [0, 1]";
    throw InvalidArgument(msg.str());
  }
  if (!(o.max_view_angle_rad > 0.0 && o.max_view_angle_rad <= 0.5 * std::numbers::pi)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "max_view_angle_rad = " << o.max_view_angle_rad << " rad is invalid; it must be in (0, pi/2] rad";
    throw InvalidArgument(msg.str());
  }
  if (o.frame_margin_ns < 0) {
    throw InvalidArgument("frame_margin_ns = " + std::to_string(o.frame_margin_ns) + " ns is invalid; it must be >= 0");
  }
}

inline bool inside_image(const Eigen::Vector2d& pixel, const CameraIntrinsics& intrinsics) {
  return pixel.x() >= 0.0 && pixel.x() <= intrinsics.width - 1.0 && pixel.y() >= 0.0 &&
         pixel.y() <= intrinsics.height - 1.0;
}

}  // namespace detail

/// Simulates the recording along a given IMU trajectory T_w_i (SplitSpline<K> or
/// UniformSpline<SE3d, K>; world = target frame); options.motion is not used. Throws
/// InvalidArgument naming the value for: no cameras, a camera whose intrinsics are invalid
/// (parameter count, non-finite, resolution ≤ 0) or whose T_c_i is not finite, |τ_c| > 10 s, or
/// line delay is negative, not finite or reads the rows out in more than a frame period, a camera
/// or IMU rate outside (0, 1e9] Hz, imu.imu_to_body other than the identity, σ < 0 or not finite,
/// min_visible_fraction ∉ [0, 1], max_view_angle_rad ∉ (0, π/2], a negative frame margin, a
/// trajectory shorter than twice the margin plus the longest readout, and what simulate_imu
/// rejects (densities, gravity, biases).
template <class PoseSpline>
SimulatedCalibration<PoseSpline> simulate_calibration(const CalibrationSimulationOptions& options,
                                                      const PoseSpline& trajectory) {
  detail::check_calibration_simulation(options);
  TimeNs readout_ns = 0;
  for (const SimulatedCamera& camera : options.cameras) {
    readout_ns = std::max(readout_ns, TimeNs(std::llround(camera.line_delay_s * (camera.intrinsics.height - 1) * 1e9)));
  }
  const TimeNs first = trajectory.t_min_ns() + options.frame_margin_ns;
  const TimeNs last = trajectory.t_max_ns() - options.frame_margin_ns - readout_ns;
  if (last < first) {
    throw InvalidArgument("calibration simulation: the trajectory [" + std::to_string(trajectory.t_min_ns()) + ", " +
                          std::to_string(trajectory.t_max_ns()) + "] ns is shorter than twice frame_margin_ns = " +
                          std::to_string(options.frame_margin_ns) + " ns plus the readout " +
                          std::to_string(readout_ns) + " ns");
  }

  SimulatedCalibration<PoseSpline> out{.frames = {}, .ideal_frames = {}, .exposure_times_ns = {},
                                       .imu = simulate_imu(trajectory, options.imu), .trajectory = trajectory,
                                       .cameras = options.cameras, .gravity = options.imu.gravity};
  out.exposure_times_ns = sample_grid(first, last, options.camera_rate_hz, "camera rate");

  const calibration::CalibrationTarget& target = options.target;
  const int corner_count = target.corner_count();
  std::vector<Eigen::Vector3d> corners_t(static_cast<std::size_t>(corner_count));
  for (int j = 0; j < corner_count; ++j) corners_t[std::size_t(j)] = target.corner_position(j);
  // ⌈fraction · count⌉, at least 1; the 1e-9 keeps a product like 0.3 · 10 = 3.0000000000000004 at 3.
  const auto needed = static_cast<std::size_t>(
      std::max(1.0, std::ceil(options.min_visible_fraction * static_cast<double>(corner_count) - 1e-9)));
  const double min_cos_view = std::cos(options.max_view_angle_rad);

  struct Kept {
    io::CornerFrame noisy, ideal;
  };
  std::vector<Kept> kept;
  for (std::size_t c = 0; c < options.cameras.size(); ++c) {
    const SimulatedCamera& camera = options.cameras[c];
    GaussianNoise pixel_noise(stream_seed(options.seed, 30 + c));
    visit_camera_model(camera.intrinsics.kind, [&]<class Model>() {
      const auto parameters = camera.intrinsics.template fixed_size_parameters<Model>();
      // T_c_w at an IMU time, the last one kept (a global shutter's frame needs one evaluation).
      TimeNs cached_t = 0;
      SE3d cached_T_c_w;
      bool cached = false;
      const auto camera_from_world = [&](TimeNs t) -> const SE3d& {
        if (!cached || t != cached_t) {
          const PoseKinematics<double> pose = pose_kinematics<kValue>(trajectory, t);
          cached_T_c_w = camera.T_c_i * SE3d(pose.rotation, pose.position).inverse();
          cached_t = t;
          cached = true;
        }
        return cached_T_c_w;
      };
      // The pattern faces +z: the camera must be above the board, its optical axis within the
      // limit of −z.
      const auto view_allowed = [&](const SE3d& T_c_w) {
        const SO3d R_w_c = T_c_w.rotation().inverse();
        const Eigen::Vector3d centre_w = -R_w_c.act(T_c_w.translation());
        return centre_w.z() > 0.0 && -R_w_c.act(Eigen::Vector3d::UnitZ()).z() >= min_cos_view;
      };
      const double max_row = camera.intrinsics.height - 1.0;
      for (const TimeNs t_imu : out.exposure_times_ns) {
        Kept frame{{t_imu - camera.time_offset_ns, int(c), {}}, {t_imu - camera.time_offset_ns, int(c), {}}};
        const bool frame_allowed = view_allowed(camera_from_world(t_imu));
        if (camera.line_delay_s == 0.0 && !frame_allowed) continue;
        for (int j = 0; j < corner_count; ++j) {
          // The row time t_imu + llround(v·δ·1e9) and the row v, solved together (δ = 0: one step).
          TimeNs offset = 0;
          Eigen::Vector2d pixel;
          bool seen = false;
          for (int step = 0; step < 10; ++step) {
            const SE3d& T_c_w = camera_from_world(t_imu + offset);
            if (!(offset == 0 ? frame_allowed : view_allowed(T_c_w)) ||
                !Model::project(parameters, Eigen::Vector3d(T_c_w.act(corners_t[std::size_t(j)])), &pixel)) {
              break;
            }
            const TimeNs next = std::llround(std::clamp(pixel.y(), 0.0, max_row) * camera.line_delay_s * 1e9);
            if (next == offset) {
              seen = true;
              break;
            }
            offset = next;
          }
          if (!seen || !detail::inside_image(pixel, camera.intrinsics)) continue;
          const double nu = pixel_noise.standard_normal(), nv = pixel_noise.standard_normal();
          const Eigen::Vector2d noisy = pixel + options.pixel_sigma_px * Eigen::Vector2d(nu, nv);
          if (!detail::inside_image(noisy, camera.intrinsics)) continue;
          frame.noisy.corners.push_back({j, noisy});
          frame.ideal.corners.push_back({j, pixel});
        }
        if (frame.noisy.corners.size() >= needed) kept.push_back(std::move(frame));
      }
    });
  }
  std::sort(kept.begin(), kept.end(), [](const Kept& a, const Kept& b) {
    return a.noisy.t_ns != b.noisy.t_ns ? a.noisy.t_ns < b.noisy.t_ns : a.noisy.camera < b.noisy.camera;
  });
  out.frames.reserve(kept.size());
  out.ideal_frames.reserve(kept.size());
  for (Kept& frame : kept) {
    out.frames.push_back(std::move(frame.noisy));
    out.ideal_frames.push_back(std::move(frame.ideal));
  }
  return out;
}

/// Simulates the recording along calibration_trajectory<K>(options.motion), a split spline.
template <int K = 4>
SimulatedCalibration<SplitSpline<K>> simulate_calibration(const CalibrationSimulationOptions& options) {
  detail::check_calibration_simulation(options);
  return simulate_calibration(options, calibration_trajectory<K>(options.motion));
}

}  // namespace liespline::simulation
