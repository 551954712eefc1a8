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
constexpr int kMaxSubExposures = 256;

/// "render <name> <value> is invalid; it must be <range>" for a value outside its range.
void require(bool valid, const char* name, double value, const char* range) {
  if (valid) return;
  std::ostringstream message;
  message.precision(12);
  message << "render " << name << " " << value << " is invalid; it must be " << range;
  throw InvalidArgument(message.str());
}

void check_options(const AprilGridRenderOptions& options) {
  require(std::isfinite(options.noise_sigma) && options.noise_sigma >= 0.0, "noise_sigma", options.noise_sigma,
          "finite and >= 0");
  require(options.vignetting >= 0.0 && options.vignetting <= 1.0, "vignetting", options.vignetting, "in [0, 1]");
  if (options.supersampling < 1 || options.supersampling > kMaxSupersampling) {
    throw InvalidArgument("render supersampling " + std::to_string(options.supersampling) +
                          " is invalid; it must be in [1, " + std::to_string(kMaxSupersampling) + "]");
  }
}

void check_exposure(const AprilGridExposure& exposure) {
  require(std::isfinite(exposure.exposure_time_s) && exposure.exposure_time_s >= 0.0, "exposure_time_s",
          exposure.exposure_time_s, "finite and >= 0 [s]");
  require(std::isfinite(exposure.line_delay_s) && exposure.line_delay_s >= 0.0, "line_delay_s",
          exposure.line_delay_s, "finite and >= 0 [s/row]");
  if (exposure.sub_exposures < 1 || exposure.sub_exposures > kMaxSubExposures) {
    throw InvalidArgument("render sub_exposures " + std::to_string(exposure.sub_exposures) +
                          " is invalid; it must be in [1, " + std::to_string(kMaxSubExposures) + "]");
  }
}

void check_pose(const SE3d& T_c_t) {
  if (!T_c_t.matrix().allFinite()) throw InvalidArgument("render pose T_c_t is not finite; it must be a finite pose");
}

const calibration::AprilGrid& aprilgrid_of(const calibration::CalibrationTarget& target) {
  const auto* grid = std::get_if<calibration::AprilGrid>(&target.geometry());
  if (grid == nullptr) throw InvalidArgument("render_aprilgrid needs an aprilgrid target; this target is a checkerboard");
  return *grid;
}

/// Draws sharp images of the board through one camera model, a band of rows at a time, each band
/// at its own pose; hands every pixel it draws to a sink (the pixels it does not visit see the
/// background): `sink.uniform(u, v, level)` for a pixel whose four corners see one level, and
/// `sink.supersampled(u, v, sum)` with the sum of the S × S samples' levels of a pixel on an edge.
template <class Model>
class BandDrawer {
 public:
  BandDrawer(const CameraIntrinsics& camera, const AprilGridPattern& pattern, const AprilGridRenderOptions& options)
      : camera_(camera), parameters_(camera.fixed_size_parameters<Model>()), pattern_(pattern), options_(options) {}

  template <class Sink>
  void draw(const SE3d& T_c_t, int row_begin, int row_end, Sink& sink) {
    check_pose(T_c_t);
    int u_begin = 0, u_end = camera_.width, v_begin = row_begin, v_end = row_end;
    clip_to_board(T_c_t, &u_begin, &u_end, &v_begin, &v_end);
    if (u_end <= u_begin || v_end <= v_begin) return;

    // Rays in the target frame: from the camera centre o along R_t_c·bearing.
    const SE3d T_t_c = T_c_t.inverse();
    const Eigen::Matrix3d R_t_c = T_t_c.rotation().matrix();
    const Eigen::Vector3d origin = T_t_c.translation();
    const bool sees_front = origin.z() > 0.0;  // the printed side faces +z
    const auto level_at = [&](double u, double v) -> std::uint8_t {
      Eigen::Vector3d bearing;
      if (!Model::unproject(parameters_, Eigen::Vector2d(u, v), &bearing)) return options_.background;
      const Eigen::Vector3d direction = R_t_c * bearing;
      const double distance = -origin.z() / direction.z();
      if (!(std::isfinite(distance) && distance > 0.0)) return options_.background;
      const Eigen::Vector3d hit = origin + distance * direction;
      BoardShade seen = pattern_.shade_at(hit.x(), hit.y());
      // From behind, the paper's blank back stands where the board is.
      if (!sees_front && seen != BoardShade::kOffBoard) seen = BoardShade::kWhite;
      if (seen == BoardShade::kBlack) return options_.black;
      if (seen == BoardShade::kWhite) return options_.white;
      return options_.background;
    };
    // The pixels' corners first: a pixel whose four corners see the same level is taken as
    // uniform, so only pixels on an edge are supersampled (4-8 times fewer unprojections, which
    // dominate: an iterative undistortion each, 30 iterations where it fails beyond a fisheye's
    // field of view). What this loses is a feature thinner than a pixel passing between all four
    // corners: far below what a detector can decode. The corners are cast at this band's pose,
    // the bottom ones of a band too (a rolling shutter's next row sees them at its own pose).
    const int corner_cols = u_end - u_begin + 1;
    corner_levels_.resize(std::size_t(corner_cols) * std::size_t(v_end - v_begin + 1));
    for (int v = v_begin; v <= v_end; ++v) {
      for (int u = u_begin; u <= u_end; ++u) {
        corner_levels_[std::size_t(v - v_begin) * std::size_t(corner_cols) + std::size_t(u - u_begin)] =
            level_at(u - 0.5, v - 0.5);
      }
    }
    const int s = options_.supersampling;
    for (int v = v_begin; v < v_end; ++v) {
      for (int u = u_begin; u < u_end; ++u) {
        const std::size_t top_left = std::size_t(v - v_begin) * std::size_t(corner_cols) + std::size_t(u - u_begin);
        const std::uint8_t level = corner_levels_[top_left];
        if (corner_levels_[top_left + 1] == level && corner_levels_[top_left + std::size_t(corner_cols)] == level &&
            corner_levels_[top_left + std::size_t(corner_cols) + 1] == level) {
          sink.uniform(u, v, level);
          continue;
        }
        int sum = 0;
        for (int a = 0; a < s; ++a) {
          for (int b = 0; b < s; ++b) {
            // Sample centres spread evenly over [u − 0.5, u + 0.5] × [v − 0.5, v + 0.5].
            sum += level_at(u + (b + 0.5) / s - 0.5, v + (a + 0.5) / s - 0.5);
          }
        }
        sink.supersampled(u, v, sum);
      }
    }
  }

