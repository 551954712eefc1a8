#include "liespline/vision/aprilgrid_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

#include "liespline/vision/image_noise.hpp"

namespace liespline::vision {

namespace {

// The two-cell border: the tag's outer black edge spans 10 cells instead of 8, and every data
// bit sits one cell further from it.
constexpr int kBorderWidening = 1;
// Bit errors the decoding table corrects: 1 keeps the table small (587 × 37 entries) and a
// misread id rarer; the homography check catches what slips through.
constexpr int kCorrectedBits = 1;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The threshold contrast from the noise (aprilgrid_detector.hpp says why): ⌈6σ̂⌉, not below
// libapriltag's own default 5, and not above 40, so that an image whose noise is overestimated
// still keeps tags of 1/6 of the grey range.
constexpr double kNoiseRangeFactor = 6.0;
constexpr int kMinThresholdContrast = 5;
constexpr int kMaxThresholdContrast = 40;

void check_options(const AprilGridDetectionOptions& options) {
  const auto fail = [](const std::string& what) { throw InvalidArgument(what); };
  if (options.min_tags < 1) fail("detection min_tags " + std::to_string(options.min_tags) + " is invalid; it must be >= 1");
  const auto require = [&](double value, bool valid, const char* name, const char* rule) {
    if (!valid) {
      std::ostringstream message;
      message << "detection " << name << " " << value << " is invalid; it must be " << rule;
      fail(message.str());
    }
  };
  require(options.min_border_distance_px,
          std::isfinite(options.min_border_distance_px) && options.min_border_distance_px >= 0.0,
          "min_border_distance_px", "finite and >= 0");
  require(options.max_homography_rms_px,
          std::isfinite(options.max_homography_rms_px) && options.max_homography_rms_px > 0.0,
          "max_homography_rms_px", "finite and > 0");
  require(options.min_subpixel_half_window_px, options.min_subpixel_half_window_px >= 1,
          "min_subpixel_half_window_px", ">= 1");
  require(options.max_subpixel_half_window_px,
          options.max_subpixel_half_window_px >= options.min_subpixel_half_window_px,
          "max_subpixel_half_window_px", ">= min_subpixel_half_window_px");
  require(options.max_subpixel_displacement_px,
          std::isfinite(options.max_subpixel_displacement_px) && options.max_subpixel_displacement_px > 0.0,
          "max_subpixel_displacement_px", "finite and > 0");
  require(options.max_corner_residual_px,
          std::isfinite(options.max_corner_residual_px) && options.max_corner_residual_px > 0.0,
          "max_corner_residual_px", "finite and > 0");
  require(options.quad_decimate, std::isfinite(options.quad_decimate) && options.quad_decimate >= 1.0,
          "quad_decimate", "finite and >= 1");
  if (options.min_white_black_diff) {
    require(*options.min_white_black_diff, *options.min_white_black_diff >= 0 && *options.min_white_black_diff <= 255,
            "min_white_black_diff", "in [0, 255]");
  }
}

struct DecodedTag {
  int id = 0;
  std::array<cv::Point2f, 4> corners;  // in the order of CalibrationTarget::tag_corners
};

/// Hartley normalisation of 2D points: the similarity taking their centroid to 0 and their mean
/// distance to √2.
Eigen::Matrix3d hartley_normalisation(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= double(points.size());
  double mean_distance = 0.0;
  for (const auto& p : points) mean_distance += (p - centroid).norm();
  mean_distance /= double(points.size());
  const double scale = mean_distance > 0.0 ? std::sqrt(2.0) / mean_distance : 1.0;
  Eigen::Matrix3d T;
  T << scale, 0.0, -scale * centroid.x(), 0.0, scale, -scale * centroid.y(), 0.0, 0.0, 1.0;
  return T;
}

/// H (up to scale) with rays[i] ∥ H·from[i], least squares on cross(ray, H·from) = 0: linear in
/// H's entries and valid for any ray direction (bearings at or past 90° included).
Eigen::Matrix3d fit_homography(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& rays) {
  Eigen::Matrix<double, 9, 9> normal = Eigen::Matrix<double, 9, 9>::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector3d& r = rays[i];
    Eigen::Matrix3d skew;
    skew << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
    Eigen::Matrix<double, 3, 9> H_times_p = Eigen::Matrix<double, 3, 9>::Zero();  // H·p = H_times_p · vec(H)
    for (int row = 0; row < 3; ++row) H_times_p.block<1, 3>(row, 3 * row) = from[i].transpose();
    const Eigen::Matrix<double, 3, 9> rows = skew * H_times_p;
    normal.noalias() += rows.transpose() * rows;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> solver(normal);
  const Eigen::Matrix<double, 9, 1> h = solver.eigenvectors().col(0);  // the smallest eigenvalue's
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  return H;
}

/// The pixel distance between each corner and the homography's prediction of it (infinite where
/// a corner cannot be unprojected or its prediction projected).
std::vector<double> homography_residuals_px(const std::vector<io::CornerPixel>& corners, const calibration::CalibrationTarget& target,
                         const std::optional<CameraIntrinsics>& camera) {
  std::vector<Eigen::Vector2d> plane(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) plane[i] = target.corner_position(corners[i].corner_id).head<2>();
  const Eigen::Matrix3d T_plane = hartley_normalisation(plane);
  std::vector<Eigen::Vector3d> from(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) from[i] = T_plane * plane[i].homogeneous();

  std::vector<Eigen::Vector3d> rays(corners.size());
  Eigen::Matrix3d T_pixels = Eigen::Matrix3d::Identity();
  if (camera) {
    for (std::size_t i = 0; i < corners.size(); ++i) {
      if (!camera->unproject(corners[i].pixel, &rays[i])) return std::vector<double>(corners.size(), kInfinity);
    }
  } else {
    std::vector<Eigen::Vector2d> pixels(corners.size());
    for (std::size_t i = 0; i < corners.size(); ++i) pixels[i] = corners[i].pixel;
    T_pixels = hartley_normalisation(pixels);
    for (std::size_t i = 0; i < corners.size(); ++i) rays[i] = T_pixels * pixels[i].homogeneous();
  }
  const Eigen::Matrix3d H = fit_homography(from, rays);
  const Eigen::Matrix3d T_pixels_inverse = T_pixels.inverse();
  std::vector<double> residuals(corners.size(), kInfinity);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    Eigen::Vector3d predicted = H * from[i];
    if (predicted.dot(rays[i]) < 0.0) predicted = -predicted;  // H's sign is arbitrary
    Eigen::Vector2d pixel;
    if (camera) {
      if (!camera->project(predicted, &pixel)) continue;
    } else {
      const Eigen::Vector3d p = T_pixels_inverse * predicted;
      pixel = p.hnormalized();
    }
    const double residual = (pixel - corners[i].pixel).norm();
    if (std::isfinite(residual)) residuals[i] = residual;
  }
  return residuals;
}

double root_mean_square(const std::vector<double>& values) {
  double sum_squares = 0.0;
  for (const double v : values) sum_squares += v * v;
  return values.empty() ? 0.0 : std::sqrt(sum_squares / double(values.size()));
}

}  // namespace

