// The vision layer from the installed package: a 6 × 6 AprilGrid rendered through a pinhole
// camera, detected, and the detected corners compared with the exact projections. Exits non-zero
// unless every corner is found, with an RMS below half a pixel: a check that the installed
// library works, not of its accuracy (test_vision_aprilgrid measures that per camera model; this
// view gives 0.12 px).

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>

#include <liespline/calibration/calibration_target.hpp>
#include <liespline/vision/aprilgrid_detector.hpp>
#include <liespline/vision/aprilgrid_renderer.hpp>

using namespace liespline;

int main() {
  const calibration::CalibrationTarget target(calibration::AprilGrid{6, 6, 0.088, 0.3});
  const CameraIntrinsics camera{CameraModelKind::kPinhole, {400.0, 400.0, 319.5, 239.5}, 640, 480};
  // The camera 0.9 m above the printed side (+z), looking down at the board's centre at 0.2 rad
  // from its normal.
  const SE3d T_t_c(SO3d::exp(Eigen::Vector3d(std::numbers::pi - 0.2, 0.0, 0.0)),
                   target.centre() + Eigen::Vector3d(0.05, 0.18, 0.9));
  const SE3d T_c_t = T_t_c.inverse();
  const vision::GrayImage image = vision::render_aprilgrid(camera, target, T_c_t);
  vision::AprilGridDetector detector(target);
  const vision::AprilGridDetection detection = detector.detect(image, camera);
  double sum_squared = 0.0;
  for (const io::CornerPixel& corner : detection.corners) {
    Eigen::Vector2d exact;
    camera.project(T_c_t * target.corner_position(corner.corner_id), &exact);
    sum_squared += (corner.pixel - exact).squaredNorm();
  }
  const std::size_t found = detection.corners.size();
  const double rms = found ? std::sqrt(sum_squared / double(found)) : 0.0;
  std::cout << found << " of " << target.corner_count() << " corners detected, RMS " << rms << " px\n";
  return found == std::size_t(target.corner_count()) && rms < 0.5 ? EXIT_SUCCESS : EXIT_FAILURE;
}
