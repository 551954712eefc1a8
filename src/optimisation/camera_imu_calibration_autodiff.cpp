// The camera–IMU calibration's solve with JacobianMode::kAutodiff (camera_imu_problem.hpp,
// frame_autodiff_blocks.hpp): ceres::Jet through the same residuals as the analytic solve, for
// both trajectory models and every camera model. A unit of its own: the Jet instantiations are
// as heavy to compile as the analytic ones in camera_imu_calibration.cpp, and in two units the
// two build in parallel.

#include "camera_imu_problem.hpp"
#include "frame_autodiff_blocks.hpp"
#include "liespline/optimisation/residuals/pose_models.hpp"

namespace liespline::fitting {

void solve_calibration_by_autodiff(const CameraImuCalibrationInput& input, const CameraImuCalibrationOptions& options,
                                   CalibrationStart& start, CameraImuCalibrationResult& result) {
  constexpr int K = kCalibrationOrder;
  const FrameAutodiffBlocks costs{options.huber_scale};  // the problem's Huber loss, applied inside each frame
  if (start.x.se3) solve_calibration<SE3PoseModel<K>>(input, options, start, costs, result);
  else solve_calibration<SplitPoseModel<K>>(input, options, start, costs, result);
}

}  // namespace liespline::fitting
