#include "liespline/vision/aprilgrid_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "liespline/vision/aprilgrid_pattern.hpp"

namespace liespline::vision {

namespace {

constexpr int kMaxSupersampling = 16;

void check_options(const AprilGridRenderOptions& options) {
  if (!(std::isfinite(options.noise_sigma) && options.noise_sigma >= 0.0)) {
    std::ostringstream message;
    message << "render noise_sigma " << options.noise_sigma << " is invalid; it must be finite and >= 0";
    throw InvalidArgument(message.str());
  }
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
  GrayImage image(camera.width, camera.height, options.background);
  // One dispatch to the model, then its fixed-size unproject in the loops (no per-sample checks).
  visit_camera_model(camera.kind, [&]<class Model>() {
    const auto parameters = camera.fixed_size_parameters<Model>();
    const auto level_at = [&](double u, double v) -> std::uint8_t {
      Eigen::Vector3d bearing;
      if (!Model::unproject(parameters, Eigen::Vector2d(u, v), &bearing)) return options.background;
      const Eigen::Vector3d direction = R_t_c * bearing;
      const double distance = -origin.z() / direction.z();
      if (!(std::isfinite(distance) && distance > 0.0)) return options.background;
      const Eigen::Vector3d hit = origin + distance * direction;
      BoardShade seen = pattern.shade_at(hit.x(), hit.y());
      // From behind, the paper's blank back stands where the board is.
      if (!sees_front && seen != BoardShade::kOffBoard) seen = BoardShade::kWhite;
      if (seen == BoardShade::kBlack) return options.black;
      if (seen == BoardShade::kWhite) return options.white;
      return options.background;
    };
    // The pixels' corners first: a pixel whose four corners see the same level is taken as
    // uniform, so only pixels on an edge are supersampled (4-8 times fewer unprojections, which
    // dominate: an iterative undistortion each, 30 iterations where it fails beyond a fisheye's
    // field of view). What this loses is a feature thinner than a pixel passing between all four
    // corners: far below what a detector can decode.
    // Only pixels within the box around the board's image can see it (the others see background):
    // the box of its outline's projections, 64 per side, widened by 2 px for the curvature between
    // them. When part of the outline cannot be projected (behind the camera, outside the model's
    // domain) every pixel is cast.
    int u_begin = 0, u_end = camera.width, v_begin = 0, v_end = camera.height;
    {
      const AprilGridPattern::Bounds board = pattern.bounds();
      constexpr int kOutlineSamples = 64;
      Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector2d high = -low;
      bool outline_projects = true;
      for (int side = 0; side < 4 && outline_projects; ++side) {
        for (int k = 0; k < kOutlineSamples && outline_projects; ++k) {
          const double t = double(k) / kOutlineSamples;
          const double x = side == 0 ? board.x_min + t * (board.x_max - board.x_min)
                           : side == 1 ? board.x_max
                           : side == 2 ? board.x_max - t * (board.x_max - board.x_min)
                                       : board.x_min;
          const double y = side == 0 ? board.y_min
                           : side == 1 ? board.y_min + t * (board.y_max - board.y_min)
                           : side == 2 ? board.y_max
                                       : board.y_max - t * (board.y_max - board.y_min);
          Eigen::Vector2d pixel;
          outline_projects = Model::project(parameters, Eigen::Vector3d(T_c_t * Eigen::Vector3d(x, y, 0.0)), &pixel);
          low = low.cwiseMin(pixel);
          high = high.cwiseMax(pixel);
        }
      }
      if (outline_projects) {
        const auto clamp_to = [](double value, int size) { return int(std::clamp(value, 0.0, double(size))); };
        u_begin = clamp_to(std::floor(low.x()) - 2.0, camera.width);
        u_end = clamp_to(std::ceil(high.x()) + 3.0, camera.width);
        v_begin = clamp_to(std::floor(low.y()) - 2.0, camera.height);
        v_end = clamp_to(std::ceil(high.y()) + 3.0, camera.height);
      }
    }
    const int corner_cols = camera.width + 1;
    std::vector<std::uint8_t> corner_levels(std::size_t(corner_cols) * std::size_t(camera.height + 1));
    for (int v = v_begin; v <= v_end && v_end > v_begin; ++v) {
      for (int u = u_begin; u <= u_end && u_end > u_begin; ++u) {
        corner_levels[std::size_t(v) * std::size_t(corner_cols) + std::size_t(u)] = level_at(u - 0.5, v - 0.5);
      }
    }
    for (int v = v_begin; v < v_end; ++v) {
      for (int u = u_begin; u < u_end; ++u) {
        const std::size_t top_left = std::size_t(v) * std::size_t(corner_cols) + std::size_t(u);
        const std::uint8_t level = corner_levels[top_left];
        if (corner_levels[top_left + 1] == level && corner_levels[top_left + std::size_t(corner_cols)] == level &&
            corner_levels[top_left + std::size_t(corner_cols) + 1] == level) {
          image.at(u, v) = level;
          continue;
        }
        double sum = 0.0;
        for (int a = 0; a < s; ++a) {
          for (int b = 0; b < s; ++b) {
            // Sample centres spread evenly over [u − 0.5, u + 0.5] × [v − 0.5, v + 0.5].
            sum += level_at(u + (b + 0.5) / s - 0.5, v + (a + 0.5) / s - 0.5);
          }
        }
        image.at(u, v) = std::uint8_t(std::lround(sum / (double(s) * s)));
      }
    }
  });
  if (options.noise_sigma > 0.0) {
    std::mt19937_64 generator(options.noise_seed);
    std::normal_distribution<double> noise(0.0, options.noise_sigma);
    for (std::uint8_t& pixel : image.pixels) {
      pixel = std::uint8_t(std::clamp(std::lround(pixel + noise(generator)), 0L, 255L));
    }
  }
  return image;
}

}  // namespace liespline::vision
