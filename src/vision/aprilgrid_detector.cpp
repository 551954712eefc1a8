#include "liespline/vision/aprilgrid_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include <Eigen/Eigenvalues>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "tag36h11_dictionary.hpp"

namespace liespline::vision {

namespace {

// aruco's corner k of a tag → its index in CalibrationTarget::tag_corners: OpenCV's tag36h11 bit
// matrix is the printed code turned by 180° (aprilgrid_pattern.hpp), so aruco's first corner (the
// top-left of its own matrix) is the tag's corner at (x max, y min) on the board, (2i, 2j + 1);
// then (2i, 2j), (2i + 1, 2j), (2i + 1, 2j + 1). The tests check every id against the projection.
constexpr int kArucoCornerToTagCorner[4] = {1, 0, 3, 2};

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
  require(options.max_subpixel_half_window_px, options.max_subpixel_half_window_px >= 1,
          "max_subpixel_half_window_px", ">= 1");
}

struct DecodedTag {
  int id = 0;
  std::array<cv::Point2f, 4> corners;  // in aruco's order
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

/// The RMS pixel distance between the corners and the homography's prediction of them.
double homography_rms_px(const std::vector<io::CornerPixel>& corners, const calibration::CalibrationTarget& target,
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
      if (!camera->unproject(corners[i].pixel, &rays[i])) return std::numeric_limits<double>::infinity();
    }
  } else {
    std::vector<Eigen::Vector2d> pixels(corners.size());
    for (std::size_t i = 0; i < corners.size(); ++i) pixels[i] = corners[i].pixel;
    T_pixels = hartley_normalisation(pixels);
    for (std::size_t i = 0; i < corners.size(); ++i) rays[i] = T_pixels * pixels[i].homogeneous();
  }
  const Eigen::Matrix3d H = fit_homography(from, rays);
  const Eigen::Matrix3d T_pixels_inverse = T_pixels.inverse();
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    Eigen::Vector3d predicted = H * from[i];
    if (predicted.dot(rays[i]) < 0.0) predicted = -predicted;  // H's sign is arbitrary
    Eigen::Vector2d pixel;
    if (camera) {
      if (!camera->project(predicted, &pixel)) return std::numeric_limits<double>::infinity();
    } else {
      const Eigen::Vector3d p = T_pixels_inverse * predicted;
      pixel = p.hnormalized();
    }
    sum_squares += (pixel - corners[i].pixel).squaredNorm();
  }
  const double rms = std::sqrt(sum_squares / double(corners.size()));
  return std::isfinite(rms) ? rms : std::numeric_limits<double>::infinity();
}

double shortest_side(const std::array<cv::Point2f, 4>& quad) {
  double shortest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) shortest = std::min(shortest, double(cv::norm(quad[k] - quad[(k + 1) % 4])));
  return shortest;
}

}  // namespace

AprilGridDetection detect_aprilgrid(const GrayImage& image, const calibration::CalibrationTarget& target,
                                    const std::optional<CameraIntrinsics>& camera,
                                    const AprilGridDetectionOptions& options) {
  const auto* grid = std::get_if<calibration::AprilGrid>(&target.geometry());
  if (grid == nullptr) throw InvalidArgument("detect_aprilgrid needs an aprilgrid target; this target is a checkerboard");
  image.check();
  check_options(options);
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

  // A header over our pixels: no copy (OpenCV reads them only).
  const cv::Mat pixels(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));

  const cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
  parameters->markerBorderBits = 2;  // Kalibr's two-cell border
  parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_NONE;  // our cornerSubPix below
  std::vector<std::vector<cv::Point2f>> quads;
  std::vector<int> ids;
  cv::aruco::detectMarkers(pixels, detail::tag36h11_dictionary(), quads, ids, parameters);

  std::map<int, int> decodings_per_id;
  for (const int id : ids) ++decodings_per_id[id];
  std::vector<DecodedTag> tags;
  const double d = options.min_border_distance_px;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int id = ids[k];
    if (id >= target.tag_count()) {
      ++detection.tags_outside_grid;
      continue;
    }
    if (decodings_per_id[id] > 1) {
      ++detection.tags_seen_twice;
      continue;
    }
    DecodedTag tag{id, {quads[k][0], quads[k][1], quads[k][2], quads[k][3]}};
    // Distances to the image's edges at −0.5 and size − 0.5 (pixel centres at integers).
    const bool near_border = std::any_of(tag.corners.begin(), tag.corners.end(), [&](const cv::Point2f& p) {
      return p.x + 0.5 < d || image.width - 0.5 - p.x < d || p.y + 0.5 < d || image.height - 0.5 - p.y < d;
    });
    if (near_border) {
      ++detection.tags_near_border;
      continue;
    }
    tags.push_back(tag);
  }
  detection.tags_found = int(tags.size());
  if (detection.tags_found < options.min_tags) {
    return reject(FrameRejection::kTooFewTags, std::to_string(detection.tags_found) + " usable tags found; at least " +
                                                   std::to_string(options.min_tags) + " are needed");
  }

  // Sub-pixel refinement, per tag with a window inside the X-junction: the nearest other edges are
  // the inner edge of the two-cell border (0.2·tagSize away) and the corner square's far edges
  // (tagSpacing·tagSize away).
  const double free_fraction = std::min(0.2, grid->tag_spacing);
  for (const DecodedTag& tag : tags) {
    const int half_window = std::clamp(int(std::floor(0.75 * free_fraction * shortest_side(tag.corners))), 1,
                                       options.max_subpixel_half_window_px);
    std::vector<cv::Point2f> refined(tag.corners.begin(), tag.corners.end());
    cv::cornerSubPix(pixels, refined, cv::Size(half_window, half_window), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 1e-3));
    const std::array<int, 4> corner_ids = target.tag_corners(tag.id);
    for (int k = 0; k < 4; ++k) {
      detection.corners.push_back({corner_ids[std::size_t(kArucoCornerToTagCorner[k])],
                                   Eigen::Vector2d(refined[std::size_t(k)].x, refined[std::size_t(k)].y)});
    }
  }
  std::sort(detection.corners.begin(), detection.corners.end(),
            [](const io::CornerPixel& a, const io::CornerPixel& b) { return a.corner_id < b.corner_id; });

  detection.homography_rms_px = homography_rms_px(detection.corners, target, camera);
  if (!(detection.homography_rms_px <= options.max_homography_rms_px)) {
    std::ostringstream message;
    message << "the corners of " << detection.tags_found << " tags do not fit one target plane: homography RMS "
            << detection.homography_rms_px << " px > " << options.max_homography_rms_px
            << " px (a misread tag, or a target yaml that does not match the board)";
    return reject(FrameRejection::kInconsistentGeometry, message.str());
  }
  return detection;
}

}  // namespace liespline::vision
