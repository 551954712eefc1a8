// `liespline detect`: the AprilGrid corners of every image of an ASL recording's cameras
// (mav0/camN/data.csv), written as the corner file `liespline calibrate --corners` reads.
//
// The images are detected in parallel (image_detection.hpp: one AprilGridDetector per thread,
// the file the same for any thread count). An error in an image stops the run at the first
// failing image in listing order (the images before it are still detected, those after it are
// skipped), so the message does not depend on the threads either.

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
#include "image_detection.hpp"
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

/// Detects every job's image with `threads` detectors, the results in job order. With a camchain,
/// camera c's images must have its resolution and its intrinsics serve the homography check.
std::vector<vision::AprilGridDetection> detect_all(const std::vector<vision::AslCamera>& cameras,
                                                   const std::vector<DetectionJob>& jobs,
                                                   const calibration::CalibrationTarget& target,
                                                   const std::optional<io::KalibrCamchain>& chain, int threads,
                                                   bool show_progress) {
  const auto read = [&](std::size_t j) {
    const vision::AslCamera& camera = cameras[jobs[j].camera];
    const std::size_t i = jobs[j].image;
    vision::GrayImage image = vision::read_gray_image(camera.images[i].path, "listed at " + camera.listed_at(i));
    if (chain) {
      const CameraIntrinsics& intrinsics = chain->cameras[jobs[j].camera].intrinsics;
      if (image.width != intrinsics.width || image.height != intrinsics.height) {
        throw io::FormatError("image '" + camera.images[i].path.string() + "' (listed at " + camera.listed_at(i) +
                              ") is " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                              " pixels; cam" + std::to_string(jobs[j].camera) + "'s resolution in --cams is " +
                              std::to_string(intrinsics.width) + " x " + std::to_string(intrinsics.height));
      }
    }
    return image;
  };
  const auto intrinsics = [&](std::size_t j) -> std::optional<CameraIntrinsics> {
    if (!chain) return std::nullopt;
    return chain->cameras[jobs[j].camera].intrinsics;
  };
  return detect_images(jobs.size(), target, threads, read, intrinsics, show_progress ? "detect" : nullptr);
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

  std::vector<ImageSource> sources;
  for (const DetectionJob& job : jobs) sources.push_back({job.camera, cameras[job.camera].images[job.image].t_ns});
  const DetectionSummary detected = summarise_detections(results, sources, cameras.size());
  const std::vector<CameraTally>& tallies = detected.cameras;
  const std::vector<io::CornerFrame>& frames = detected.frames;  // by (time, camera), the file's order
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
