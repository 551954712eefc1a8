#include "recording_detection.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "liespline/io/io_errors.hpp"
#include "liespline/io/text_parsing.hpp"
#include "liespline/vision/aprilgrid_detector.hpp"
#include "liespline/vision/image_file.hpp"
#include "parallel_jobs.hpp"

namespace liespline::cli {
namespace {

/// One image to detect: its camera and its place in that camera's list.
struct DetectionJob {
  std::size_t camera = 0;
  std::size_t image = 0;
};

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
  for (std::size_t c = 0; c < tallies.size(); ++c) {
    const CameraDetectionTally& t = tallies[c];
    std::ostringstream out;
    out << "cam" << c << ": " << t.images << " images, " << t.accepted << " frames accepted, "
        << t.too_few_tags + t.inconsistent << " rejected (" << t.too_few_tags << " too few tags, " << t.inconsistent
        << " inconsistent geometry), " << t.corners << " corners; tags ignored: " << t.tags_outside_grid
        << " outside the grid, " << t.tags_seen_twice << " seen twice";
    lines.push_back(out.str());
  }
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
  std::vector<DetectionJob> jobs;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    for (std::size_t i = 0; i < cameras[c].images.size(); ++i) jobs.push_back({c, i});
  }
  RecordingDetections out;
  out.images = jobs.size();
  out.threads = std::min<int>(threads, static_cast<int>(jobs.size()));
  const auto start = std::chrono::steady_clock::now();
  std::vector<vision::AprilGridDetection> results(jobs.size());
  std::vector<vision::AprilGridDetector> detectors;
  for (int k = 0; k < out.threads; ++k) detectors.emplace_back(target);
  run_parallel_jobs(
      jobs.size(), threads,
      [&](std::size_t j, int worker) {
        const vision::AslCamera& camera = cameras[jobs[j].camera];
        const std::size_t i = jobs[j].image;
        const vision::GrayImage image = vision::read_gray_image(camera.images[i].path, "listed at " + camera.listed_at(i));
        vision::AprilGridDetector& detector = detectors[std::size_t(worker)];
        if (chain) {
          const CameraIntrinsics& intrinsics = chain->cameras[jobs[j].camera].intrinsics;
          if (image.width != intrinsics.width || image.height != intrinsics.height) {
            throw io::FormatError("image '" + camera.images[i].path.string() + "' (listed at " + camera.listed_at(i) +
                                  ") is " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                                  " pixels; cam" + std::to_string(jobs[j].camera) + "'s resolution in --cams is " +
                                  std::to_string(intrinsics.width) + " x " + std::to_string(intrinsics.height));
          }
          results[j] = detector.detect(image, intrinsics);
        } else {
          results[j] = detector.detect(image);
        }
      },
      show_progress ? "detect" : nullptr);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  out.tallies.resize(cameras.size());
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const vision::AprilGridDetection& d = results[j];
    CameraDetectionTally& t = out.tallies[jobs[j].camera];
    ++t.images;
    t.tags_outside_grid += d.tags_outside_grid;
    t.tags_seen_twice += d.tags_seen_twice;
    switch (d.rejection) {
      case vision::FrameRejection::kNone:
        ++t.accepted;
        t.corners += static_cast<long long>(d.corners.size());
        out.frames.push_back(
            d.corner_frame(cameras[jobs[j].camera].images[jobs[j].image].t_ns, static_cast<int>(jobs[j].camera)));
        break;
      case vision::FrameRejection::kTooFewTags: ++t.too_few_tags; break;
      case vision::FrameRejection::kInconsistentGeometry: ++t.inconsistent; break;
    }
  }
  // The corner file's order: by (time, camera); the jobs are by camera, then time.
  std::stable_sort(out.frames.begin(), out.frames.end(), [](const io::CornerFrame& a, const io::CornerFrame& b) {
    return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.camera < b.camera;
  });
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
