#include "image_detection.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "parallel_jobs.hpp"

namespace liespline::cli {

std::vector<vision::AprilGridDetection> detect_images(
    std::size_t count, const calibration::CalibrationTarget& target, int threads,
    const std::function<vision::GrayImage(std::size_t)>& image,
    const std::function<std::optional<CameraIntrinsics>(std::size_t)>& intrinsics, const char* progress_label) {
  std::vector<vision::AprilGridDetection> results(count);
  std::vector<vision::AprilGridDetector> detectors;
  for (std::size_t k = 0; k < std::min(std::size_t(std::max(threads, 1)), count); ++k) detectors.emplace_back(target);
  run_parallel_jobs(
      count, threads,
      [&](std::size_t j, int worker) { results[j] = detectors[std::size_t(worker)].detect(image(j), intrinsics(j)); },
      progress_label);
  return results;
}

DetectionSummary summarise_detections(const std::vector<vision::AprilGridDetection>& detections,
                                      const std::vector<ImageSource>& sources, std::size_t camera_count) {
  DetectionSummary summary;
  summary.cameras.resize(camera_count);
  std::vector<std::vector<double>> noise_sigmas(camera_count);
  for (std::size_t j = 0; j < detections.size(); ++j) {
    const vision::AprilGridDetection& d = detections[j];
    CameraTally& t = summary.cameras[sources[j].camera];
    ++t.images;
    noise_sigmas[sources[j].camera].push_back(d.noise_sigma);
    t.tags_outside_grid += d.tags_outside_grid;
    t.tags_seen_twice += d.tags_seen_twice;
    switch (d.rejection) {
      case vision::FrameRejection::kNone:
        ++t.accepted;
        t.corners += static_cast<long long>(d.corners.size());
        summary.frames.push_back(d.corner_frame(sources[j].t_ns, static_cast<int>(sources[j].camera)));
        break;
      case vision::FrameRejection::kTooFewTags: ++t.too_few_tags; break;
      case vision::FrameRejection::kInconsistentGeometry: ++t.inconsistent; break;
    }
  }
  for (std::size_t c = 0; c < camera_count; ++c) {
    std::vector<double>& values = noise_sigmas[c];
    if (values.empty()) continue;
    const auto middle = values.begin() + std::ptrdiff_t(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    summary.cameras[c].median_noise_sigma = *middle;
  }
  std::stable_sort(summary.frames.begin(), summary.frames.end(), [](const io::CornerFrame& a, const io::CornerFrame& b) {
    return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.camera < b.camera;
  });
  return summary;
}

std::string summary_line(const std::string& name, const CameraTally& t) {
  std::ostringstream out;
  out << name << ": " << t.images << " images, " << t.accepted << " frames accepted, "
      << t.too_few_tags + t.inconsistent << " rejected (" << t.too_few_tags << " too few tags, " << t.inconsistent
      << " inconsistent geometry), " << t.corners << " corners; tags ignored: " << t.tags_outside_grid
      << " outside the grid, " << t.tags_seen_twice << " seen twice; image noise sigma " << std::fixed
      << std::setprecision(2) << t.median_noise_sigma << " grey levels (median)";
  return out.str();
}

}  // namespace liespline::cli
