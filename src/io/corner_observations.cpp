// The corner-observation CSV: rows read with the shared line reader (text_parsing.hpp), grouped
// into frames per (time, camera) as they come, checked against the optional limits, sorted.

#include "liespline/io/corner_observations.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "liespline/core/errors.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/io/text_parsing.hpp"
#include "timed_rows.hpp"

namespace liespline::io {
namespace {

constexpr std::string_view kHeader = "timestamp_ns,camera,corner_id,u,v";
constexpr std::size_t kColumnCount = 5;

// An integer field in [minimum, maximum]; `range_origin` says where the upper bound comes from.
int integer_field(const TextLineReader& reader, const TextField& field, std::string_view name, int maximum,
                  std::string_view range_origin) {
  const std::string range = "[0, " + std::to_string(maximum) + "]" + std::string(range_origin);
  long long value = 0;
  const auto [end, error] = std::from_chars(field.text.data(), field.text.data() + field.text.size(), value);
  const bool integer = (error == std::errc() || error == std::errc::result_out_of_range) &&
                       end == field.text.data() + field.text.size() && !field.text.empty();
  if (!integer) {
    reader.fail(field, std::string(name) + " " + quoted_excerpt(field.text) + " is not an integer; expected an integer in " + range);
  }
  if (error == std::errc::result_out_of_range || value < 0 || value > maximum) {
    reader.fail(field, std::string(name) + " " + escaped_text(field.text) + " is out of range; valid: " + range);
  }
  return int(value);
}

double pixel_field(const TextLineReader& reader, const TextField& field, std::string_view name,
                   const ImageSize* image, int camera) {
  const double value = reader.finite_number(field, name);
  if (image != nullptr) {
    const int extent = name == "u" ? image->width : image->height;
    if (!(value >= -0.5 && value <= extent - 0.5)) {
      reader.fail(field, std::string(name) + " = " + escaped_text(field.text) + " is outside camera " + std::to_string(camera) +
                             "'s image (" + std::to_string(image->width) + " x " + std::to_string(image->height) +
                             " pixels); valid: [-0.5, " + format_double(extent - 0.5) +
                             "] (the centre of the top-left pixel is 0)");
    }
  }
  return value;
}

void check_limits(const CornerObservationLimits& limits) {
  if (limits.corner_count < 0 || limits.camera_count < 0) {
    throw InvalidArgument("corner-observation limits: corner_count = " + std::to_string(limits.corner_count) +
                          ", camera_count = " + std::to_string(limits.camera_count) + "; each must be >= 0 (0: not checked)");
  }
  if (!limits.image_sizes.empty() && limits.camera_count > 0 &&
      limits.image_sizes.size() != std::size_t(limits.camera_count)) {
    throw InvalidArgument("corner-observation limits: " + std::to_string(limits.image_sizes.size()) +
                          " image sizes for camera_count = " + std::to_string(limits.camera_count) +
                          "; give one size per camera");
  }
  for (std::size_t i = 0; i < limits.image_sizes.size(); ++i) {
    const ImageSize& size = limits.image_sizes[i];
    if (size.width < 1 || size.height < 1) {
      throw InvalidArgument("corner-observation limits: camera " + std::to_string(i) + "'s image size " +
                            std::to_string(size.width) + " x " + std::to_string(size.height) +
                            " is invalid; width and height must be >= 1");
    }
  }
}

// What the reader remembers of a camera: its open frame (the latest time) and its last row.
struct CameraState {
  std::size_t frame = 0;
  std::size_t last_line = 0;
  std::unordered_map<int, std::size_t> corner_lines;  // corner id -> line, in the open frame
};

}  // namespace

std::vector<CornerFrame> read_corner_observations(std::istream& in, const std::string& source,
                                                  const CornerObservationLimits& limits) {
  check_limits(limits);
  const int camera_count = limits.camera_count > 0 ? limits.camera_count : int(limits.image_sizes.size());
  constexpr int kMaxId = std::numeric_limits<int>::max();
  const int max_camera = camera_count > 0 ? camera_count - 1 : kMaxId;
  const int max_corner = limits.corner_count > 0 ? limits.corner_count - 1 : kMaxId;
  const std::string camera_origin = camera_count > 0 ? " (the camchain's " + std::to_string(camera_count) + " cameras)" : "";
  const std::string corner_origin =
      limits.corner_count > 0 ? " (the target's " + std::to_string(limits.corner_count) + " corners)" : "";

  TextLineReader reader(in, source, FieldSeparator::kComma);
  if (!reader.next_line()) reader.fail_at_end("empty file; expected the header line '" + std::string(kHeader) + "'");
  if (reader.text() != kHeader) {
    const std::string_view text = reader.text();
    const auto differ = std::mismatch(text.begin(), text.end(), kHeader.begin(), kHeader.end());
    reader.fail(std::size_t(differ.first - text.begin()) + 1,
                "header " + quoted_excerpt(text) + " is not a corner-observation header; expected exactly '" +
                    std::string(kHeader) + "'");
  }

  std::vector<CornerFrame> frames;
  std::map<int, CameraState> cameras;
  while (reader.next_data_line()) {
    reader.require_field_count(kColumnCount, kHeader);
    const std::vector<TextField>& f = reader.fields();
    const TimeNs t = reader.time(f[0], TimeUnit::kNanoseconds);
    const int camera = integer_field(reader, f[1], "camera", max_camera, camera_origin);
    const int corner_id = integer_field(reader, f[2], "corner_id", max_corner, corner_origin);
    const ImageSize* image = limits.image_sizes.empty() ? nullptr : &limits.image_sizes[std::size_t(camera)];
    const Eigen::Vector2d pixel(pixel_field(reader, f[3], "u", image, camera), pixel_field(reader, f[4], "v", image, camera));

    const auto [state, first_row] = cameras.try_emplace(camera);
    CameraState& seen = state->second;
    if (!first_row && t < frames[seen.frame].t_ns) {
      reader.fail(f[0], "time " + std::to_string(t) + " ns of camera " + std::to_string(camera) + " is before " +
                            std::to_string(frames[seen.frame].t_ns) + " ns on line " + std::to_string(seen.last_line) +
                            "; the rows of each camera must be in non-decreasing time order");
    }
    if (first_row || t > frames[seen.frame].t_ns) {
      seen.frame = frames.size();
      seen.corner_lines.clear();
      frames.push_back({t, camera, {}});
    }
    if (const auto [it, inserted] = seen.corner_lines.emplace(corner_id, reader.line_number()); !inserted) {
      reader.fail(f[2], "corner_id " + std::to_string(corner_id) + " appears twice in the frame of camera " +
                            std::to_string(camera) + " at " + std::to_string(t) + " ns (also on line " +
                            std::to_string(it->second) + "); a corner may be observed once per image");
    }
    frames[seen.frame].corners.push_back({corner_id, pixel});
    seen.last_line = reader.line_number();
  }
  if (frames.empty()) reader.fail_at_end("no data rows; expected lines of " + std::string(kHeader));
  std::stable_sort(frames.begin(), frames.end(), [](const CornerFrame& a, const CornerFrame& b) {
    return std::tie(a.t_ns, a.camera) < std::tie(b.t_ns, b.camera);
  });
  return frames;
}

std::vector<CornerFrame> read_corner_observations(const std::filesystem::path& path, const CornerObservationLimits& limits) {
  std::ifstream in = open_text_file(path, "corner observations");
  return read_corner_observations(in, path.string(), limits);
}

std::vector<CornerObservation> corner_observation_rows(std::span<const CornerFrame> frames) {
  std::vector<CornerObservation> rows;
  for (const CornerFrame& frame : frames) {
    for (const CornerPixel& corner : frame.corners) rows.push_back({frame.t_ns, frame.camera, corner.corner_id, corner.pixel});
  }
  return rows;
}

void write_corner_observations(std::ostream& out, std::span<const CornerFrame> frames,
                               std::span<const std::string> comments) {
  std::string text = std::string(kHeader) + "\n";
  for (const std::string& comment : comments) {
    if (comment.find_first_of("\r\n") != std::string::npos) {
      throw InvalidArgument("corner file comment '" + comment + "' holds a line break; a comment is one line");
    }
    text += "# " + comment + "\n";
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const CornerFrame& frame = frames[i];
    const std::string named = "corner frame " + std::to_string(i) + " (camera " + std::to_string(frame.camera) + ", " +
                              std::to_string(frame.t_ns) + " ns)";
    if (i > 0 && !(std::tie(frames[i - 1].t_ns, frames[i - 1].camera) < std::tie(frame.t_ns, frame.camera))) {
      throw InvalidArgument(named + " is not after frame " + std::to_string(i - 1) +
                            "; frames must be strictly sorted by (time, camera) to be written");
    }
    if (frame.camera < 0) throw InvalidArgument(named + ": the camera index must be >= 0");
    if (frame.corners.empty()) {
      throw InvalidArgument(named + " has no corners; a file holds only frames with at least one corner");
    }
    std::unordered_set<int> ids;
    for (const CornerPixel& corner : frame.corners) {
      if (corner.corner_id < 0 || !ids.insert(corner.corner_id).second) {
        throw InvalidArgument(named + ": corner_id " + std::to_string(corner.corner_id) +
                              " is negative or repeated; ids must be >= 0 and distinct within a frame");
      }
      if (!corner.pixel.allFinite()) {
        throw InvalidArgument(named + ": corner_id " + std::to_string(corner.corner_id) + " has a non-finite pixel");
      }
      text += std::to_string(frame.t_ns) + "," + std::to_string(frame.camera) + "," + std::to_string(corner.corner_id) +
              "," + format_double(corner.pixel.x()) + "," + format_double(corner.pixel.y()) + "\n";
    }
  }
  out << text;
}

void write_corner_observations(const std::filesystem::path& path, std::span<const CornerFrame> frames,
                               std::span<const std::string> comments) {
  detail::write_text_file(path, [&](std::ostream& out) { write_corner_observations(out, frames, comments); });
}

}  // namespace liespline::io