 private:
  /// Narrows the pixel ranges to the box around the board's image at T_c_t (the other pixels
  /// see background): the box of its outline's projections, 64 per side, widened by 2 px for the
  /// curvature between them. When part of the outline cannot be projected (behind the camera,
  /// outside the model's domain) the ranges stay as they are.
  void clip_to_board(const SE3d& T_c_t, int* u_begin, int* u_end, int* v_begin, int* v_end) const {
    const AprilGridPattern::Bounds board = pattern_.bounds();
    constexpr int kOutlineSamples = 64;
    Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d high = -low;
    for (int side = 0; side < 4; ++side) {
      for (int k = 0; k < kOutlineSamples; ++k) {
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
        if (!Model::project(parameters_, Eigen::Vector3d(T_c_t * Eigen::Vector3d(x, y, 0.0)), &pixel)) return;
        low = low.cwiseMin(pixel);
        high = high.cwiseMax(pixel);
      }
    }
    // Clamped into the ranges given (the whole image's columns, the band's rows).
    const int u_low = *u_begin, u_high = *u_end, v_low = *v_begin, v_high = *v_end;
    const auto clamp_to = [](double value, int begin, int end) { return int(std::clamp(value, double(begin), double(end))); };
    *u_begin = clamp_to(std::floor(low.x()) - 2.0, u_low, u_high);
    *u_end = clamp_to(std::ceil(high.x()) + 3.0, u_low, u_high);
    *v_begin = clamp_to(std::floor(low.y()) - 2.0, v_low, v_high);
    *v_end = clamp_to(std::ceil(high.y()) + 3.0, v_low, v_high);
  }

  const CameraIntrinsics& camera_;
  typename Model::template Parameters<double> parameters_;
  const AprilGridPattern& pattern_;
  const AprilGridRenderOptions& options_;
  std::vector<std::uint8_t> corner_levels_;  ///< (u_end − u_begin + 1) × (v_end − v_begin + 1), reused
};

/// One sharp image: each pixel its level, the mean of its samples rounded.
struct SharpImage {
  GrayImage& image;
  int samples;  ///< S²
  void uniform(int u, int v, std::uint8_t level) { image.at(u, v) = level; }
  void supersampled(int u, int v, int sum) { image.at(u, v) = std::uint8_t(std::lround(double(sum) / samples)); }
};

/// The sum over sub-exposures, per pixel, of its samples' levels minus the background (so that
/// the pixels a sub-exposure does not visit, which see the background, add nothing).
struct ExposureSum {
  int width;
  int background;
  int samples;  ///< S²
  std::vector<std::int32_t> excess;
  void uniform(int u, int v, std::uint8_t level) { at(u, v) += (int(level) - background) * samples; }
  void supersampled(int u, int v, int sum) { at(u, v) += sum - background * samples; }
  std::int32_t& at(int u, int v) { return excess[std::size_t(v) * std::size_t(width) + std::size_t(u)]; }

