#pragma once
// The AprilGrid detection of many images (`detect` from files, `demo --calibration` from rendered
// images in memory): in parallel, one AprilGridDetector per worker (a detector is not
// thread-safe, and its decoding table is worth building once per worker, not once per image);
// each result goes to the image's own slot, so the output is the same for any thread count. Then
// the per-camera tally the commands print and the accepted frames as corner frames.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/camera/camera_models.hpp"
#include "liespline/core/time.hpp"
#include "liespline/io/corner_observations.hpp"
#include "liespline/vision/aprilgrid_detector.hpp"
#include "liespline/vision/gray_image.hpp"

namespace liespline::cli {

/// Where an image comes from: its camera (camchain index) and its time stamp (camera clock).
struct ImageSource {
  std::size_t camera = 0;
  TimeNs t_ns = 0;
};

/// Detects images 0 .. count-1 with `threads` detectors (run_parallel_jobs: an error stops at the
/// first failing image in index order). image(j) gives image j; intrinsics(j), when not null, the
/// intrinsics the homography check of image j runs on (bearings; the image must have their size).
std::vector<vision::AprilGridDetection> detect_images(
    std::size_t count, const calibration::CalibrationTarget& target, int threads,
    const std::function<vision::GrayImage(std::size_t)>& image,
    const std::function<std::optional<CameraIntrinsics>(std::size_t)>& intrinsics, const char* progress_label);

/// What is counted per camera for the summary.
struct CameraTally {
  int images = 0, accepted = 0, too_few_tags = 0, inconsistent = 0;
  long long corners = 0, tags_outside_grid = 0, tags_seen_twice = 0;
  double median_noise_sigma = 0.0;  ///< of the images' noise σ̂ [grey levels] (vision/image_noise.hpp)
};

struct DetectionSummary {
  std::vector<CameraTally> cameras;     ///< per camera index
  std::vector<io::CornerFrame> frames;  ///< the accepted frames by (time, camera), a corner file's order
};

/// Tallies detections[j] of the image sources[j] over `camera_count` cameras.
DetectionSummary summarise_detections(const std::vector<vision::AprilGridDetection>& detections,
                                      const std::vector<ImageSource>& sources, std::size_t camera_count);

/// "camN: I images, A frames accepted, R rejected (...), C corners; tags ignored: ...; image noise
/// sigma S grey levels (median)" (one line, without its line break)
std::string summary_line(const std::string& name, const CameraTally& tally);

}  // namespace liespline::cli
