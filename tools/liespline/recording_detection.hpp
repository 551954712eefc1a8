#pragma once
// The AprilGrid corners of every image of an ASL recording's cameras, as `liespline detect` writes
// them and `liespline calibrate --cams-dir` uses them; and the detection cache of the latter.
//
// The images are read and detected in parallel (image_detection.hpp: the same frames for any
// thread count; an error in an image stops the run at the first failing image in listing order,
// so the message does not depend on the threads either).
//
// The cache is a corner file (io/corner_observations.hpp) whose comment lines start with a
// fingerprint of what the detections depend on: the target file's bytes, the cameras' models,
// parameters and resolutions (the homography check uses them), and every listed image's time
// stamp, file name, size and modification time. A cache whose fingerprint differs is detected
// anew and overwritten; one that matches is read instead of the images.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/io/corner_observations.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/vision/asl_images.hpp"
#include "image_detection.hpp"

namespace liespline::cli {

struct RecordingDetections {
  std::vector<io::CornerFrame> frames;  ///< accepted frames, sorted by (time, camera)
  std::vector<CameraTally> tallies;     ///< one per camera
  std::size_t images = 0;
  int threads = 0;        ///< detectors used
  double seconds = 0.0;   ///< wall time of the detection

  /// One line per camera: "cam0: 80 images, 78 frames accepted, 2 rejected (...), ... corners; ...".
  std::vector<std::string> summary_lines() const;
};

/// The cameras of `mav0` (cam0 .. camN-1; with a camchain exactly its cameras).
std::vector<vision::AslCamera> read_recording_cameras(const std::filesystem::path& mav0,
                                                      const std::optional<io::KalibrCamchain>& chain);

/// Detects every image with `threads` detectors (a progress bar on stderr if `show_progress`).
/// With a camchain, camera c's images must have its resolution (io::FormatError naming the image
/// otherwise) and its intrinsics serve the frames' geometry check.
RecordingDetections detect_recording(const std::vector<vision::AslCamera>& cameras,
                                     const calibration::CalibrationTarget& target,
                                     const std::optional<io::KalibrCamchain>& chain, int threads, bool show_progress);

/// io::FormatError when no frame was accepted: the target does not match the board recorded (the
/// message names both, gives the summary, and ends with `consequence`, e.g. "nothing written to X").
/// For `command` ("liespline detect"), a warning on stderr per camera that saw the target nowhere.
void check_target_found(const RecordingDetections& detections, const std::string& target_path,
                        const std::filesystem::path& mav0, const std::string& consequence, const std::string& command);

/// The cache's first comment: "liespline detection cache <16 hex digits>", from the target file,
/// the camchain and the listed images (see the file comment).
std::string detection_fingerprint(const std::filesystem::path& target_path, const io::KalibrCamchain& chain,
                                  const std::vector<vision::AslCamera>& cameras);

/// What a cache holds: the frames, and the summary lines of the detection that wrote it.
struct CachedDetections {
  std::vector<io::CornerFrame> frames;
  std::vector<std::string> summary_lines;
};

/// The cache's content if `cache` exists and its first comment is `fingerprint`; else nullopt (a
/// missing, stale or foreign file). A cache that matches but does not parse is an error
/// (io::TextFormatError naming it), not silently redetected.
std::optional<CachedDetections> read_detection_cache(const std::filesystem::path& cache, const std::string& fingerprint,
                                                     const io::CornerObservationLimits& limits);

/// Writes the detections to `cache` (through a temporary, renamed): the fingerprint, then the
/// summary lines as comments, then the corners.
void write_detection_cache(const std::filesystem::path& cache, const std::string& fingerprint,
                           const RecordingDetections& detections);

}  // namespace liespline::cli
