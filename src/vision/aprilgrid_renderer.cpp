#include "liespline/vision/aprilgrid_renderer.hpp"

#include <cmath>
#include <string>

#include "liespline/vision/aprilgrid_pattern.hpp"

namespace liespline::vision {

namespace {

constexpr int kMaxSupersampling = 16;

void check_options(const AprilGridRenderOptions& options) {
  if (options.supersampling < 1 || options.supersampling > kMaxSupersampling) {
    throw InvalidArgument("render supersampling " + std::to_string(options.supersampling) +
                          " is invalid; it must be in [1, " + std::to_string(kMaxSupersampling) + "]");
  }
}

void check_pose(const SE3d& T_c_t) {
  if (!T_c_t.matrix().allFinite()) throw InvalidArgument("render pose T_c_t is not finite; it must be a finite pose");
}

}  // namespace

GrayImage render_aprilgrid(const CameraIntrinsics& camera, const calibration::CalibrationTarget& target,
                           const SE3d& T_c_t, const AprilGridRenderOptions& options) {
  const auto* grid = std::get_if<calibration::AprilGrid>(&target.geometry());
  if (grid == nullptr) throw InvalidArgument("render_aprilgrid needs an aprilgrid target; this target is a checkerboard");
  camera.check();
  check_options(options);
  check_pose(T_c_t);
  const AprilGridPattern pattern(*grid, options.white_margin_tags * grid->tag_size_m, options.hidden_tags);

  // Rays in the target frame: from the camera centre o along R_t_c·bearing.
  const SE3d T_t_c = T_c_t.inverse();
  const Eigen::Matrix3d R_t_c = T_t_c.rotation().matrix();
  const Eigen::Vector3d origin = T_t_c.translation();
  const bool sees_front = origin.z() > 0.0;  // the printed side faces +z

  const int s = options.supersampling;
  const double sample_count = double(s) * s;
  GrayImage image(camera.width, camera.height, options.background);
  // One dispatch to the model, then its fixed-size unproject in the loop (no per-sample checks).
  visit_camera_model(camera.kind, [&]<class Model>() {
    const auto parameters = camera.fixed_size_parameters<Model>();
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        double sum = 0.0;
        for (int a = 0; a < s; ++a) {
          for (int b = 0; b < s; ++b) {
            // Sample centres spread evenly over [u − 0.5, u + 0.5] × [v − 0.5, v + 0.5].
            const Eigen::Vector2d pixel(u + (b + 0.5) / s - 0.5, v + (a + 0.5) / s - 0.5);
            Eigen::Vector3d bearing;
            double shade = options.background;
            if (Model::unproject(parameters, pixel, &bearing)) {
              const Eigen::Vector3d direction = R_t_c * bearing;
              const double distance = -origin.z() / direction.z();
              if (std::isfinite(distance) && distance > 0.0) {
                const Eigen::Vector3d hit = origin + distance * direction;
                BoardShade seen = pattern.shade_at(hit.x(), hit.y());
                // From behind, the paper's blank back stands where the board is.
                if (!sees_front && seen != BoardShade::kOffBoard) seen = BoardShade::kWhite;
                if (seen == BoardShade::kBlack) shade = options.black;
                if (seen == BoardShade::kWhite) shade = options.white;
              }
            }
            sum += shade;
          }
        }
        image.at(u, v) = std::uint8_t(std::lround(sum / sample_count));
      }
    }
  });
  return image;
}

}  // namespace liespline::vision
