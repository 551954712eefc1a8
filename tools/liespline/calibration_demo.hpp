#pragma once
// `liespline demo --calibration`: the camera–IMU calibration end to end on a simulated stereo
// recording, no input files and nothing written but the report (and --plot's figures). The chain
// `simulate --calibration --render`, `detect`, `calibrate` runs in memory:
//
//  1. simulate a short recording of the TUM-VI-like stereo rig (two 512 × 512 double-sphere
//     cameras, calibration_recording.hpp) waving over the default AprilGrid, with the IMU;
//  2. render every exposure with pixel noise (rendered_recording.hpp), threaded;
//  3. detect the AprilGrid in every image (image_detection.hpp), threaded: frames/s, and the
//     corners against the exact projections (RMS px, ids more than 1 px off);
//  4. calibrate (camera_imu_calibration.hpp) with analytic Jacobians (with the posterior σ), and
//     again with autodiff (JacobianMode::kAutodiff), from the same start;
//  5. report per camera the truth against the estimate (T_c_i translation [mm], rotation [deg],
//     τ_c [ms], each with its σ and the error in σ), the reprojection RMS, the solve times, the
//     speed-up (autodiff / analytic solve time, measured in this run) and whether both solves
//     reached the same calibration.
//
// Its truth is known, so a failed recovery is an error: an estimate beyond 3σ of the truth, a
// calibration warning, a solve that did not converge, the two solves disagreeing or a corner
// detected under a wrong id make the run exit with status 1 (after the full report).

#include <cstdint>
#include <optional>
#include <string>

namespace liespline::cli {

/// The recording's length by default [s]: with 10 frames/s of two cameras, the whole run (the
/// autodiff solve the largest part) takes well under a minute on two cores.
inline constexpr double kCalibrationDemoDurationS = 6.0;

struct CalibrationDemoOptions {
  double duration_s = kCalibrationDemoDurationS;
  std::uint64_t seed = 1;
  int threads = 1;  ///< rendering and detection workers, Ceres threads of both solves
  std::optional<std::string> plot_dir;
  bool json = false;
};

/// The --help text of the calibration demo: its settings and when it fails.
std::string calibration_demo_footer();

/// Runs the demo and prints its report (text or JSON) on stdout. Usage errors (exit status 2) for
/// a duration without exposures; liespline::Error (exit status 1) after the report when the
/// truth was not recovered, naming why.
void run_calibration_demo(const CalibrationDemoOptions& options);

}  // namespace liespline::cli
