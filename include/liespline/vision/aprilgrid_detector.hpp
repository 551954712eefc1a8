#pragma once
// Finds a Kalibr AprilGrid (tag36h11 codes with a two-cell black border, aprilgrid_pattern.hpp) in
// a grayscale image: each tag's four corners under Kalibr's corner ids, refined to sub-pixel, with
// the centre of the top-left pixel at (0, 0) (io::CornerFrame's convention, and OpenCV's).
//
// The detector: Debian's libapriltag 3.3 with its tag36h11 family made for the two-cell border at
// run time (width_at_border 8 → 10, every bit position one cell further in; the codes are the
// library's own), on the image with its mid-tones brightened (out = 255·√(in/255)), then
// cv::cornerSubPix on each corner of the original image, which Kalibr's corner squares make an
// X-junction. Why the brightening: the corner squares touch the tags' corners, and a pixel half
// covered there can threshold black and join a tag's border to a square (apriltag joins black
// pixels 4-connected), so that the border is no quad any more; with only pixels more than 3/4
// black thresholded black those contacts break.
//
// Why libapriltag and not OpenCV's aruco (DICT_APRILTAG_36h11, markerBorderBits = 2), measured on
// the 21 rendered 512 × 512 views of the tests (7 camera models × 3 poses, 36 tags each), both on
// the brightened image: libapriltag found 30-36 tags per view (all models), aruco 6-36 (36 only
// for the frontal pinhole view, 6-15 through the fisheye models): aruco traces 8-connected contours,
// so the diagonal contacts at the corner squares still merge a tag with its neighbours, and its
// polygon fit suffers from fisheye-curved edges. Without the brightening libapriltag found 4-26.
// Time per frame (bench/bench_aprilgrid_detection.cpp, -O2, docs/benchmarks.md, one run): 6.9 ms
// for the whole detection on one core (144 frames/s, 35 of 36 tags per frame), 7.2 ms with pixel
// noise of σ = 2 (140 frames/s), 4.1 ms at quad_decimate 2 (32 tags); aruco's decoding alone took
// 3.9 ms for 21 tags.
//
// The threshold contrast. libapriltag segments the (brightened) image into black and white
// wherever a 12 × 12 pixel neighbourhood spans more than min_white_black_diff grey levels; at its
// default of 5 the pixel noise of flat regions (σ of 1-4 grey levels, as real sensors and our
// renderer give) is segmented too, into thousands of small clusters that cost 4-6 times the time
// of the tags themselves (25-43 instead of 140-160 frames/s on one core). Unless the option sets
// it, the detector measures each image's noise σ̂ (image_noise.hpp) and uses ⌈6σ̂⌉, between 5 and
// 40: 6σ̂ is about the range that noise reaches over the neighbourhood (measured on rendered
// recordings: σ = 2 and 4 needed 10 and 20), and the tags, whose black and white are 100-250 grey
// levels apart once brightened, are far above it: on rendered recordings of σ = 1, 2 and 4 the
// corner files were byte-identical for every value from 5 to 40, and on the tests' views 5, 15,
// 40 and 80 gave the same corner counts and RMS (docs/detection.md).
//
// libapriltag puts the centre of the top-left pixel at (0.5, 0.5) (measured: its corners sat
// +0.5 px in u and v from the exact projections); 0.5 is subtracted before the refinement. Its
// corners p[0..3] are the tag's bottom-left, bottom-right, top-right and top-left in the printed
// orientation, the order Kalibr maps to (2i, 2j), (2i, 2j+1), (2i+1, 2j+1), (2i+1, 2j), i.e.
// CalibrationTarget::tag_corners (checked against the exact projections in the tests).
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
#include <memory>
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
  /// In a frame that passes, corners farther than this from the homography's prediction are
  /// dropped (badly refined: a foreshortened or blurred junction) and the fit repeated; > 0.
  double max_corner_residual_px = 0.5;
  /// cornerSubPix's window, half its side [px]: per corner 3/4 of the free part of its X-junction
  /// (min(0.2, tagSpacing) of the shorter adjacent tag edge), at most the maximum; a corner whose
  /// junction allows less than the minimum is dropped (too few gradient pixels to place it:
  /// measured 0.3-0.8 px errors on 12 px wide foreshortened tags with 3 × 3 windows).
  int min_subpixel_half_window_px = 2;
  int max_subpixel_half_window_px = 4;
  /// A corner the refinement moved farther than this from libapriltag's is dropped (it has found
  /// another edge): Kalibr's maxSubpixDisplacement2 = 1.5 px², i.e. √1.5 px; > 0.
  double max_subpixel_displacement_px = 1.224744871391589;
  /// libapriltag's quad_decimate: 1 finds the smallest tags, 2 is about twice as fast.
  double quad_decimate = 1.0;
  /// libapriltag's min_white_black_diff, in [0, 255]: the contrast [grey levels of the brightened
  /// image] below which a 12 × 12 pixel neighbourhood is left unsegmented. Unset: from each image's
  /// noise σ̂ (image_noise.hpp), clamp(⌈6σ̂⌉, 5, 40) (the file comment says why).
  std::optional<int> min_white_black_diff;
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
  int corners_dropped = 0;       ///< of the tags used: too narrow to refine, moved too far, off the homography
  FrameRejection rejection = FrameRejection::kNone;
  double homography_rms_px = 0.0;  ///< the check's residual (0 when not reached)
  double noise_sigma = 0.0;        ///< the image's pixel noise σ̂ [grey levels] (image_noise.hpp)
  std::string why_rejected;        ///< empty when used

  bool accepted() const { return rejection == FrameRejection::kNone; }
  /// The corners as one frame of a corner-observation file (io::CornerFrame) for the image taken
  /// at t_ns by camera `camera` (its index in the camchain).
  io::CornerFrame corner_frame(TimeNs t_ns, int camera) const { return {t_ns, camera, corners}; }
};

/// A detector for one target, reusable over images (its tag36h11 decoding table is built once).
/// Not thread-safe: use one per thread to detect images in parallel.
class AprilGridDetector {
 public:
  /// InvalidArgument for a checkerboard target, a grid with more tags than tag36h11 has codes
  /// (587), or options outside their ranges.
  explicit AprilGridDetector(const calibration::CalibrationTarget& target, const AprilGridDetectionOptions& options = {});
  ~AprilGridDetector();
  AprilGridDetector(AprilGridDetector&&) noexcept;
  AprilGridDetector& operator=(AprilGridDetector&&) noexcept;

  /// See detect_aprilgrid.
  AprilGridDetection detect(const GrayImage& image, const std::optional<CameraIntrinsics>& camera = std::nullopt);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Detects the target's tags in `image` (a one-off AprilGridDetector). With `camera` given (the image must then be its size),
/// the homography check runs on bearings. InvalidArgument for a checkerboard target, an image
/// whose pixels do not match its size, a camera whose size differs from the image's, or options
/// outside their ranges. An empty or featureless image gives a rejected frame without corners.
AprilGridDetection detect_aprilgrid(const GrayImage& image, const calibration::CalibrationTarget& target,
                                    const std::optional<CameraIntrinsics>& camera = std::nullopt,
                                    const AprilGridDetectionOptions& options = {});

}  // namespace liespline::vision
