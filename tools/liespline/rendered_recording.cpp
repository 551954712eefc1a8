#include "rendered_recording.hpp"

#include <cmath>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "liespline/io/euroc.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "liespline/vision/aprilgrid_renderer.hpp"
#include "liespline/vision/png_codec.hpp"
#include "number_checks.hpp"
#include "output_paths.hpp"
#include "parallel_jobs.hpp"

namespace liespline::cli {
namespace {

namespace fs = std::filesystem;

void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw io::FileError("cannot write '" + path.string() + "'");
}

/// The exposure must fit in a frame period (a camera cannot expose longer) and its half in the
/// frame margin (the trajectory begins that margin before the first exposure's time and ends it
/// after the last row's).
void check_exposure_time(const CalibrationRecording& recording, double exposure_time_s) {
  const double period_s = 1.0 / recording.options.camera_rate_hz;
  const double limit_s = std::min(period_s, 2.0 * ns_to_seconds(recording.options.frame_margin_ns));
  if (!(std::isfinite(exposure_time_s) && exposure_time_s >= 0.0 && exposure_time_s <= limit_s)) {
    throw InvalidArgument("--render-exposure: " + shortest(exposure_time_s) + " s is invalid; it must be in [0, " +
                          shortest(limit_s) + "] s (the frame period and twice the trajectory's " +
                          shortest(ns_to_seconds(recording.options.frame_margin_ns)) + " s margin)");
  }
}

}  // namespace

std::vector<Exposure> recording_exposures(const CalibrationRecording& recording) {
  const auto& simulated = recording.simulated;
  std::vector<Exposure> exposures;
  for (std::size_t c = 0; c < simulated.cameras.size(); ++c) {
    for (const TimeNs t : simulated.exposure_times_ns) {
      exposures.push_back({int(c), t, t - simulated.cameras[c].time_offset_ns});
    }
  }
  return exposures;
}

vision::GrayImage render_exposure(const CalibrationRecording& recording, const std::vector<Exposure>& exposures,
                                  std::size_t k, const RenderSettings& settings) {
  const Exposure& e = exposures[k];
  const simulation::SimulatedCamera& camera = recording.simulated.cameras[std::size_t(e.camera)];
  // τ [s] after the image's IMU time, in integer ns as the simulator rounds a row's time.
  const auto T_c_t_at = [&](double tau_s) {
    const PoseKinematics<double> pose =
        pose_kinematics<kValue>(recording.simulated.trajectory, e.t_imu_ns + TimeNs(std::llround(tau_s * 1e9)));
    return camera.T_c_i * SE3d(pose.rotation, pose.position).inverse();  // world = target
  };
  const vision::AprilGridExposure exposure{.exposure_time_s = settings.exposure_time_s,
                                           .sub_exposures = settings.sub_exposures,
                                           .line_delay_s = camera.line_delay_s};
  vision::AprilGridRenderOptions options;
  options.supersampling = settings.supersampling;
  options.vignetting = settings.vignetting;
  options.noise_sigma = settings.noise_sigma;
  // One noise stream per image, from the recording's seed: the same images for any thread count.
  options.noise_seed = recording.options.seed * 1'000'003u + k;
  return vision::render_aprilgrid(camera.intrinsics, recording.options.target, T_c_t_at, exposure, options);
}

void check_rendered_folder(const fs::path& directory) {
  std::error_code error;
  if (fs::exists(directory / "mav0", error)) {
    throw io::FileError("--render: '" + (directory / "mav0").string() +
                        "' exists already; remove it or choose another --out-dir (the images of two recordings "
                        "must not mix)");
  }
}

StagedImageFolder::StagedImageFolder(StagedImageFolder&& other) noexcept
    : staging_(std::move(other.staging_)), target_(std::move(other.target_)), images_(other.images_),
      pending_(other.pending_) {
  other.pending_ = false;
}

StagedImageFolder::~StagedImageFolder() {
  std::error_code ignored;
  if (pending_) fs::remove_all(staging_, ignored);
}

void StagedImageFolder::commit() {
  std::error_code error;
  fs::rename(staging_, target_, error);
  if (error) {
    throw io::FileError("cannot rename '" + staging_.string() + "' to '" + target_.string() + "': " + error.message());
  }
  pending_ = false;
}

StagedImageFolder render_recording_images(const CalibrationRecording& recording, const fs::path& directory,
                                          const RenderSettings& settings, bool show_progress) {
  const auto& simulated = recording.simulated;
  check_exposure_time(recording, settings.exposure_time_s);
  const std::vector<Exposure> exposures = recording_exposures(recording);
  check_rendered_folder(directory);
  create_output_directory(directory);
  const fs::path staging_path = directory / (".mav0.partial-" + std::to_string(::getpid()));
  std::error_code ignored;
  fs::remove_all(staging_path, ignored);
  StagedImageFolder staging(staging_path, directory / "mav0", exposures.size());

  for (std::size_t c = 0; c < simulated.cameras.size(); ++c) {
    const fs::path camera_dir = staging_path / ("cam" + std::to_string(c));
    create_output_directory(camera_dir / "data");
    std::ofstream index(camera_dir / "data.csv");
    index << "#timestamp [ns],filename\n";
    for (const Exposure& e : exposures) {
      if (e.camera == int(c)) index << e.stamp_ns << "," << e.stamp_ns << ".png\n";
    }
    index.close();
    if (!index) throw io::FileError("cannot write '" + (camera_dir / "data.csv").string() + "'");
  }
  create_output_directory(staging_path / "imu0");
  io::write_euroc_imu(staging_path / "imu0" / "data.csv", simulated.imu.measurements);

  // Images in parallel, each written by the worker that drew it.
  run_parallel_jobs(
      exposures.size(), settings.threads,
      [&](std::size_t k, int) {
        const Exposure& e = exposures[k];
        write_bytes(staging_path / ("cam" + std::to_string(e.camera)) / "data" / (std::to_string(e.stamp_ns) + ".png"),
                    vision::encode_png(render_exposure(recording, exposures, k, settings)));
      },
      show_progress ? "render" : nullptr);
  return staging;
}

}  // namespace liespline::cli
