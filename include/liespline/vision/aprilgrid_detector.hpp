#pragma once
// Finds a Kalibr AprilGrid (tag36h11 codes with a two-cell black border, aprilgrid_pattern.hpp) in
// a grayscale image: each tag's four corners under Kalibr's corner ids, refined to sub-pixel, with
// the centre of the top-left pixel at (0, 0) (io::CornerFrame's convention, and OpenCV's).
//
// The detector: OpenCV's aruco (DICT_APRILTAG_36h11, markerBorderBits = 2), then cv::cornerSubPix
// on each corner, which Kalibr's corner squares make an X-junction. Chosen over Debian's
// libapriltag 3.3 (tag36h11 with width_at_border and the bit positions moved for the two-cell
// border) by measurement on rendered 512 × 512 frames, bench/bench_aprilgrid_detection.cpp (numbers
// in docs/benchmarks.md's AprilGrid section): <see the comparison there>.
//
// Per tag: an id outside the grid (another board, a wrong target yaml) or one decoded more than
// once (a stray tag of the same family: which copy is the board's cannot be told) is ignored and
// counted; a tag with a corner closer than min_border_distance_px to the image edge is dropped
// (its corner window would leave the image), as Kalibr does. Per frame, the frame is rejected —
// no corners, the reason set — when fewer than min_tags tags remain (Kalibr's minTagsForValidObs,
// 4: with fewer, a frame constrains the pose poorly and one misread tag cannot be outvoted) or when
// the corners do not fit one plane seen by one camera: the homography from the target plane to
// the corners (to their bearings when intrinsics are given, so that it is exact for every camera
// model, fisheye included; to the pixels otherwise, exact only for an undistorted pinhole image)
// leaves an RMS residual above max_homography_rms_px — what a misread id or a wrong grid size gives.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/camera/camera_models.hpp"
#include "liespline/io/corner_observations.hpp"
#include "liespline/vision/gray_image.hpp"

namespace liespline::vision {

struct AprilGridDetectionOptions {
  int min_tags = 4;                      ///< fewer tags reject the frame; >= 1
  double min_border_distance_px = 4.0;   ///< tags with a corner nearer the image edge are dropped; >= 0
  double max_homography_rms_px = 1.0;    ///< the frame's homography check; > 0
  /// Half the side of cornerSubPix's window at most [px]; the window is also kept within a fifth of
  /// the tag's shortest side (the inner edge of the two-cell border), so small tags get small ones.
  int max_subpixel_half_window_px = 4;
};

enum class FrameRejection : std::uint8_t {
  kNone,                  ///< the frame is used: corners holds its corners
  kTooFewTags,            ///< fewer than min_tags usable tags
  kInconsistentGeometry,  ///< the homography check failed
};

struct AprilGridDetection {
  std::vector<io::CornerPixel> corners;  ///< by increasing corner id; empty when rejected
  int tags_found = 0;            ///< tags used (four corners each)
  int tags_outside_grid = 0;     ///< decoded ids >= the grid's tag count, ignored
  int tags_seen_twice = 0;       ///< decodings of ids seen more than once, all ignored
  int tags_near_border = 0;      ///< dropped for a corner within min_border_distance_px of the edge
  FrameRejection rejection = FrameRejection::kNone;
  double homography_rms_px = 0.0;  ///< the check's residual (0 when not reached)
  std::string why_rejected;        ///< empty when used

  bool accepted() const { return rejection == FrameRejection::kNone; }
};

/// Detects the target's tags in `image`. With `camera` given (the image must then be its size),
/// the homography check runs on bearings. InvalidArgument for a checkerboard target, an image
/// whose pixels do not match its size, a camera whose size differs from the image's, or options
/// outside their ranges. An empty or featureless image gives a rejected frame without corners.
AprilGridDetection detect_aprilgrid(const GrayImage& image, const calibration::CalibrationTarget& target,
                                    const std::optional<CameraIntrinsics>& camera = std::nullopt,
                                    const AprilGridDetectionOptions& options = {});

}  // namespace liespline::vision
