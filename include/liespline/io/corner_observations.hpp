#pragma once
// Detected calibration-target corners per camera image, as a CSV with the header line
//
//   timestamp_ns,camera,corner_id,u,v
//
// one row per corner: the image time stamp in the camera's clock [int64 ns], the camera's 0-based
// index in the camchain, the corner id in Kalibr's numbering (calibration_target.hpp) and its
// pixel position with the centre of the top-left pixel at (0, 0) (so a W × H image spans
// [−0.5, W − 0.5] × [−0.5, H − 0.5]). '#' lines after the header are comments.
//
// The rows of one camera must be in non-decreasing time order (as detectors write them, image
// after image); the rows of different cameras may interleave. The rows with the same time and
// camera are one frame: a corner id may appear once per frame.

#include <filesystem>
#include <istream>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liespline/core/time.hpp"

namespace liespline::io {

/// A corner of a frame.
struct CornerPixel {
  int corner_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

/// One row of the file.
struct CornerObservation {
  TimeNs t_ns = 0;
  int camera = 0;
  int corner_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< (u, v), top-left pixel centre at (0, 0)
};

/// The corners one camera detected in one image, in file order.
struct CornerFrame {
  TimeNs t_ns = 0;
  int camera = 0;
  std::vector<CornerPixel> corners;
};

struct ImageSize {
  int width = 0;   ///< pixels, >= 1
  int height = 0;  ///< pixels, >= 1
};

/// Optional checks of the values against what the calibration knows, as plain numbers so that the
/// file layer needs no camera model: zero / empty means "not checked".
struct CornerObservationLimits {
  int corner_count = 0;  ///< > 0: ids in [0, corner_count − 1] (CalibrationTarget::corner_count())
  int camera_count = 0;  ///< > 0: cameras in [0, camera_count − 1]
  /// Non-empty: one size per camera (the camera count, unless camera_count says the same), and
  /// u in [−0.5, width − 0.5], v in [−0.5, height − 0.5].
  std::vector<ImageSize> image_sizes;
};

/// The frames sorted by (time, camera). Throws TextFormatError at file:line:column naming the
/// value and the rule for: an empty input, a header other than the one above, a row with missing
/// or extra columns, a time that is not an int64 integer, a camera or corner id that is not an
/// integer >= 0 (or outside the limits), a non-finite u or v (or outside the image), a corner id
/// repeated in a frame, a camera's row earlier than its previous one, and no data rows.
/// InvalidArgument for inconsistent limits; FileError if the file cannot be read.
std::vector<CornerFrame> read_corner_observations(std::istream& in, const std::string& source,
                                                  const CornerObservationLimits& limits = {});
std::vector<CornerFrame> read_corner_observations(const std::filesystem::path& path,
                                                  const CornerObservationLimits& limits = {});

/// The frames' rows, one frame after the other (frames flattened in order).
std::vector<CornerObservation> corner_observation_rows(std::span<const CornerFrame> frames);

/// Writes the header, the `comments` (each as a line "# " + comment, right after the header; no
/// line breaks inside one: InvalidArgument), and one row per corner, 17 significant digits, so
/// that reading the output gives the frames back bit for bit. InvalidArgument (naming the frame)
/// for what the reader would not give back: frames not strictly sorted by (time, camera), a frame
/// without corners, a negative camera or corner id, a corner id repeated in a frame, a non-finite
/// pixel.
void write_corner_observations(std::ostream& out, std::span<const CornerFrame> frames,
                               std::span<const std::string> comments = {});
/// The file version, written to a temporary and renamed (FileError on failure).
void write_corner_observations(const std::filesystem::path& path, std::span<const CornerFrame> frames,
                               std::span<const std::string> comments = {});

}  // namespace liespline::io
