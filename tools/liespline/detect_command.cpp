// `liespline detect`: the AprilGrid corners of every image of an ASL recording's cameras
// (mav0/camN/data.csv), written as the corner file `liespline calibrate --corners` reads.
//
// The images are detected in parallel, one AprilGridDetector per thread (a detector is not
// thread-safe, and its decoding table is worth building once per thread, not once per image);
// each result goes to the image's own slot, so the file is the same for any thread count. An
// error in an image stops the run at the first failing image in listing order (the images before
// it are still detected, those after it are skipped), so the message does not depend on the
// threads either.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "liespline/io/corner_observations.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/io/kalibr_target.hpp"
#include "liespline/vision/aprilgrid_detector.hpp"
#include "liespline/vision/asl_images.hpp"
#include "liespline/vision/image_file.hpp"
#include "number_checks.hpp"
#include "output_file.hpp"
#include "output_paths.hpp"
#include "output_set.hpp"
#include "parallel_jobs.hpp"
#include "subcommands.hpp"

namespace liespline::cli {
namespace {

struct DetectCommandOptions {
  std::string cams_dir, target_path, out_path;
  std::optional<std::string> cams_path;
  int threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  bool quiet = false;
};

/// One image to detect: its camera and its place in that camera's list.
struct DetectionJob {
  std::size_t camera = 0;
  std::size_t image = 0;
};

/// What is counted per camera for the summary.
struct CameraTally {
  int images = 0, accepted = 0, too_few_tags = 0, inconsistent = 0;
  long long corners = 0, tags_outside_grid = 0, tags_seen_twice = 0;
};

/// Detects every job's image with `threads` detectors, the results in job order. With a camchain,
/// camera c's images must have its resolution and its intrinsics serve the homography check.
std::vector<vision::AprilGridDetection> detect_all(const std::vector<vision::AslCamera>& cameras,
                                                   const std::vector<DetectionJob>& jobs,
                                                   const calibration::CalibrationTarget& target,
                                                   const std::optional<io::KalibrCamchain>& chain, int threads,
                                                   bool show_progress) {
  std::vector<vision::AprilGridDetection> results(jobs.size());
  // (jobs is never empty: every camera lists an image)
  std::vector<vision::AprilGridDetector> detectors;
  for (int k = 0; k < std::min<int>(threads, static_cast<int>(jobs.size())); ++k) detectors.emplace_back(target);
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
  return results;
}

std::string summary_line(const std::string& name, const CameraTally& t) {
  std::ostringstream out;
  out << name << ": " << t.images << " images, " << t.accepted << " frames accepted, "
      << t.too_few_tags + t.inconsistent << " rejected (" << t.too_few_tags << " too few tags, " << t.inconsistent
      << " inconsistent geometry), " << t.corners << " corners; tags ignored: " << t.tags_outside_grid
      << " outside the grid, " << t.tags_seen_twice << " seen twice\n";
  return out.str();
}

void run_detect(const DetectCommandOptions& o) {
  check_output_paths({{"--out", o.out_path}});  // before any image is read
  const calibration::CalibrationTarget target = io::read_kalibr_target(std::filesystem::path(o.target_path));
  std::optional<io::KalibrCamchain> chain;
  if (o.cams_path) chain = io::read_kalibr_camchain(std::filesystem::path(*o.cams_path));
  const std::filesystem::path mav0(o.cams_dir);
  const std::vector<vision::AslCamera> cameras = vision::read_asl_cameras(
      chain ? vision::asl_camera_folders(mav0, static_cast<int>(chain->cameras.size())) : vision::asl_camera_folders(mav0));

  std::vector<DetectionJob> jobs;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    for (std::size_t i = 0; i < cameras[c].images.size(); ++i) jobs.push_back({c, i});
  }
  const bool show_progress = !o.quiet && ::isatty(STDERR_FILENO) == 1;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<vision::AprilGridDetection> results = detect_all(cameras, jobs, target, chain, o.threads, show_progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<CameraTally> tallies(cameras.size());
  std::vector<io::CornerFrame> frames;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const vision::AprilGridDetection& d = results[j];
    CameraTally& t = tallies[jobs[j].camera];
    ++t.images;
    t.tags_outside_grid += d.tags_outside_grid;
    t.tags_seen_twice += d.tags_seen_twice;
    switch (d.rejection) {
      case vision::FrameRejection::kNone:
        ++t.accepted;
        t.corners += static_cast<long long>(d.corners.size());
        frames.push_back(d.corner_frame(cameras[jobs[j].camera].images[jobs[j].image].t_ns, static_cast<int>(jobs[j].camera)));
        break;
      case vision::FrameRejection::kTooFewTags: ++t.too_few_tags; break;
      case vision::FrameRejection::kInconsistentGeometry: ++t.inconsistent; break;
    }
  }
  std::string summary;
  for (std::size_t c = 0; c < cameras.size(); ++c) summary += summary_line("cam" + std::to_string(c), tallies[c]);
  if (frames.empty()) {
    throw io::FormatError("the target " + o.target_path + " matches none of the " + std::to_string(jobs.size()) +
                          " images in " + o.cams_dir + " (every frame rejected); is it the board that was recorded?\n" +
                          summary + "nothing written to " + o.out_path);
  }
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    if (tallies[c].accepted == 0) {
      std::fprintf(stderr, "liespline detect: warning: cam%zu: the target was found in none of its %d images\n", c,
                   tallies[c].images);
    }
  }
  // The file's order: by (time, camera); the jobs are by camera, then time.
  std::stable_sort(frames.begin(), frames.end(), [](const io::CornerFrame& a, const io::CornerFrame& b) {
    return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.camera < b.camera;
  });
  OutputSet outputs;
  io::write_corner_observations(outputs.add(o.out_path), frames);
  outputs.commit();
  if (o.quiet) return;
  std::ostringstream text;
  text << summary << "time: " << fixed(seconds, 3) << " s for " << jobs.size() << " images ("
       << fixed(seconds > 0.0 ? double(jobs.size()) / seconds : 0.0, 1) << " frames/s, "
       << std::min<std::size_t>(std::size_t(o.threads), jobs.size()) << " threads)\n"
       << "wrote " << o.out_path << "\n";
  std::cout << text.str();
  std::cout.flush();
  if (!std::cout) throw io::FileError("writing to standard output failed; the summary is incomplete");
}

}  // namespace

