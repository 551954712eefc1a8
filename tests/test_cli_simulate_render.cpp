// `liespline simulate --calibration --render`: the ASL folder (camN/data.csv, camN/data/<t>.png,
// imu0/data.csv) with one image per exposure and camera, whose AprilGrid the detector finds where
// corners.csv says the corners are (--pixel-sigma 0: the exact projections), with no wrong ids;
// the same images whatever the thread count; motion blur, vignetting and a rolling shutter that
// change the images but not where their corners are found; an exposure too long and an existing
// mav0 refused before anything is written; end to end, render → detect → calibrate: the true
// T_c_i and τ_c within 3σ; and calibrate --cams-dir, which detects itself, caches the detections
// beside --out and reads the cache on a rerun while the images, target and cameras are unchanged.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "liespline/core/time.hpp"
#include "liespline/io/corner_observations.hpp"
#include "liespline/io/euroc.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/io/kalibr_target.hpp"
#include "liespline/vision/aprilgrid_detector.hpp"
#include "liespline/vision/image_file.hpp"
#include "test_support/cli_fixture.hpp"

namespace liespline {
namespace {

namespace fs = std::filesystem;
using test::quoted;
using test::read_text;

using SimulateRender = test::CliTest;

std::vector<std::uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The rows of an ASL data.csv after its header.
std::vector<std::string> index_rows(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> rows;
  std::getline(in, line);
  EXPECT_EQ(line, "#timestamp [ns],filename") << path;
  while (std::getline(in, line)) rows.push_back(line);
  return rows;
}

/// The images of a rendered recording in `out` by (camera, stamp), checking that every exposure
/// of both cameras has its data.csv row and its image, stamped on the camera's clock.
std::map<std::pair<int, TimeNs>, fs::path> recording_images(const fs::path& out, std::size_t exposures) {
  std::map<std::pair<int, TimeNs>, fs::path> images;
  for (int c = 0; c < 2; ++c) {
    const fs::path dir = out / "mav0" / ("cam" + std::to_string(c));
    const std::vector<std::string> rows = index_rows(dir / "data.csv");
    EXPECT_EQ(rows.size(), exposures) << "cam" << c;
    for (const std::string& row : rows) {
      const std::string stamp = row.substr(0, row.find(','));
      EXPECT_EQ(row, stamp + "," + stamp + ".png");
      EXPECT_TRUE(fs::is_regular_file(dir / "data" / (stamp + ".png"))) << row;
      images[{c, std::stoll(stamp)}] = dir / "data" / (stamp + ".png");
    }
  }
  return images;
}

/// The detector's corners in a recording's images against its corners.csv (--pixel-sigma 0: the
/// exact projections, each at its row's time).
struct DetectedCorners {
  std::size_t frames = 0, expected = 0, found = 0, wrong = 0;  ///< wrong: beyond 1 px
  double sum_squares = 0.0;
  double rms() const { return std::sqrt(sum_squares / double(std::max<std::size_t>(found, 1))); }
};

DetectedCorners detect_in_images(const fs::path& out, const std::map<std::pair<int, TimeNs>, fs::path>& images) {
  const io::KalibrCamchain chain = io::read_kalibr_camchain(out / "camchain.yaml");
  const calibration::CalibrationTarget target = io::read_kalibr_target(out / "aprilgrid.yaml");
  const std::vector<io::CornerFrame> frames = io::read_corner_observations(out / "corners.csv");
  DetectedCorners detected;
  detected.frames = frames.size();
  for (const io::CornerFrame& frame : frames) {
    const auto image_path = images.find({frame.camera, frame.t_ns});
    if (image_path == images.end()) {
      ADD_FAILURE() << "no image for the frame at " << frame.t_ns << " of cam" << frame.camera;
      continue;
    }
    const vision::GrayImage image = vision::read_gray_image(image_path->second);
    const CameraIntrinsics& camera = chain.cameras[std::size_t(frame.camera)].intrinsics;
    EXPECT_EQ(image.width, camera.width);
    EXPECT_EQ(image.height, camera.height);
    const vision::AprilGridDetection detection = vision::detect_aprilgrid(image, target, camera);
    std::map<int, Eigen::Vector2d> exact;
    for (const io::CornerPixel& c : frame.corners) exact[c.corner_id] = c.pixel;
    detected.expected += frame.corners.size();
    for (const io::CornerPixel& c : detection.corners) {
      const auto truth_pixel = exact.find(c.corner_id);
      // A corner the simulator left out (outside the image, its frame's view limits) may still be
      // drawn; only the ones it kept have a reference.
      if (truth_pixel == exact.end()) continue;
      const double error = (c.pixel - truth_pixel->second).norm();
      if (error > 1.0) ++detected.wrong;
      detected.sum_squares += error * error;
      ++detected.found;
    }
  }
  return detected;
}

// Four exposures per second for 1 s: a few images per camera, enough to see every check.
constexpr const char* kRecording = "simulate --calibration --render --duration 1.2 --camera-rate 4 --pixel-sigma 0 "
                                   "--render-noise 2 --seed 5 --quiet";

TEST_F(SimulateRender, AnAslFolderWhoseImagesShowTheCornersOfTheRecording) {
  const fs::path out = dir_ / "rec";
  const test::ToolRun r = run(std::string(kRecording) + " --render-threads 2 --out-dir " + quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json truth = nlohmann::json::parse(read_text(out / "truth.json"));
  const std::size_t exposures = truth["exposures"];
  ASSERT_GT(exposures, 2u);
  ASSERT_EQ(io::read_kalibr_camchain(out / "camchain.yaml").cameras.size(), 2u);
  const std::map<std::pair<int, TimeNs>, fs::path> images = recording_images(out, exposures);
  EXPECT_EQ(io::read_euroc_imu(out / "mav0" / "imu0" / "data.csv").samples.size(),
            io::read_euroc_imu(out / "imu0.csv").samples.size());

  // The detector on the images against corners.csv, which holds the exact projections here.
  const DetectedCorners detected = detect_in_images(out, images);
  ASSERT_GT(detected.frames, 0u);
  ASSERT_GT(detected.found, 0u);
  std::cout << "rendered recording: " << detected.found << " of " << detected.expected << " corners found in "
            << detected.frames << " frames, RMS " << detected.rms() << " px, " << detected.wrong << " beyond 1 px\n";
  EXPECT_EQ(detected.wrong, 0u);
  EXPECT_LT(detected.rms(), 0.1);
  EXPECT_GT(double(detected.found), 0.8 * double(detected.expected));

  // One thread draws the same images (one noise stream per image).
  const fs::path again = dir_ / "again";
  ASSERT_EQ(run(std::string(kRecording) + " --render-threads 1 --out-dir " + quoted(again)).status, 0);
  for (const auto& [key, path] : images) {
    const fs::path other = again / fs::relative(path, out);
    EXPECT_EQ(read_bytes(other), read_bytes(path)) << other;
  }
}

// Motion blur, vignetting and a rolling shutter: the images differ from the sharp ones, and the
// detector still finds the corners where corners.csv has them, each at its row's time (the
// simulator's and the renderer's rolling shutter agree). Two exposures per camera: the rolling
// shutter casts each row on its own, and the sub-exposures multiply the cost.
TEST_F(SimulateRender, BlurVignettingAndARollingShutterChangeTheImagesNotTheirCorners) {
  const std::string recording = "simulate --calibration --render --duration 1.2 --camera-rate 2 --pixel-sigma 0 "
                                "--render-noise 0 --seed 5 --quiet --out-dir ";
  const fs::path sharp = dir_ / "sharp", moving = dir_ / "moving";
  ASSERT_EQ(run(recording + quoted(sharp)).status, 0);
  const test::ToolRun r = run(recording + quoted(moving) +
                              " --line-delay 2e-5 --render-exposure 0.004 --render-sub-exposures 2 "
                              "--render-vignetting 0.3");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json truth = nlohmann::json::parse(read_text(moving / "truth.json"));
  EXPECT_EQ(truth["cameras"][1]["line_delay_s"].get<double>(), 2e-5);
  const std::map<std::pair<int, TimeNs>, fs::path> images = recording_images(moving, truth["exposures"]);
  std::size_t compared = 0;
  for (const auto& [key, path] : images) {
    const fs::path sharp_image = sharp / fs::relative(path, moving);
    if (!fs::exists(sharp_image)) continue;  // the readout ends the rolling-shutter recording earlier
    EXPECT_NE(vision::read_gray_image(path).pixels, vision::read_gray_image(sharp_image).pixels) << path;
    ++compared;
  }
  EXPECT_GT(compared, 0u);

  const DetectedCorners detected = detect_in_images(moving, images);
  ASSERT_GT(detected.found, 0u);
  std::cout << "blurred, vignetted, rolling-shutter recording: " << detected.found << " of " << detected.expected
            << " corners found in " << detected.frames << " frames, RMS " << detected.rms() << " px, "
            << detected.wrong << " beyond 1 px\n";
  EXPECT_EQ(detected.wrong, 0u);
  EXPECT_LT(detected.rms(), 0.2);
  EXPECT_GT(double(detected.found), 0.7 * double(detected.expected));
}

TEST_F(SimulateRender, AnExposureLongerThanTheRecordingCoversIsRefused) {
  const test::ToolRun r = run(std::string(kRecording) + " --render-exposure 0.3 --out-dir " + quoted(dir_ / "rec"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--render-exposure: 0.3 s is invalid; it must be in [0, 0.2] s"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "rec" / "corners.csv"));
  const test::ToolRun vignetting = run(std::string(kRecording) + " --render-vignetting 1.5 --out-dir " +
                                       quoted(dir_ / "rec"));
  EXPECT_NE(vignetting.status, 0);
  EXPECT_NE(vignetting.err.find("--render-vignetting"), std::string::npos) << vignetting.err;
}

// Sanitizer and Debug builds (LIESPLINE_SHORT_FITS) draw an image in seconds, not milliseconds: a
// shorter, sparser recording there (the checks are the same).
#ifdef LIESPLINE_SHORT_FITS
constexpr const char* kEndToEnd = "--duration 3 --camera-rate 6";
#else
constexpr const char* kEndToEnd = "--duration 6 --camera-rate 10";
#endif

// The images of a rendered recording, through detect and calibrate: the calibration from the
// detected corners has the truth within 3σ, as from the simulated corners (test_cli_calibrate).
// The detector's corners are good to ~0.08 px (docs/detection.md): calibrate gets σ = 0.1 px.
TEST_F(SimulateRender, RenderDetectCalibrateRecoversTheTruth) {
  const fs::path rec = dir_ / "rec", corners = dir_ / "detected.csv", out = dir_ / "camchain-imucam.yaml",
                 report = dir_ / "report.json";
  ASSERT_EQ(run(std::string("simulate --calibration --render ") + kEndToEnd + " --seed 11 --quiet --out-dir " +
                quoted(rec)).status,
            0);
  const test::ToolRun detect = run("detect --cams-dir " + quoted(rec / "mav0") + " --target " +
                                   quoted(rec / "aprilgrid.yaml") + " --cams " + quoted(rec / "camchain.yaml") +
                                   " --quiet --out " + quoted(corners));
  ASSERT_EQ(detect.status, 0) << detect.err;
  const test::ToolRun calibrate =
      run("calibrate --target " + quoted(rec / "aprilgrid.yaml") + " --cams " + quoted(rec / "camchain.yaml") +
          " --imu " + quoted(rec / "imu.yaml") + " --imu-data " + quoted(rec / "mav0" / "imu0" / "data.csv") +
          " --corners " + quoted(corners) + " --pixel-sigma 0.1 --quiet --out " + quoted(out) + " --report-json " +
          quoted(report));
  ASSERT_EQ(calibrate.status, 0) << calibrate.err;
  EXPECT_TRUE(calibrate.err.empty()) << calibrate.err;  // no warning
  const io::KalibrCamchain truth = io::read_kalibr_camchain(rec / "truth-camchain-imucam.yaml");
  const io::KalibrCamchain ours = io::read_kalibr_camchain(out);
  const nlohmann::json result = nlohmann::json::parse(read_text(report))["result"];
  ASSERT_EQ(ours.cameras.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    SCOPED_TRACE("cam" + std::to_string(c));
    const nlohmann::json& camera = result["cameras"][c];
    ASSERT_TRUE(camera["camera_from_imu_sigma"].is_object()) << camera.dump();
    const Eigen::Matrix<double, 6, 1> delta =
        (ours.cameras[c].T_cam_imu->pose.inverse() * truth.cameras[c].T_cam_imu->pose).log();
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(delta[i]), 3.0 * camera["camera_from_imu_sigma"]["translation"][i].get<double>()) << i;
      EXPECT_LE(std::abs(delta[3 + i]), 3.0 * camera["camera_from_imu_sigma"]["rotation"][i].get<double>()) << i;
    }
    const double tau_error_s = ns_to_seconds(*ours.cameras[c].timeshift_cam_imu_ns - *truth.cameras[c].timeshift_cam_imu_ns);
    EXPECT_LE(std::abs(tau_error_s), 3.0 * camera["time_offset_sigma_s"].get<double>());
    std::cout << "render -> detect -> calibrate, cam" << c << ": |dp| " << 1e3 * delta.head<3>().norm() << " mm, |dR| "
              << delta.tail<3>().norm() * 180.0 / std::numbers::pi << " deg, dtau " << 1e3 * tau_error_s
              << " ms; reprojection RMS " << camera["reprojection_rms_px"].get<double>() << " px over "
              << camera["corners"].get<int>() << " corners\n";
  }

  // The same from the folder: calibrate detects as detect does (the cache is detect's file,
  // comments aside), and the IMU defaults to mav0/imu0/data.csv: the same calibration.
  const fs::path direct = dir_ / "direct" / "camchain-imucam.yaml";
  fs::create_directories(direct.parent_path());
  const std::string from_folder = "calibrate --target " + quoted(rec / "aprilgrid.yaml") + " --cams " +
                                  quoted(rec / "camchain.yaml") + " --imu " + quoted(rec / "imu.yaml") +
                                  " --cams-dir " + quoted(rec / "mav0") + " --pixel-sigma 0.1 --out " + quoted(direct);
  const test::ToolRun first = run(from_folder + " --quiet");
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_TRUE(first.err.empty()) << first.err;
  const fs::path cache = dir_ / "direct" / "camchain-imucam.corners.csv";
  ASSERT_TRUE(fs::exists(cache));
  const auto rows = [](const fs::path& file) { return io::corner_observation_rows(io::read_corner_observations(file)); };
  const auto cached_rows = rows(cache), detected_rows = rows(corners);
  ASSERT_EQ(cached_rows.size(), detected_rows.size());
  for (std::size_t i = 0; i < cached_rows.size(); ++i) {
    ASSERT_EQ(cached_rows[i].t_ns, detected_rows[i].t_ns) << i;
    ASSERT_EQ(cached_rows[i].corner_id, detected_rows[i].corner_id) << i;
    ASSERT_EQ(cached_rows[i].pixel, detected_rows[i].pixel) << i;
  }
  EXPECT_EQ(read_text(direct), read_text(out));
  const test::ToolRun rerun = run(from_folder);
  ASSERT_EQ(rerun.status, 0) << rerun.err;
  EXPECT_NE(rerun.out.find("detections: read from the cache " + cache.string()), std::string::npos) << rerun.out;
  EXPECT_EQ(read_text(direct), read_text(out));
}

// The cache on a recording too short to calibrate (the solve refuses it; the cache is written
// before the solve): a current cache is read instead of the images, which is seen by breaking an
// image behind its back (same size, same modification time: nothing the fingerprint sees);
// --redetect, or a changed modification time, detects again and meets the broken image.
TEST_F(SimulateRender, CalibrateFromTheFolderCachesItsDetections) {
  const fs::path rec = dir_ / "rec", out = dir_ / "calib" / "chain.yaml", cache = dir_ / "calib" / "chain.corners.csv";
  ASSERT_EQ(run(std::string(kRecording) + " --out-dir " + quoted(rec)).status, 0);
  fs::create_directories(out.parent_path());
  const std::string calibrate = "calibrate --target " + quoted(rec / "aprilgrid.yaml") + " --cams " +
                                quoted(rec / "camchain.yaml") + " --imu " + quoted(rec / "imu.yaml") + " --cams-dir " +
                                quoted(rec / "mav0") + " --quiet --out " + quoted(out);
  const test::ToolRun first = run(calibrate);
  EXPECT_NE(first.status, 0);  // too few frames for a calibration
  EXPECT_NE(first.err.find("frames"), std::string::npos) << first.err;
  ASSERT_TRUE(fs::exists(cache)) << first.err;
  EXPECT_FALSE(fs::exists(out));
  const std::string cached = read_text(cache);
  EXPECT_EQ(cached.rfind("timestamp_ns,camera,corner_id,u,v\n# liespline detection cache v1 ", 0), 0u) << cached;
  EXPECT_NE(cached.find("# cam1: "), std::string::npos) << cached;

  const std::string listed = index_rows(rec / "mav0" / "cam0" / "data.csv").front();  // "<t>,<file>"
  const fs::path image = rec / "mav0" / "cam0" / "data" / listed.substr(listed.find(',') + 1);
  ASSERT_TRUE(fs::exists(image)) << image;
  const auto size = fs::file_size(image);
  const auto modified = fs::last_write_time(image);
  std::ofstream(image, std::ios::binary) << std::string(size, '\0');
  fs::last_write_time(image, modified);
  const test::ToolRun from_cache = run(calibrate);
  EXPECT_NE(from_cache.status, 0);
  EXPECT_EQ(from_cache.err.find(image.filename().string()), std::string::npos) << from_cache.err;
  EXPECT_EQ(read_text(cache), cached);

  const test::ToolRun redetect = run(calibrate + " --redetect");
  EXPECT_NE(redetect.status, 0);
  EXPECT_NE(redetect.err.find(image.filename().string()), std::string::npos) << redetect.err;
  fs::last_write_time(image, modified + std::chrono::seconds(1));
  const test::ToolRun stale = run(calibrate);
  EXPECT_NE(stale.status, 0);
  EXPECT_NE(stale.err.find(image.filename().string()), std::string::npos) << stale.err;
  EXPECT_EQ(read_text(cache), cached);  // a failed detection leaves the old cache as it was
}

TEST_F(SimulateRender, CalibrateTakesEitherCornersOrAFolder) {
  const std::string files = "calibrate --target t.yaml --cams c.yaml --imu i.yaml --out o.yaml";
  const test::ToolRun neither = run(files + " --imu-data imu.csv");
  EXPECT_NE(neither.status, 0);
  EXPECT_NE(neither.err.find("--corners or --cams-dir is required"), std::string::npos) << neither.err;
  const test::ToolRun both = run(files + " --imu-data imu.csv --corners c.csv --cams-dir mav0");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
  const test::ToolRun no_imu = run(files + " --corners c.csv");
  EXPECT_NE(no_imu.status, 0);
  EXPECT_NE(no_imu.err.find("--imu-data is required with --corners"), std::string::npos) << no_imu.err;
  const test::ToolRun redetect = run(files + " --imu-data imu.csv --corners c.csv --redetect");
  EXPECT_NE(redetect.status, 0);
  EXPECT_NE(redetect.err.find("--cams-dir"), std::string::npos) << redetect.err;
}

TEST_F(SimulateRender, AnExistingImageFolderIsRefusedBeforeAnythingIsWritten) {
  const fs::path out = dir_ / "rec";
  fs::create_directories(out / "mav0");
  const test::ToolRun r = run(std::string(kRecording) + " --out-dir " + quoted(out));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("exists already"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "corners.csv"));
  EXPECT_TRUE(fs::is_empty(out / "mav0"));
}

TEST_F(SimulateRender, ACheckerboardCannotBeRendered) {
  const fs::path board = dir_ / "checkerboard.yaml";
  std::ofstream(board) << "target_type: 'checkerboard'\ntargetCols: 6\ntargetRows: 7\nrowSpacingMeters: 0.06\n"
                          "colSpacingMeters: 0.06\n";
  const test::ToolRun r = run(std::string(kRecording) + " --target " + quoted(board) + " --out-dir " +
                              quoted(dir_ / "rec"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("AprilGrids only"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace liespline
