// `liespline detect`: the AprilGrid corners of every image of an ASL recording's cameras
// (mav0/camN/data.csv), written as the corner file `liespline calibrate --corners` reads
// (recording_detection.hpp: the detection, parallel and deterministic).

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "liespline/io/io_errors.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/io/corner_observations.hpp"
#include "liespline/io/kalibr_target.hpp"
#include "number_checks.hpp"
#include "output_file.hpp"
#include "output_paths.hpp"
#include "output_set.hpp"
#include "recording_detection.hpp"
#include "subcommands.hpp"

namespace liespline::cli {
namespace {

struct DetectCommandOptions {
  std::string cams_dir, target_path, out_path;
  std::optional<std::string> cams_path;
  int threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  bool quiet = false;
};

void run_detect(const DetectCommandOptions& o) {
  check_output_paths({{"--out", o.out_path}});  // before any image is read
  const calibration::CalibrationTarget target = io::read_kalibr_target(std::filesystem::path(o.target_path));
  std::optional<io::KalibrCamchain> chain;
  if (o.cams_path) chain = io::read_kalibr_camchain(std::filesystem::path(*o.cams_path));
  const std::filesystem::path mav0(o.cams_dir);
  const std::vector<vision::AslCamera> cameras = read_recording_cameras(mav0, chain);
  const bool show_progress = !o.quiet && ::isatty(STDERR_FILENO) == 1;
  const RecordingDetections detections = detect_recording(cameras, target, chain, o.threads, show_progress);
  check_target_found(detections, o.target_path, mav0, "nothing written to " + o.out_path, "liespline detect");
  OutputSet outputs;
  io::write_corner_observations(outputs.add(o.out_path), detections.frames);
  outputs.commit();
  if (o.quiet) return;
  std::ostringstream text;
  for (const std::string& line : detections.summary_lines()) text << line << "\n";
  const double seconds = detections.seconds;
  text << "time: " << fixed(seconds, 3) << " s for " << detections.images << " images ("
       << fixed(seconds > 0.0 ? double(detections.images) / seconds : 0.0, 1) << " frames/s, " << detections.threads
       << " threads)\n"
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