void add_detect_command(CLI::App& app) {
  auto o = std::make_shared<DetectCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "detect", "AprilGrid corners in every image of an ASL recording's cameras (mav0/camN), as the corner file of "
                "`liespline calibrate --corners`");
  cmd->add_option("--cams-dir", o->cams_dir,
                  "the ASL folder holding cam0, cam1, ...: camN/data.csv ('#timestamp [ns],filename') and "
                  "camN/data/<filename> (8- or 16-bit PNG, gray or colour)")
      ->type_name("mav0")
      ->required();
  cmd->add_option("--target", o->target_path, "the calibration target, Kalibr aprilgrid yaml")
      ->type_name("aprilgrid.yaml")
      ->required();
  cmd->add_option("--out", o->out_path,
                  std::string("the corners: CSV 'timestamp_ns,camera,corner_id,u,v' (the image's stamp, camera index, "
                              "Kalibr corner id, pixel with the top-left pixel centre at (0, 0)); ") +
                      kOutputFileHelp)
      ->type_name("corners.csv")
      ->required();
  cmd->add_option("--cams", o->cams_path,
                  "Kalibr camchain.yaml: its cameras are cam0 .. camN-1 of --cams-dir, their images must have its "
                  "resolution, and the frames' geometry check runs on the intrinsics' bearings (exact for fisheye "
                  "lenses; without it the check fits pixels, exact for undistorted images only)")
      ->type_name("camchain.yaml");
  cmd->add_option("--threads", o->threads, "detection threads, one detector each (default: the hardware's threads)")
      ->check(integer_in(1, 1024))
      ->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress bar and no summary (errors and warnings are still printed)");
  cmd->footer(
      "Every camN folder of --cams-dir is read (without --cams), in index order: camN is camera N in the output.\n"
      "A frame is rejected when fewer than 4 tags are found or its corners fail the homography check; tags with\n"
      "ids outside the grid or decoded twice are ignored. Both are counted in the summary (stdout). If every\n"
      "frame is rejected, the target does not match the board: exit status 1 and no file. A progress bar goes\n"
      "to stderr when it is a terminal (not with --quiet).");
  cmd->callback([o] { run_detect(*o); });
}

}  // namespace liespline::cli
