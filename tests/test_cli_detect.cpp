// `liespline detect` on a small ASL folder rendered at known poses (2 cameras × 6 images, 3 in
// sanitizer builds, 512 × 512: cam0 an undistorted pinhole, cam1 TUM-VI's equidistant fisheye; one
// image a 16-bit PNG, one a colour PNG): the corners it writes against the exact projections
// (RMS < 0.1 px, no wrong ids), the same file for 1 and 2 threads, the summary's counts, and the
// bad input it must name: a missing image, a corrupt or truncated PNG, rows out of order, empty
// folders, a gap in the camera folders, an image of the wrong size, a target yaml of another board.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/camera/camera_models.hpp"
#include "liespline/io/corner_observations.hpp"
#include "liespline/io/kalibr_camchain.hpp"
#include "liespline/io/kalibr_target.hpp"
#include "liespline/vision/aprilgrid_renderer.hpp"
#include "test_support/aprilgrid_scenes.hpp"
#include "test_support/cli_fixture.hpp"

namespace liespline {
namespace {

namespace fs = std::filesystem;
using calibration::AprilGrid;
using calibration::CalibrationTarget;
using test::quoted;

// Sanitizer and unoptimised builds draw fewer views (rendering is there about 30 times slower,
// 4 s a view); the checks stay the same.
#ifdef LIESPLINE_SHORT_FITS
constexpr int kImagesPerCamera = 3;
#else
constexpr int kImagesPerCamera = 6;
#endif
const std::string kImages = std::to_string(kImagesPerCamera) + " images";
constexpr TimeNs kFirstStamp = 1'403'715'273'262'142'976;  // EuRoC-like stamps
constexpr TimeNs kFramePeriod = 50'000'000;
constexpr int kSixteenBitCamera = 1, kSixteenBitImage = 2;  // written as a 16-bit PNG
constexpr int kColourCamera = 0, kColourImage = 1;          // written as a BGR PNG

struct View {
  int camera;
  TimeNs t_ns;
  SE3d T_c_t;
  vision::GrayImage image;
};

std::vector<CameraIntrinsics> scene_cameras() {
  return {test::camera_of(CameraModelKind::kPinhole), test::camera_of(CameraModelKind::kPinholeEquidistant)};
}

// Rendered once per process: each test writes them into its own folder.
const std::vector<View>& rendered_views() {
  static const std::vector<View> views = [] {
    const CalibrationTarget target = test::tum_vi_board();
    const std::vector<CameraIntrinsics> cameras = scene_cameras();
    std::vector<View> result;
    for (int c = 0; c < int(cameras.size()); ++c) {
      const double distance = 0.002 * test::centre_focal_length_px(cameras[std::size_t(c)]);
      for (int k = 0; k < kImagesPerCamera; ++k) {
        const double tilt = 0.1 * k, heading = 1.1 * k + 0.4 * c, roll = 0.15 * k - 0.3;
        const SE3d T_c_t = test::pose_looking_at_board(target, distance, tilt, heading, roll);
        result.push_back({c, kFirstStamp + k * kFramePeriod, T_c_t,
                          vision::render_aprilgrid(cameras[std::size_t(c)], target, T_c_t)});
      }
    }
    return result;
  }();
  return views;
}

enum class PngKind { kGray8, kGray16, kColour };

void write_png(const fs::path& path, const vision::GrayImage& image, PngKind kind = PngKind::kGray8) {
  cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat written = gray;
  if (kind == PngKind::kGray16) gray.convertTo(written, CV_16UC1, 257.0);  // g -> 257 g: its top byte is g
  if (kind == PngKind::kColour) cv::merge(std::vector<cv::Mat>{gray, gray, gray}, written);
  ASSERT_TRUE(cv::imwrite(path.string(), written)) << path;
}

class CliDetect : public test::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    mav0_ = dir_ / "mav0";
    for (int c = 0; c < 2; ++c) {
      const fs::path cam = mav0_ / ("cam" + std::to_string(c));
      fs::create_directories(cam / "data");
      std::ofstream csv(cam / "data.csv");
      csv << "#timestamp [ns],filename\n";
      for (int k = 0; k < kImagesPerCamera; ++k) {
        const View& view = rendered_views()[std::size_t(c * kImagesPerCamera + k)];
        const std::string name = std::to_string(view.t_ns) + ".png";
        csv << view.t_ns << "," << name << "\n";
        const PngKind kind = c == kSixteenBitCamera && k == kSixteenBitImage ? PngKind::kGray16
                             : c == kColourCamera && k == kColourImage      ? PngKind::kColour
                                                                            : PngKind::kGray8;
        write_png(cam / "data" / name, view.image, kind);
      }
    }
    io::KalibrCamchain chain;
    for (const CameraIntrinsics& camera : scene_cameras()) {
      io::KalibrCamera kalibr;
      kalibr.intrinsics = camera;
      chain.cameras.push_back(kalibr);
    }
    std::ofstream camchain(dir_ / "camchain.yaml");
    io::write_kalibr_camchain(camchain, chain);
    std::ofstream target(dir_ / "aprilgrid.yaml");
    io::write_kalibr_target(target, test::tum_vi_board());
  }