  /// The mean over `sub_exposures` images, rounded once: from the integer total of the samples, so
  /// that N equal sub-exposures give exactly the sharp image's level.
  void write_mean(int sub_exposures, GrayImage& image) const {
    const std::int64_t count = std::int64_t(samples) * sub_exposures;
    for (std::size_t i = 0; i < excess.size(); ++i) {
      const std::int64_t total = excess[i] + std::int64_t(background) * count;
      image.pixels[i] = std::uint8_t(std::lround(double(total) / double(count)));
    }
  }
};

/// The vignetting's factor and the noise on every pixel, in that order, rounded and clipped once.
void apply_vignetting_and_noise(const AprilGridRenderOptions& options, GrayImage& image) {
  if (options.vignetting == 0.0 && options.noise_sigma == 0.0) return;
  const double cu = 0.5 * (image.width - 1), cv = 0.5 * (image.height - 1);
  const double corner_radius_squared = std::max(cu * cu + cv * cv, 1.0);  // a 1 × 1 image has no falloff
  std::mt19937_64 generator(options.noise_seed);
  std::normal_distribution<double> noise(0.0, options.noise_sigma);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      double level = image.at(u, v);
      if (options.vignetting > 0.0) {
        const double rho_squared = ((u - cu) * (u - cu) + (v - cv) * (v - cv)) / corner_radius_squared;
        level *= 1.0 - options.vignetting * rho_squared;
      }
      if (options.noise_sigma > 0.0) level += noise(generator);
      image.at(u, v) = std::uint8_t(std::clamp(std::lround(level), 0L, 255L));
    }
  }
}

/// Runs `draw(drawer)` with the BandDrawer of the camera's model (one dispatch, then its
/// fixed-size unproject in the loops).
template <class Draw>
void with_band_drawer(const CameraIntrinsics& camera, const AprilGridPattern& pattern,
                      const AprilGridRenderOptions& options, Draw&& draw) {
  visit_camera_model(camera.kind, [&]<class Model>() {
    BandDrawer<Model> drawer(camera, pattern, options);
    draw(drawer);
  });
}

}  // namespace

GrayImage render_aprilgrid(const CameraIntrinsics& camera, const calibration::CalibrationTarget& target,
                           const SE3d& T_c_t, const AprilGridRenderOptions& options) {
  const calibration::AprilGrid& grid = aprilgrid_of(target);
  camera.check();
  check_options(options);
  check_pose(T_c_t);
  const AprilGridPattern pattern(grid, options.white_margin_tags * grid.tag_size_m, options.hidden_tags);
  GrayImage image(camera.width, camera.height, options.background);
  SharpImage sink{image, options.supersampling * options.supersampling};
  with_band_drawer(camera, pattern, options, [&](auto& drawer) { drawer.draw(T_c_t, 0, camera.height, sink); });
  apply_vignetting_and_noise(options, image);
  return image;
}

GrayImage render_aprilgrid(const CameraIntrinsics& camera, const calibration::CalibrationTarget& target,
                           const PoseAtTime& T_c_t_at, const AprilGridExposure& exposure,
                           const AprilGridRenderOptions& options) {
  const calibration::AprilGrid& grid = aprilgrid_of(target);
  camera.check();
  check_options(options);
  check_exposure(exposure);
  if (exposure.exposure_time_s == 0.0 && exposure.line_delay_s == 0.0) {
    return render_aprilgrid(camera, target, T_c_t_at(0.0), options);
  }
  const AprilGridPattern pattern(grid, options.white_margin_tags * grid.tag_size_m, options.hidden_tags);
  const int sub_exposures = exposure.exposure_time_s > 0.0 ? exposure.sub_exposures : 1;
  // τ_{r,k} − r·δ: the stratified midpoints of [−e/2, e/2].
  std::vector<double> offsets_s(std::size_t(sub_exposures), 0.0);
  for (int k = 0; k < sub_exposures; ++k) {
    offsets_s[std::size_t(k)] = exposure.exposure_time_s * ((k + 0.5) / sub_exposures - 0.5);
  }
  const int samples = options.supersampling * options.supersampling;
  ExposureSum sum{camera.width, options.background, samples,
                  std::vector<std::int32_t>(std::size_t(camera.width) * std::size_t(camera.height), 0)};
  with_band_drawer(camera, pattern, options, [&](auto& drawer) {
    if (exposure.line_delay_s == 0.0) {
      for (const double offset : offsets_s) drawer.draw(T_c_t_at(offset), 0, camera.height, sum);
      return;
    }
    for (int row = 0; row < camera.height; ++row) {
      for (const double offset : offsets_s) drawer.draw(T_c_t_at(row * exposure.line_delay_s + offset), row, row + 1, sum);
    }
  });
  GrayImage image(camera.width, camera.height);
  sum.write_mean(sub_exposures, image);
  apply_vignetting_and_noise(options, image);
  return image;
}

}  // namespace liespline::vision
