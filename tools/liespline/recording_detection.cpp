#include "recording_detection.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <utility>

#include "liespline/io/io_errors.hpp"
#include "liespline/io/text_parsing.hpp"
#include "liespline/vision/image_file.hpp"

namespace liespline::cli {
namespace {

/// Bumped when the detector's output for the same images changes, so that old caches go stale.
constexpr const char* kCacheVersion = "liespline detection cache v1";

/// 64-bit FNV-1a: a stable digest (std::hash is not stable across builds) of the fingerprint
/// text; it guards against a stale cache, not against an adversary.
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::FileError("cannot open '" + path.string() + "' for reading");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

std::vector<std::string> RecordingDetections::summary_lines() const {
  std::vector<std::string> lines;
  for (std::size_t c = 0; c < tallies.size(); ++c) lines.push_back(summary_line("cam" + std::to_string(c), tallies[c]));
  return lines;
}

std::vector<vision::AslCamera> read_recording_cameras(const std::filesystem::path& mav0,
                                                      const std::optional<io::KalibrCamchain>& chain) {
  return vision::read_asl_cameras(chain ? vision::asl_camera_folders(mav0, static_cast<int>(chain->cameras.size()))
                                        : vision::asl_camera_folders(mav0));
}

RecordingDetections detect_recording(const std::vector<vision::AslCamera>& cameras,
                                     const calibration::CalibrationTarget& target,
                                     const std::optional<io::KalibrCamchain>& chain, int threads, bool show_progress) {
  // The images by camera, then time: (camera, index in its list) and where each comes from.
  std::vector<std::pair<std::size_t, std::size_t>> listed;
  std::vector<ImageSource> sources;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    for (std::size_t i = 0; i < cameras[c].images.size(); ++i) {
      listed.emplace_back(c, i);
      sources.push_back({c, cameras[c].images[i].t_ns});
    }
  }
  RecordingDetections out;
  out.images = listed.size();
  out.threads = std::min<int>(threads, static_cast<int>(listed.size()));
  const auto start = std::chrono::steady_clock::now();
  const auto read_image = [&](std::size_t j) {
    const auto [c, i] = listed[j];
    const vision::AslCamera& camera = cameras[c];
    vision::GrayImage image = vision::read_gray_image(camera.images[i].path, "listed at " + camera.listed_at(i));
    if (chain) {
      const CameraIntrinsics& intrinsics = chain->cameras[c].intrinsics;
      if (image.width != intrinsics.width || image.height != intrinsics.height) {
        throw io::FormatError("image '" + camera.images[i].path.string() + "' (listed at " + camera.listed_at(i) +
                              ") is " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                              " pixels; cam" + std::to_string(c) + "'s resolution in --cams is " +
                              std::to_string(intrinsics.width) + " x " + std::to_string(intrinsics.height));
      }
    }
    return image;
  };
  const auto intrinsics = [&](std::size_t j) -> std::optional<CameraIntrinsics> {
    if (!chain) return std::nullopt;
    return chain->cameras[listed[j].first].intrinsics;
  };
  const std::vector<vision::AprilGridDetection> results =
      detect_images(listed.size(), target, threads, read_image, intrinsics, show_progress ? "detect" : nullptr);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  DetectionSummary summary = summarise_detections(results, sources, cameras.size());
  out.frames = std::move(summary.frames);
  out.tallies = std::move(summary.cameras);
  return out;
}

void check_target_found(const RecordingDetections& detections, const std::string& target_path,
                        const std::filesystem::path& mav0, const std::string& consequence, const std::string& command) {
  if (detections.frames.empty()) {
    std::string summary;
    for (const std::string& line : detections.summary_lines()) summary += line + "\n";
    throw io::FormatError("the target " + target_path + " matches none of the " + std::to_string(detections.images) +
                          " images in " + mav0.string() + " (every frame rejected); is it the board that was recorded?\n" +
                          summary + consequence);
  }
  for (std::size_t c = 0; c < detections.tallies.size(); ++c) {
    if (detections.tallies[c].accepted == 0) {
      std::fprintf(stderr, "%s: warning: cam%zu: the target was found in none of its %d images\n", command.c_str(), c,
                   detections.tallies[c].images);
    }
  }
}

std::string detection_fingerprint(const std::filesystem::path& target_path, const io::KalibrCamchain& chain,
                                  const std::vector<vision::AslCamera>& cameras) {
  std::string text = std::string(kCacheVersion) + "\ntarget\n" + file_bytes(target_path) + "\n";
  for (const io::KalibrCamera& camera : chain.cameras) {
    const CameraIntrinsics& k = camera.intrinsics;
    text += "camera " + camera_model_kind_name(k.kind) + " " + std::to_string(k.width) + "x" + std::to_string(k.height);
    for (const double p : k.parameters) text += " " + io::format_double(p);
    text += "\n";
  }
  for (const vision::AslCamera& camera : cameras) {
    text += "cam" + std::to_string(camera.index) + "\n";
    for (const vision::AslImage& image : camera.images) {
      std::error_code size_error, time_error;
      const auto size = std::filesystem::file_size(image.path, size_error);
      const auto modified = std::filesystem::last_write_time(image.path, time_error);
      text += std::to_string(image.t_ns) + " " + image.path.filename().string() + " " +
              (size_error ? "?" : std::to_string(size)) + " " +
              (time_error ? "?" : std::to_string(modified.time_since_epoch().count())) + "\n";
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(text)));
  return std::string(kCacheVersion) + " " + hex;
}

std::optional<CachedDetections> read_detection_cache(const std::filesystem::path& cache, const std::string& fingerprint,
                                                     const io::CornerObservationLimits& limits) {
  std::ifstream in(cache);
  if (!in) return std::nullopt;
  std::string header, first_comment;
  if (!std::getline(in, header) || !std::getline(in, first_comment) || first_comment != "# " + fingerprint) {
    return std::nullopt;
  }
  CachedDetections cached;
  for (std::string line; std::getline(in, line) && line.rfind("# ", 0) == 0;) cached.summary_lines.push_back(line.substr(2));
  in.close();
  cached.frames = io::read_corner_observations(cache, limits);
  return cached;
}

void write_detection_cache(const std::filesystem::path& cache, const std::string& fingerprint,
                           const RecordingDetections& detections) {
  std::vector<std::string> comments = {fingerprint};
  for (const std::string& line : detections.summary_lines()) comments.push_back(line);
  io::write_corner_observations(cache, detections.frames, comments);
}

}  // namespace liespline::cli