  /// `detect` on mav0_ with the target and camchain, writing `out`, plus `extra` arguments.
  test::ToolRun detect(const std::string& out, const std::string& extra = "") const {
    return run("detect --cams-dir " + quoted(mav0_) + " --target " + quoted(dir_ / "aprilgrid.yaml") + " --cams " +
               quoted(dir_ / "camchain.yaml") + " --out " + quoted(dir_ / out) + " " + extra);
  }

  fs::path image_path(int camera, int k) const {
    return mav0_ / ("cam" + std::to_string(camera)) / "data" /
           (std::to_string(rendered_views()[std::size_t(camera * kImagesPerCamera + k)].t_ns) + ".png");
  }

  fs::path mav0_;
};

TEST_F(CliDetect, CornersMatchTheExactProjections) {
  const test::ToolRun r = detect("corners.csv", "--threads 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("cam0: " + kImages + ", " + std::to_string(kImagesPerCamera) + " frames accepted, 0 rejected"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cam1: " + kImages + ", " + std::to_string(kImagesPerCamera) + " frames accepted, 0 rejected"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 outside the grid, 0 seen twice"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames/s"), std::string::npos) << r.out;
  // Noiseless renders: each camera's median noise at the estimator's resolution (vision/image_noise.hpp).
  const std::regex noiseless("image noise sigma 0\\.0[0-9] grey levels \\(median\\)");
  EXPECT_EQ(std::distance(std::sregex_iterator(r.out.begin(), r.out.end(), noiseless), std::sregex_iterator()), 2) << r.out;

  const CalibrationTarget target = test::tum_vi_board();
  const std::vector<CameraIntrinsics> cameras = scene_cameras();
  std::map<std::pair<int, TimeNs>, SE3d> truth;
  for (const View& view : rendered_views()) truth.emplace(std::make_pair(view.camera, view.t_ns), view.T_c_t);
  io::CornerObservationLimits limits;
  limits.corner_count = target.corner_count();
  limits.camera_count = 2;
  const std::vector<io::CornerFrame> frames = io::read_corner_observations(dir_ / "corners.csv", limits);
  ASSERT_EQ(frames.size(), 2u * kImagesPerCamera);
  int corners = 0, wrong_ids = 0;
  std::map<int, int> corners_per_camera;
  std::map<int, double> squares_per_camera;
  for (const io::CornerFrame& frame : frames) {
    const auto pose = truth.find({frame.camera, frame.t_ns});
    ASSERT_NE(pose, truth.end()) << "frame at " << frame.t_ns << " of camera " << frame.camera << " is no image's";
    for (const io::CornerPixel& corner : frame.corners) {
      Eigen::Vector2d exact;
      ASSERT_TRUE(cameras[std::size_t(frame.camera)].project(pose->second * target.corner_position(corner.corner_id), &exact));
      const double error = (corner.pixel - exact).norm();
      ++corners;
      if (error > 1.0) {
        ++wrong_ids;
        continue;
      }
      ++corners_per_camera[frame.camera];
      squares_per_camera[frame.camera] += error * error;
    }
  }
  EXPECT_EQ(wrong_ids, 0) << "of " << corners;
  for (int c = 0; c < 2; ++c) {
    ASSERT_GT(corners_per_camera[c], kImagesPerCamera * 100) << "cam" << c;  // of 144 a view: most of them
    const double rms = std::sqrt(squares_per_camera[c] / corners_per_camera[c]);
    std::printf("cam%d: %d corners, RMS %.4f px against the exact projections\n", c, corners_per_camera[c], rms);
    EXPECT_LT(rms, 0.1) << "cam" << c;
  }
  // The frames of both cameras at one stamp, cam0 first (the file is by time, then camera).
  EXPECT_EQ(frames[0].camera, 0);
  EXPECT_EQ(frames[1].camera, 1);
  EXPECT_EQ(frames[0].t_ns, frames[1].t_ns);
}