struct AprilGridDetector::Impl {
  calibration::CalibrationTarget target;
  AprilGridDetectionOptions options;
  apriltag_family_t* stock_family = nullptr;
  apriltag_family_t family{};  // the stock family with the widened border
  std::vector<std::uint32_t> bit_x, bit_y;
  apriltag_detector_t* detector = nullptr;
  cv::Mat brightening;  // the mid-tone lookup table (aprilgrid_detector.hpp says why)
  cv::Mat brightened;

  Impl(const calibration::CalibrationTarget& target_, const AprilGridDetectionOptions& options_)
      : target(target_), options(options_) {
    stock_family = tag36h11_create();
    if (target.tag_count() > int(stock_family->ncodes)) {
      const std::string message = "AprilGrid of " + std::to_string(target.tag_count()) +
                                  " tags is invalid for detection; tag36h11 has " +
                                  std::to_string(stock_family->ncodes) + " codes";
      tag36h11_destroy(stock_family);
      throw InvalidArgument(message);
    }
    family = *stock_family;
    family.impl = nullptr;
    bit_x.assign(stock_family->bit_x, stock_family->bit_x + stock_family->nbits);
    bit_y.assign(stock_family->bit_y, stock_family->bit_y + stock_family->nbits);
    for (std::uint32_t& x : bit_x) x += kBorderWidening;
    for (std::uint32_t& y : bit_y) y += kBorderWidening;
    family.bit_x = bit_x.data();
    family.bit_y = bit_y.data();
    family.width_at_border = stock_family->width_at_border + 2 * kBorderWidening;
    family.total_width = stock_family->total_width + 2 * kBorderWidening;
    detector = apriltag_detector_create();
    apriltag_detector_add_family_bits(detector, &family, kCorrectedBits);
    detector->nthreads = 1;  // parallel over images, not inside one
    detector->quad_decimate = float(options.quad_decimate);
    detector->refine_edges = true;
    brightening.create(1, 256, CV_8U);
    for (int v = 0; v < 256; ++v) brightening.at<std::uint8_t>(v) = cv::saturate_cast<std::uint8_t>(255.0 * std::sqrt(v / 255.0));
  }
  ~Impl() {
    apriltag_detector_destroy(detector);  // frees the family's decoding table too
    tag36h11_destroy(stock_family);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  std::vector<DecodedTag> decode(const cv::Mat& pixels, AprilGridDetection* detection);
  AprilGridDetection detect(const GrayImage& image, const std::optional<CameraIntrinsics>& camera);
};

std::vector<DecodedTag> AprilGridDetector::Impl::decode(const cv::Mat& pixels, AprilGridDetection* detection) {
  detector->qtp.min_white_black_diff = options.min_white_black_diff.value_or(
      std::clamp(int(std::ceil(kNoiseRangeFactor * detection->noise_sigma)), kMinThresholdContrast, kMaxThresholdContrast));
  cv::LUT(pixels, brightening, brightened);
  image_u8_t view{brightened.cols, brightened.rows, int(brightened.step[0]), brightened.data};
  zarray_t* found = apriltag_detector_detect(detector, &view);
  std::vector<DecodedTag> decoded;
  for (int k = 0; k < zarray_size(found); ++k) {
    apriltag_detection_t* tag = nullptr;
    zarray_get(found, k, &tag);
    DecodedTag entry{tag->id, {}};
    for (int c = 0; c < 4; ++c) {
      // libapriltag's pixel centres are at +0.5 of ours (aprilgrid_detector.hpp).
      entry.corners[std::size_t(c)] = cv::Point2f(float(tag->p[c][0] - 0.5), float(tag->p[c][1] - 0.5));
    }
    decoded.push_back(entry);
  }
  apriltag_detections_destroy(found);

  std::map<int, int> decodings_per_id;
  for (const DecodedTag& tag : decoded) ++decodings_per_id[tag.id];
  std::vector<DecodedTag> usable;
  const double d = options.min_border_distance_px;
  for (const DecodedTag& tag : decoded) {
    if (tag.id >= target.tag_count()) {
      ++detection->tags_outside_grid;
      continue;
    }
    if (decodings_per_id[tag.id] > 1) {
      ++detection->tags_seen_twice;
      continue;
    }
    // Distances to the image's edges at −0.5 and size − 0.5 (pixel centres at integers).
    const bool near_border = std::any_of(tag.corners.begin(), tag.corners.end(), [&](const cv::Point2f& p) {
      return p.x + 0.5 < d || pixels.cols - 0.5 - p.x < d || p.y + 0.5 < d || pixels.rows - 0.5 - p.y < d;
    });
    if (near_border) {
      ++detection->tags_near_border;
      continue;
    }
    usable.push_back(tag);
  }
  std::sort(usable.begin(), usable.end(), [](const DecodedTag& a, const DecodedTag& b) { return a.id < b.id; });
  return usable;
}

AprilGridDetection AprilGridDetector::Impl::detect(const GrayImage& image, const std::optional<CameraIntrinsics>& camera) {
  image.check();
  if (camera) {
    camera->check();
    if (camera->width != image.width || camera->height != image.height) {
      throw InvalidArgument("detect_aprilgrid: image of " + std::to_string(image.width) + " x " +
                            std::to_string(image.height) + " pixels does not match the camera's " +
                            std::to_string(camera->width) + " x " + std::to_string(camera->height));
    }
  }
  AprilGridDetection detection;
  const auto reject = [&](FrameRejection why, const std::string& message) {
    detection.corners.clear();
    detection.rejection = why;
    detection.why_rejected = message;
    return detection;
  };
  if (image.empty()) return reject(FrameRejection::kTooFewTags, "empty image: 0 tags found");

  // A header over our pixels: no copy (OpenCV and libapriltag only read them).
  const cv::Mat pixels(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  detection.noise_sigma = estimate_noise_sigma(image);
  const std::vector<DecodedTag> tags = decode(pixels, &detection);
  detection.tags_found = int(tags.size());
  if (detection.tags_found < options.min_tags) {
    return reject(FrameRejection::kTooFewTags, std::to_string(detection.tags_found) + " usable tags found; at least " +
                                                   std::to_string(options.min_tags) + " are needed");
  }

  // Sub-pixel refinement, per corner with a window inside its X-junction: the nearest other edges
  // are the inner edge of the two-cell border (0.2·tagSize away along the tag's edges) and the
  // corner square's far edges (tagSpacing·tagSize away). A foreshortened junction too narrow for
  // the smallest window leaves too few gradient pixels to place the corner: it is dropped.
  const auto& grid = std::get<calibration::AprilGrid>(target.geometry());
  const double free_fraction = 0.75 * std::min(0.2, grid.tag_spacing);
  for (const DecodedTag& tag : tags) {
    const std::array<int, 4> corner_ids = target.tag_corners(tag.id);
    for (std::size_t k = 0; k < 4; ++k) {
      const cv::Point2f& corner = tag.corners[k];
      const double along_edges = std::min(cv::norm(tag.corners[(k + 1) % 4] - corner), cv::norm(tag.corners[(k + 3) % 4] - corner));
      const int half_window = std::min(int(std::floor(free_fraction * along_edges)), options.max_subpixel_half_window_px);
      if (half_window < options.min_subpixel_half_window_px) {
        ++detection.corners_dropped;
        continue;
      }
      std::vector<cv::Point2f> refined{corner};
      cv::cornerSubPix(pixels, refined, cv::Size(half_window, half_window), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 1e-3));
      if (cv::norm(refined[0] - corner) > options.max_subpixel_displacement_px) {
        ++detection.corners_dropped;
        continue;
      }
      detection.corners.push_back({corner_ids[k], Eigen::Vector2d(refined[0].x, refined[0].y)});
    }
  }
  std::sort(detection.corners.begin(), detection.corners.end(),
            [](const io::CornerPixel& a, const io::CornerPixel& b) { return a.corner_id < b.corner_id; });

  // A homography needs 4 corners (and only more than 4 can contradict it).
  if (detection.corners.size() < 4) {
    return reject(FrameRejection::kTooFewTags, std::to_string(detection.corners.size()) +
                                                   " corners left after the sub-pixel refinement; at least 4 are needed");
  }
  // The frame's check on all corners; then the corners the homography places farther than
  // max_corner_residual_px (badly refined ones) are dropped, and the fit repeated without them.
  std::vector<double> residuals = homography_residuals_px(detection.corners, target, camera);
  detection.homography_rms_px = root_mean_square(residuals);
  if (detection.homography_rms_px <= options.max_homography_rms_px) {
    std::vector<io::CornerPixel> kept;
    for (std::size_t i = 0; i < residuals.size(); ++i) {
      if (residuals[i] <= options.max_corner_residual_px) kept.push_back(detection.corners[i]);
    }
    detection.corners_dropped += int(detection.corners.size() - kept.size());
    if (kept.size() < detection.corners.size() && kept.size() >= 4) {
      detection.corners = std::move(kept);
      detection.homography_rms_px = root_mean_square(homography_residuals_px(detection.corners, target, camera));
    }
  }
  if (!(detection.homography_rms_px <= options.max_homography_rms_px)) {
    std::ostringstream message;
    message << "the corners of " << detection.tags_found << " tags do not fit one target plane: homography RMS "
            << detection.homography_rms_px << " px > " << options.max_homography_rms_px
            << " px (a misread tag, or a target yaml that does not match the board)";
    return reject(FrameRejection::kInconsistentGeometry, message.str());
  }
  return detection;
}

namespace {

const calibration::CalibrationTarget& require_april_grid(const calibration::CalibrationTarget& target) {
  if (target.type() != calibration::TargetType::kAprilGrid) {
    throw InvalidArgument("AprilGrid detection needs an aprilgrid target; this target is a checkerboard");
  }
  return target;
}

}  // namespace

AprilGridDetector::AprilGridDetector(const calibration::CalibrationTarget& target,
                                     const AprilGridDetectionOptions& options) {
  check_options(options);
  impl_ = std::make_unique<Impl>(require_april_grid(target), options);
}
AprilGridDetector::~AprilGridDetector() = default;
AprilGridDetector::AprilGridDetector(AprilGridDetector&&) noexcept = default;
AprilGridDetector& AprilGridDetector::operator=(AprilGridDetector&&) noexcept = default;

AprilGridDetection AprilGridDetector::detect(const GrayImage& image, const std::optional<CameraIntrinsics>& camera) {
  return impl_->detect(image, camera);
}

AprilGridDetection detect_aprilgrid(const GrayImage& image, const calibration::CalibrationTarget& target,
                                    const std::optional<CameraIntrinsics>& camera,
                                    const AprilGridDetectionOptions& options) {
  return AprilGridDetector(target, options).detect(image, camera);
}

}  // namespace liespline::vision
