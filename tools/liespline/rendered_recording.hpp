#pragma once
// What `simulate --calibration --render` adds: the recording's images, rendered (vision/
// aprilgrid_renderer.hpp) at every exposure of every camera along the true motion, as the ASL
// folder a EuRoC or TUM-VI calibration sequence ships:
//
//   mav0/camN/data.csv          #timestamp [ns],filename   (camera N's clock, t_imu − τ_c)
//   mav0/camN/data/<t>.png      8-bit grayscale, the camchain's resolution
//   mav0/imu0/data.csv          the IMU measurements (EuRoC CSV, as imu0.csv)
//
// Each image is exposed as the simulator sees its corners: camera c's image stamped t_cam is
// drawn along T_c_t(τ) = T_c_i·T_w_i(t_cam + τ_c + τ)⁻¹ (world = target), row r at τ = r·δ_c
// (the simulated camera's line delay, `simulate --line-delay`: a rolling shutter when > 0), over
// an exposure of `exposure_time_s` centred on that time (motion blur when > 0; the stamp is the
// middle of row 0's exposure), vignetting and pixel noise on top (vision/aprilgrid_renderer.hpp).
// The corners in a sharp image are the exact projections that corners.csv holds before its pixel
// noise, with a rolling shutter each at its own row's time, as the simulator solves it.

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <thread>
#include <utility>
#include <vector>

#include "calibration_recording.hpp"
#include "liespline/vision/gray_image.hpp"

namespace liespline::cli {

struct RenderSettings {
  double noise_sigma = 2.0;  ///< Gaussian pixel noise [grey levels], >= 0
  int supersampling = 4;     ///< S × S samples per edge pixel
  /// Exposure time e [s] (0: sharp), at most the frame period and twice the simulator's frame
  /// margin (the trajectory must cover it), in `sub_exposures` samples.
  double exposure_time_s = 0.0;
  int sub_exposures = 8;
  double vignetting = 0.0;   ///< the corners' brightness falls to 1 − vignetting, in [0, 1]
  int threads = int(std::max(1u, std::thread::hardware_concurrency()));  ///< images rendered at once, >= 1
};

/// One image of the recording: camera `camera` at the IMU time of an exposure.
struct Exposure {
  int camera;
  TimeNs t_imu_ns;
  TimeNs stamp_ns;  ///< the camera's clock: t_imu − τ_c
};

/// Every camera's exposures, camera after camera, each in time order (the images' index k).
/// InvalidArgument for a camera with a rolling shutter (the renderer draws global shutters only).
std::vector<Exposure> recording_exposures(const CalibrationRecording& recording);

/// Image k of recording_exposures: the target seen from the true pose, with the image's own noise
/// stream (from the recording's seed and k), so the same image for any thread count.
vision::GrayImage render_exposure(const CalibrationRecording& recording, const std::vector<Exposure>& exposures,
                                  std::size_t k, const RenderSettings& settings);

/// `directory`/mav0 must not exist yet (io::FileError naming it otherwise), so that a rerun never
/// mixes two recordings' images.
void check_rendered_folder(const std::filesystem::path& directory);

/// `directory`/mav0 rendered under a temporary name beside it: commit() renames it into place,
/// and it is removed if never committed (so that the recording's files and its images are written
/// all or none: render, write the other files, commit).
class StagedImageFolder {
 public:
  StagedImageFolder(std::filesystem::path staging, std::filesystem::path target, std::size_t images)
      : staging_(std::move(staging)), target_(std::move(target)), images_(images) {}
  StagedImageFolder(StagedImageFolder&& other) noexcept;
  StagedImageFolder(const StagedImageFolder&) = delete;
  StagedImageFolder& operator=(const StagedImageFolder&) = delete;
  ~StagedImageFolder();

  std::size_t images() const { return images_; }
  const std::filesystem::path& target() const { return target_; }
  /// io::FileError when the rename fails.
  void commit();

 private:
  std::filesystem::path staging_, target_;
  std::size_t images_;
  bool pending_ = true;
};

/// Renders the images of every camera into a StagedImageFolder for `directory`/mav0, with a
/// progress bar on stderr if `show_progress`. InvalidArgument for a checkerboard target or an
/// exposure time the recording cannot cover (naming it and the limit); io::FileError when a file
/// cannot be written (nothing is left behind).
StagedImageFolder render_recording_images(const CalibrationRecording& recording, const std::filesystem::path& directory,
                                          const RenderSettings& settings, bool show_progress);

}  // namespace liespline::cli