TEST_F(CliDetect, OneAndTwoThreadsWriteTheSameFile) {
  const test::ToolRun one = detect("one.csv", "--threads 1 --quiet");
  const test::ToolRun two = detect("two.csv", "--threads 2 --quiet");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_TRUE(one.out.empty()) << one.out;  // --quiet
  const std::string text = test::read_text(dir_ / "one.csv");
  EXPECT_GT(text.size(), 1000u);
  EXPECT_EQ(text, test::read_text(dir_ / "two.csv"));
}

TEST_F(CliDetect, WithoutCamchainEveryCameraFolderIsRead) {
  // No intrinsics: the homography runs on pixels, exact for the undistorted images only, and the
  // images' size is not checked; both cameras are read all the same.
  fs::remove_all(mav0_ / "cam1");
  const test::ToolRun r = run("detect --cams-dir " + quoted(mav0_) + " --target " + quoted(dir_ / "aprilgrid.yaml") +
                              " --out " + quoted(dir_ / "corners.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("cam0: " + kImages), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("cam1"), std::string::npos) << r.out;
}

TEST_F(CliDetect, GapInTheCameraFoldersIsNamed) {
  fs::rename(mav0_ / "cam1", mav0_ / "cam2");
  const test::ToolRun r = run("detect --cams-dir " + quoted(mav0_) + " --target " + quoted(dir_ / "aprilgrid.yaml") +
                              " --out " + quoted(dir_ / "corners.csv"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("'" + mav0_.string() + "' has cam2 but no cam1"), std::string::npos) << r.err;
  // With a camchain of two cameras, cam1 is required by name.
  const test::ToolRun with_chain = detect("corners.csv");
  EXPECT_EQ(with_chain.status, 1);
  EXPECT_NE(with_chain.err.find("camera folder '" + (mav0_ / "cam1").string() + "' does not exist"), std::string::npos)
      << with_chain.err;
}

TEST_F(CliDetect, MissingImageIsNamedWithItsRow) {
  fs::remove(image_path(1, 2));
  const test::ToolRun r = detect("corners.csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find((mav0_ / "cam1" / "data.csv").string() + ":4:"), std::string::npos) << r.err;  // header + row 3
  EXPECT_NE(r.err.find(image_path(1, 2).string() + "' does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "corners.csv"));
}

TEST_F(CliDetect, CorruptPngIsNamed) {
  test::write_text(image_path(0, 2), "\x89PNG\r\n\x1a\n this is not an image, only garbage bytes \x01\x02\x03");
  for (const char* threads : {"1", "2"}) {
    const test::ToolRun r = detect("corners.csv", std::string("--threads ") + threads);
    EXPECT_EQ(r.status, 1) << threads;
    EXPECT_NE(r.err.find("image '" + image_path(0, 2).string() + "'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("cannot be decoded"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find((mav0_ / "cam0" / "data.csv").string() + ":4"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "corners.csv"));
  }
  // A PNG cut off halfway (its header intact, the pixel data short).
  const std::string whole = test::read_text(image_path(1, 1));
  test::write_text(image_path(0, 2), test::read_text(image_path(0, 1)));
  test::write_text(image_path(1, 1), whole.substr(0, whole.size() / 2));
  const test::ToolRun truncated = detect("corners.csv");
  EXPECT_EQ(truncated.status, 1);
  EXPECT_NE(truncated.err.find("image '" + image_path(1, 1).string() + "' (listed at " +
                               (mav0_ / "cam1" / "data.csv").string() + ":3) cannot be decoded"),
            std::string::npos)
      << truncated.err;
}

TEST_F(CliDetect, RowsOutOfOrderAreNamed) {
  const fs::path csv = mav0_ / "cam0" / "data.csv";
  std::vector<std::string> lines = test::split(test::read_text(csv), '\n');
  std::swap(lines[2], lines[3]);  // rows 2 and 3
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  test::write_text(csv, text);
  const test::ToolRun r = detect("corners.csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(csv.string() + ":4:1: time stamp"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("earlier than the previous row's"), std::string::npos) << r.err;

  lines[3] = lines[2];  // a duplicate stamp
  text.clear();
  for (const std::string& line : lines) text += line + "\n";
  test::write_text(csv, text);
  const test::ToolRun duplicate = detect("corners.csv");
  EXPECT_EQ(duplicate.status, 1);
  EXPECT_NE(duplicate.err.find(csv.string() + ":4:1: time stamp"), std::string::npos) << duplicate.err;
  EXPECT_NE(duplicate.err.find("the same as the previous row's"), std::string::npos) << duplicate.err;
}

TEST_F(CliDetect, EmptyFoldersAreNamed) {
  const fs::path empty = dir_ / "empty_mav0";
  fs::create_directories(empty);
  const test::ToolRun r = run("detect --cams-dir " + quoted(empty) + " --target " + quoted(dir_ / "aprilgrid.yaml") +
                              " --out " + quoted(dir_ / "corners.csv"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("'" + empty.string() + "' holds no camera folder"), std::string::npos) << r.err;

  test::write_text(mav0_ / "cam1" / "data.csv", "#timestamp [ns],filename\n");
  const test::ToolRun no_rows = detect("corners.csv");
  EXPECT_EQ(no_rows.status, 1);
  EXPECT_NE(no_rows.err.find((mav0_ / "cam1" / "data.csv").string() + ":2:"), std::string::npos) << no_rows.err;
  EXPECT_NE(no_rows.err.find("no images listed"), std::string::npos) << no_rows.err;

  fs::remove(mav0_ / "cam1" / "data.csv");
  const test::ToolRun no_csv = detect("corners.csv");
  EXPECT_EQ(no_csv.status, 1);
  EXPECT_NE(no_csv.err.find("'" + (mav0_ / "cam1" / "data.csv").string() + "'"), std::string::npos) << no_csv.err;
  EXPECT_FALSE(fs::exists(dir_ / "corners.csv"));
}

TEST_F(CliDetect, ImageOfAnotherSizeThanTheCamchainIsNamed) {
  write_png(image_path(1, 0), vision::GrayImage(640, 480, 200));
  const test::ToolRun r = detect("corners.csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("image '" + image_path(1, 0).string() + "'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is 640 x 480 pixels; cam1's resolution in --cams is 512 x 512"), std::string::npos) << r.err;
}

TEST_F(CliDetect, TargetOfAnotherBoardIsAnError) {
  // A 3 × 3 grid for the 6 × 6 board: tags 9..35 lie outside it and each frame keeps too few
  // (or an inconsistent set): every frame is rejected, and nothing is written.
  std::ofstream(dir_ / "aprilgrid.yaml") << "target_type: 'aprilgrid'\ntagCols: 3\ntagRows: 3\ntagSize: 0.088\n"
                                            "tagSpacing: 0.3\n";
  const test::ToolRun r = detect("corners.csv");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.err.find("the target " + (dir_ / "aprilgrid.yaml").string() + " matches none of the " + std::to_string(2 * kImagesPerCamera) + " images"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(" outside the grid"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(" 0 outside the grid"), std::string::npos) << r.err;  // they were counted
  EXPECT_FALSE(fs::exists(dir_ / "corners.csv"));
}

}  // namespace
}  // namespace liespline
