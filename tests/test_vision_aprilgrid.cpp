// The vision layer on rendered images: render_aprilgrid draws a Kalibr AprilGrid through each
// camera model at known poses, detect_aprilgrid finds it; every corner id must sit within 1 px of
// its exact projection (no wrong ids), the corners' RMS against the exact projections must stay
// below 0.1 px, and nearly all corners of a board in full view must be found. Then what the
// detector must refuse: hidden tags, a target yaml of another size, a board seen twice, blank
// and empty images, bad arguments.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/camera/camera_models.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/vision/aprilgrid_detector.hpp"
#include "liespline/vision/aprilgrid_pattern.hpp"
#include "liespline/vision/aprilgrid_renderer.hpp"
#include "test_support/aprilgrid_scenes.hpp"
#include "test_support/exception_message.hpp"

namespace liespline::vision {
namespace {

using calibration::AprilGrid;
using calibration::CalibrationTarget;
using test::message_of;

using test::camera_of;
using test::kSize;
using test::pose_looking_at_board;
using test::tum_vi_board;

struct Accuracy {
  int detected = 0;
  int visible = 0;    // corners whose exact projection lies in the image, at least 4 px inside
  int wrong_ids = 0;  // detected more than 1 px from their id's projection
  double sum_squares = 0.0;
  double rms() const { return std::sqrt(sum_squares / std::max(detected - wrong_ids, 1)); }
};

void accumulate(const AprilGridDetection& detection, const CameraIntrinsics& camera, const CalibrationTarget& target,
                const SE3d& T_c_t, Accuracy* accuracy) {
  for (int id = 0; id < target.corner_count(); ++id) {
    Eigen::Vector2d pixel;
    if (camera.project(T_c_t * target.corner_position(id), &pixel) && pixel.x() > 3.5 && pixel.y() > 3.5 &&
        pixel.x() < kSize - 4.5 && pixel.y() < kSize - 4.5) {
      ++accuracy->visible;
    }
  }
  for (const io::CornerPixel& corner : detection.corners) {
    ++accuracy->detected;
    Eigen::Vector2d exact;
    ASSERT_TRUE(camera.project(T_c_t * target.corner_position(corner.corner_id), &exact)) << corner.corner_id;
    const double error = (corner.pixel - exact).norm();
    if (error > 1.0) {
      ++accuracy->wrong_ids;
      ADD_FAILURE() << "corner " << corner.corner_id << " detected at " << corner.pixel.transpose()
                    << ", its projection is at " << exact.transpose();
    } else {
      accuracy->sum_squares += error * error;
    }
  }
}

class EveryCameraModel : public ::testing::TestWithParam<CameraModelKind> {};

TEST_P(EveryCameraModel, CornersMatchTheirExactProjections) {
  const CameraIntrinsics camera = camera_of(GetParam());
  const CalibrationTarget target = tum_vi_board();
  // Tags of about 44 px at the image centre (about 0.002 m per pixel of focal length).
  const double distance = 0.002 * test::centre_focal_length_px(camera);
  struct View {
    double tilt, heading, roll;
  };
  // Two moderate views and a steep one (40° at a fisheye's short distance: the far tags are seen at
  // about 65° and come out 12 px wide, too narrow a junction for some of their corners).
#ifndef LIESPLINE_SHORT_FITS
  const std::vector<View> views = {{0.05, 0.3, 0.2}, {0.55, 0.8, -0.6}, {0.7, 3.6, 2.8}};
#else
  // Sanitizer and unoptimised builds: the tilted moderate view alone (the iterative undistortion
  // of radtan and equidistant makes each frame take seconds there); the checks stay the same.
  const std::vector<View> views = {{0.55, 0.8, -0.6}};
#endif
  Accuracy accuracy;
  for (const View& view : views) {
    const SE3d T_c_t = pose_looking_at_board(target, distance, view.tilt, view.heading, view.roll);
    const GrayImage image = render_aprilgrid(camera, target, T_c_t);
    const AprilGridDetection detection = detect_aprilgrid(image, target, camera);
    ASSERT_TRUE(detection.accepted()) << detection.why_rejected;
    EXPECT_EQ(detection.tags_outside_grid, 0);
    EXPECT_EQ(detection.tags_seen_twice, 0);
    EXPECT_LT(detection.homography_rms_px, 0.2);
    Accuracy view_accuracy;
    accumulate(detection, camera, target, T_c_t, &view_accuracy);
    // The whole board is in view: at a moderate angle nearly every corner is found, at the steep
    // one most (measured: 72 % through eucm, 85 % through ds, at least 90 % through the others).
    const double found_fraction = view.tilt < 0.6 ? 0.9 : 0.7;
    EXPECT_GE(view_accuracy.detected, found_fraction * view_accuracy.visible) << "tilt " << view.tilt;
    accuracy.detected += view_accuracy.detected;
    accuracy.visible += view_accuracy.visible;
    accuracy.wrong_ids += view_accuracy.wrong_ids;
    accuracy.sum_squares += view_accuracy.sum_squares;
  }
  std::printf("[ vision   ] %-20s corners %d of %d visible, wrong ids %d, RMS %.4f px\n",
              camera_model_kind_name(camera.kind).c_str(), accuracy.detected, accuracy.visible, accuracy.wrong_ids,
              accuracy.rms());
  EXPECT_EQ(accuracy.wrong_ids, 0);
  EXPECT_LT(accuracy.rms(), 0.1);
}

INSTANTIATE_TEST_SUITE_P(Models, EveryCameraModel, ::testing::ValuesIn(camera_model_kinds()),
                         [](const auto& info) {
                           std::string name = camera_model_kind_name(info.param);
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// ---- the pattern against Kalibr's printed board ----

// Tag 0's code in Kalibr's kalibr_create_target_pdf (t36h11[0]) and its rule: the printed data
// cell in row r from the top and column c from the left is white where bit 35 − (6r + c) is set.
TEST(AprilGridPattern, TagZeroIsPrintedAsKalibrPrintsIt) {
  const AprilGrid grid{6, 6, 0.088, 0.3};
  const AprilGridPattern pattern(grid, 0.044);
  const std::uint64_t kalibr_code_0 = 0xd5d628584ull;
  const double cell = grid.tag_size_m / 10.0;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      const bool white = ((kalibr_code_0 >> (35 - (6 * r + c))) & 1u) != 0;
      const double x = (c + 2 + 0.5) * cell;
      const double y = (7 - r + 0.5) * cell;  // row 0 is the top data row, at the largest y
      EXPECT_EQ(pattern.shade_at(x, y), white ? BoardShade::kWhite : BoardShade::kBlack) << "row " << r << " col " << c;
    }
  }
}

TEST(AprilGridPattern, BordersGapsCornerSquaresAndMargin) {
  const AprilGrid grid{6, 6, 0.088, 0.3};
  const AprilGridPattern pattern(grid, 0.044);
  const double T = 0.088, gap = 0.3 * 0.088, pitch = T + gap;
  EXPECT_EQ(pattern.shade_at(0.015, 0.05), BoardShade::kBlack);                     // two-cell border (0.0176 m)
  EXPECT_EQ(pattern.shade_at(T + 0.5 * gap, 0.05), BoardShade::kWhite);             // gap between tags 0 and 1
  EXPECT_EQ(pattern.shade_at(T + 0.5 * gap, T + 0.5 * gap), BoardShade::kBlack);    // square at a crossing
  EXPECT_EQ(pattern.shade_at(-0.5 * gap, -0.5 * gap), BoardShade::kBlack);          // square off tag 0's outer corner
  EXPECT_EQ(pattern.shade_at(-0.5 * gap, 0.05), BoardShade::kWhite);                // beside tag 0: no square
  EXPECT_EQ(pattern.shade_at(6 * pitch - 0.5 * gap, 6 * pitch - 0.5 * gap), BoardShade::kBlack);  // the last square
  EXPECT_EQ(pattern.shade_at(-gap - 0.02, 0.05), BoardShade::kWhite);               // the white margin
  EXPECT_EQ(pattern.shade_at(-gap - 0.05, 0.05), BoardShade::kOffBoard);
  EXPECT_EQ(pattern.shade_at(6 * pitch + 0.05, 0.05), BoardShade::kOffBoard);
  // A hidden tag is blank, border included; its neighbour's squares stay.
  const AprilGridPattern hidden(grid, 0.044, {0});
  EXPECT_EQ(hidden.shade_at(0.015, 0.05), BoardShade::kWhite);
  EXPECT_EQ(hidden.shade_at(T + 0.5 * gap, T + 0.5 * gap), BoardShade::kBlack);
}

// ---- what the detector must refuse or count ----

struct Scene {
  CameraIntrinsics camera = camera_of(CameraModelKind::kPinhole);
  CalibrationTarget target = tum_vi_board();
  SE3d T_c_t = pose_looking_at_board(tum_vi_board(), 0.62, 0.3, 0.5, 0.3);
};

TEST(AprilGridDetection, HiddenTagsAreMissingAndTooFewRejectTheFrame) {
  const Scene scene;
  AprilGridRenderOptions render;
  render.hidden_tags = {0, 7, 14, 21, 28, 35};
  const AprilGridDetection detection =
      detect_aprilgrid(render_aprilgrid(scene.camera, scene.target, scene.T_c_t, render), scene.target, scene.camera);
  ASSERT_TRUE(detection.accepted()) << detection.why_rejected;
  EXPECT_EQ(detection.tags_found, 30);
  for (const io::CornerPixel& corner : detection.corners) {
    const int tag = scene.target.tag_of_corner(corner.corner_id);
    EXPECT_TRUE(std::find(render.hidden_tags.begin(), render.hidden_tags.end(), tag) == render.hidden_tags.end()) << tag;
  }
  Accuracy accuracy;
  accumulate(detection, scene.camera, scene.target, scene.T_c_t, &accuracy);
  EXPECT_EQ(accuracy.wrong_ids, 0);
  EXPECT_GE(accuracy.detected, 110);
  // What the calibration reads: one frame of the corner file, ids increasing.
  const io::CornerFrame frame = detection.corner_frame(1'700'000'000'000'000'000, 1);
  EXPECT_EQ(frame.t_ns, 1'700'000'000'000'000'000);
  EXPECT_EQ(frame.camera, 1);
  ASSERT_EQ(frame.corners.size(), detection.corners.size());
  EXPECT_TRUE(std::is_sorted(frame.corners.begin(), frame.corners.end(),
                             [](const auto& a, const auto& b) { return a.corner_id < b.corner_id; }));

  // Three tags left: fewer than min_tags = 4.
  render.hidden_tags.clear();
  for (int tag = 3; tag < 36; ++tag) render.hidden_tags.push_back(tag);
  const AprilGridDetection three =
      detect_aprilgrid(render_aprilgrid(scene.camera, scene.target, scene.T_c_t, render), scene.target, scene.camera);
  EXPECT_EQ(three.rejection, FrameRejection::kTooFewTags);
  EXPECT_EQ(three.tags_found, 3);
  EXPECT_TRUE(three.corners.empty());
  EXPECT_NE(three.why_rejected.find("3 usable tags"), std::string::npos) << three.why_rejected;
  // With min_tags = 3 the same frame is used.
  AprilGridDetectionOptions options;
  options.min_tags = 3;
  const AprilGridDetection accepted = detect_aprilgrid(
      render_aprilgrid(scene.camera, scene.target, scene.T_c_t, render), scene.target, scene.camera, options);
  EXPECT_TRUE(accepted.accepted()) << accepted.why_rejected;
  EXPECT_EQ(accepted.corners.size(), 12u);
}

TEST(AprilGridDetection, ATargetYamlThatDoesNotMatchTheBoardIsRejected) {
  const Scene scene;
  const GrayImage image = render_aprilgrid(scene.camera, scene.target, scene.T_c_t);
  // A 4 × 4 grid: tags 16..35 lie outside it, and tags 0..15 would sit elsewhere on a 4 × 4 board.
  const CalibrationTarget smaller(AprilGrid{4, 4, 0.088, 0.3});
  const AprilGridDetection four = detect_aprilgrid(image, smaller, scene.camera);
  EXPECT_EQ(four.tags_outside_grid, 20);
  EXPECT_EQ(four.tags_found, 16);
  EXPECT_EQ(four.rejection, FrameRejection::kInconsistentGeometry);
  EXPECT_GT(four.homography_rms_px, 1.0);
  EXPECT_TRUE(four.corners.empty());
  // The right ids with the wrong spacing (0.25 instead of 0.3): 2 px per gap at this distance.
  const CalibrationTarget other_spacing(AprilGrid{6, 6, 0.088, 0.25});
  const AprilGridDetection spacing = detect_aprilgrid(image, other_spacing, scene.camera);
  EXPECT_EQ(spacing.rejection, FrameRejection::kInconsistentGeometry) << spacing.homography_rms_px;
  // The same board geometry is accepted without intrinsics too (pinhole: the homography is exact).
  const AprilGridDetection pixels_only = detect_aprilgrid(image, scene.target);
  EXPECT_TRUE(pixels_only.accepted()) << pixels_only.why_rejected;
  EXPECT_LT(pixels_only.homography_rms_px, 0.2);
}

TEST(AprilGridDetection, TagsSeenTwiceAreIgnoredAndCounted) {
  // Two copies of the board side by side: each half of the image is rendered with its principal
  // point at that half's centre.
  const CalibrationTarget target = tum_vi_board();
  CameraIntrinsics left = camera_of(CameraModelKind::kPinhole);
  CameraIntrinsics right = left;
  left.parameters[2] = 128.0;
  right.parameters[2] = 384.0;
  const SE3d T_c_t = pose_looking_at_board(target, 1.25, 0.1, 0.0, 0.1);
  const GrayImage a = render_aprilgrid(left, target, T_c_t);
  GrayImage both = render_aprilgrid(right, target, T_c_t);
  for (int v = 0; v < kSize; ++v) {
    for (int u = 0; u < kSize / 2; ++u) both.at(u, v) = a.at(u, v);
  }
  const AprilGridDetection detection = detect_aprilgrid(both, target);
  EXPECT_GE(detection.tags_seen_twice, 60);  // both copies of nearly every tag
  EXPECT_EQ(detection.tags_seen_twice % 2, 0);
  EXPECT_EQ(detection.rejection, FrameRejection::kTooFewTags);
  EXPECT_TRUE(detection.corners.empty());
}

TEST(AprilGridDetection, BlankAndEmptyImagesGiveNoCorners) {
  const CalibrationTarget target = tum_vi_board();
  for (const std::uint8_t level : {std::uint8_t(0), std::uint8_t(128), std::uint8_t(255)}) {
    const AprilGridDetection detection = detect_aprilgrid(GrayImage(kSize, kSize, level), target);
    EXPECT_EQ(detection.rejection, FrameRejection::kTooFewTags) << int(level);
    EXPECT_EQ(detection.tags_found, 0);
    EXPECT_TRUE(detection.corners.empty());
  }
  const AprilGridDetection empty = detect_aprilgrid(GrayImage(), target);
  EXPECT_EQ(empty.rejection, FrameRejection::kTooFewTags);
  EXPECT_TRUE(empty.corners.empty());
}

TEST(AprilGridDetection, BadArgumentsNameTheValue) {
  const CalibrationTarget board = tum_vi_board();
  const CalibrationTarget checkerboard(calibration::Checkerboard{});
  const GrayImage image(64, 64, 255);
  EXPECT_NE(message_of<InvalidArgument>([&] { detect_aprilgrid(image, checkerboard); }).find("checkerboard"),
            std::string::npos);
  GrayImage broken = image;
  broken.pixels.pop_back();
  EXPECT_NE(message_of<InvalidArgument>([&] { detect_aprilgrid(broken, board); }).find("4095"), std::string::npos);
  const CameraIntrinsics camera = camera_of(CameraModelKind::kPinhole);  // 512 × 512
  EXPECT_NE(message_of<InvalidArgument>([&] { detect_aprilgrid(image, board, camera); }).find("512 x 512"),
            std::string::npos);
  AprilGridDetectionOptions options;
  options.min_tags = 0;
  EXPECT_NE(message_of<InvalidArgument>([&] { detect_aprilgrid(image, board, std::nullopt, options); }).find("min_tags 0"),
            std::string::npos);
  options = {};
  options.max_homography_rms_px = -1.0;
  EXPECT_NE(message_of<InvalidArgument>([&] { AprilGridDetector detector(board, options); }).find("-1"),
            std::string::npos);
  const CalibrationTarget too_many(AprilGrid{30, 20, 0.02, 0.3});  // 600 tags > 587 codes
  EXPECT_NE(message_of<InvalidArgument>([&] { AprilGridDetector detector(too_many); }).find("587"), std::string::npos);

  AprilGridRenderOptions render;
  render.supersampling = 0;
  EXPECT_NE(message_of<InvalidArgument>([&] { render_aprilgrid(camera, board, SE3d(), render); }).find("supersampling 0"),
            std::string::npos);
  render = {};
  render.hidden_tags = {36};
  EXPECT_NE(message_of<InvalidArgument>([&] { render_aprilgrid(camera, board, SE3d(), render); }).find("hidden tag 36"),
            std::string::npos);
  EXPECT_NE(message_of<InvalidArgument>([&] { render_aprilgrid(camera, checkerboard, SE3d()); }).find("checkerboard"),
            std::string::npos);
}

// Pixel noise: as many grey levels as asked for, the same for the same seed; the detector still
// places every corner it finds at its id.
TEST(AprilGridRendering, NoiseIsSeededAndTheDetectorCopesWithIt) {
  const Scene scene;
  const GrayImage clean = render_aprilgrid(scene.camera, scene.target, scene.T_c_t);
  AprilGridRenderOptions options;
  options.noise_sigma = 3.0;
  options.noise_seed = 7;
  const GrayImage noisy = render_aprilgrid(scene.camera, scene.target, scene.T_c_t, options);
  EXPECT_EQ(noisy.pixels, render_aprilgrid(scene.camera, scene.target, scene.T_c_t, options).pixels);
  options.noise_seed = 8;
  EXPECT_NE(noisy.pixels, render_aprilgrid(scene.camera, scene.target, scene.T_c_t, options).pixels);
  // The standard deviation of the difference over the mid-grey background (no clipping there).
  double sum = 0.0, sum_squares = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < clean.pixels.size(); ++i) {
    if (clean.pixels[i] != 128) continue;
    const double difference = double(noisy.pixels[i]) - 128.0;
    sum += difference;
    sum_squares += difference * difference;
    ++count;
  }
  ASSERT_GT(count, 50000);
  const double mean = sum / count;
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(sum_squares / count - mean * mean), 3.0, 0.05);  // rounding adds 1/12 to the variance

  const AprilGridDetection detection = detect_aprilgrid(noisy, scene.target, scene.camera);
  ASSERT_TRUE(detection.accepted()) << detection.why_rejected;
  Accuracy accuracy;
  accumulate(detection, scene.camera, scene.target, scene.T_c_t, &accuracy);
  std::printf("[ vision   ] pinhole-none with noise sigma 3: corners %d of %d, RMS %.4f px\n", accuracy.detected,
              accuracy.visible, accuracy.rms());
  EXPECT_EQ(accuracy.wrong_ids, 0);
  EXPECT_GE(accuracy.detected, 0.9 * accuracy.visible);

  options.noise_sigma = -1.0;
  EXPECT_NE(message_of<InvalidArgument>([&] { render_aprilgrid(scene.camera, scene.target, scene.T_c_t, options); })
                .find("noise_sigma -1"),
            std::string::npos);
}

// The threshold contrast chosen from the noise (aprilgrid_detector.hpp) stops libapriltag from
// segmenting the noise, which is only faster (bench_aprilgrid_detection): the corners are the
// ones libapriltag's default contrast 5 gives, and those of a contrast far above the noise's
// range, on noisy images of every camera model. The detection reports the noise it measured.
TEST(AprilGridDetection, TheThresholdContrastFromTheNoiseFindsTheSameCorners) {
  const CalibrationTarget target = tum_vi_board();
#ifndef LIESPLINE_SHORT_FITS
  const std::vector<CameraModelKind> kinds = {CameraModelKind::kPinholeRadtan, CameraModelKind::kPinholeEquidistant,
                                              CameraModelKind::kDoubleSphere};
  const std::vector<double> sigmas = {1.0, 3.0};
#else
  // Sanitizer builds: the fisheye with the smallest tags at the stronger noise (the contrast-5
  // detection of the noise is what takes the time there: 9 s for this one view).
  const std::vector<CameraModelKind> kinds = {CameraModelKind::kPinholeEquidistant};
  const std::vector<double> sigmas = {3.0};
#endif
  for (const CameraModelKind kind : kinds) {
    const CameraIntrinsics camera = camera_of(kind);
    const SE3d T_c_t = pose_looking_at_board(target, 0.002 * test::centre_focal_length_px(camera), 0.55, 0.8, -0.6);
    for (const double sigma : sigmas) {
      AprilGridRenderOptions render;
      render.noise_sigma = sigma;
      const GrayImage image = render_aprilgrid(camera, target, T_c_t, render);
      const AprilGridDetection automatic = detect_aprilgrid(image, target, camera);
      ASSERT_TRUE(automatic.accepted()) << automatic.why_rejected;
      EXPECT_NEAR(automatic.noise_sigma, std::sqrt(sigma * sigma + 1.0 / 12.0), 0.05 * sigma) << int(kind);
      EXPECT_GE(automatic.tags_found, 30) << int(kind) << " " << sigma;
      for (const int contrast : {5, 60}) {
        AprilGridDetectionOptions options;
        options.min_white_black_diff = contrast;
        const AprilGridDetection fixed = detect_aprilgrid(image, target, camera, options);
        ASSERT_EQ(fixed.corners.size(), automatic.corners.size()) << int(kind) << " " << sigma << " " << contrast;
        for (std::size_t i = 0; i < fixed.corners.size(); ++i) {
          EXPECT_EQ(fixed.corners[i].corner_id, automatic.corners[i].corner_id);
          EXPECT_EQ(fixed.corners[i].pixel, automatic.corners[i].pixel) << fixed.corners[i].corner_id;
        }
      }
    }
  }
  for (const int contrast : {-1, 256}) {
    AprilGridDetectionOptions options;
    options.min_white_black_diff = contrast;
    EXPECT_NE(message_of<InvalidArgument>([&] { AprilGridDetector detector(target, options); })
                  .find("min_white_black_diff " + std::to_string(contrast)),
              std::string::npos);
  }
}

TEST(AprilGridRendering, FromBehindTheBoardIsBlankAndTheDetectorFindsNothing) {
  const Scene scene;
  // The same camera mirrored through the board's plane: it sees the back of the paper.
  const SE3d flip(SO3d(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))), Eigen::Vector3d::Zero());
  const SE3d T_c_t = scene.T_c_t * flip;
  const GrayImage image = render_aprilgrid(scene.camera, scene.target, T_c_t);
  EXPECT_EQ(std::count(image.pixels.begin(), image.pixels.end(), std::uint8_t(0)), 0);  // no black anywhere
  EXPECT_GT(std::count(image.pixels.begin(), image.pixels.end(), std::uint8_t(255)), 10000);
  EXPECT_EQ(detect_aprilgrid(image, scene.target).tags_found, 0);
}

// ---- a moving camera: motion blur and rolling shutter; vignetting ----

// The scene's camera moving at a constant twist in its own frame: T_c_t(τ) = Exp(τ·ξ)·T_c_t(0),
// about 220 px/s of image motion at the corners (0.9 rad/s about a slanted axis, 0.3 m/s).
PoseAtTime moving_camera(const SE3d& T_c_t) {
  SE3d::Tangent twist;
  twist << 0.3, -0.1, 0.05, 0.4, -0.7, 0.35;
  return [T_c_t, twist](double tau_s) { return SE3d::exp(tau_s * twist) * T_c_t; };
}

/// The RMS of the detected corners against `reference(id)`, the exact pixel of corner `id`.
template <class Reference>
double rms_against(const AprilGridDetection& detection, Reference&& reference) {
  double sum = 0.0;
  for (const io::CornerPixel& corner : detection.corners) sum += (corner.pixel - reference(corner.corner_id)).squaredNorm();
  return std::sqrt(sum / double(std::max<std::size_t>(detection.corners.size(), 1)));
}

/// Pixels of an edge: neither black, white nor background.
long grey_pixels(const GrayImage& image) {
  return std::count_if(image.pixels.begin(), image.pixels.end(),
                       [](std::uint8_t level) { return level != 0 && level != 255 && level != 128; });
}

TEST(AprilGridRendering, VignettingScalesEveryLevelByOneMinusStrengthTimesRhoSquared) {
  Scene scene;
  // An odd size, so that a pixel sits on the image's centre ((W − 1)/2, (H − 1)/2) = (100, 80).
  scene.camera.width = 201;
  scene.camera.height = 161;
  scene.camera.parameters = {150.0, 150.0, 100.0, 80.0};
  const GrayImage plain = render_aprilgrid(scene.camera, scene.target, scene.T_c_t);
  AprilGridRenderOptions options;
  options.vignetting = 0.4;
  const GrayImage vignetted = render_aprilgrid(scene.camera, scene.target, scene.T_c_t, options);
  EXPECT_EQ(vignetted.at(100, 80), plain.at(100, 80));
  EXPECT_EQ(vignetted.at(0, 0), std::lround(0.6 * plain.at(0, 0)));
  EXPECT_EQ(vignetted.at(200, 160), std::lround(0.6 * plain.at(200, 160)));
  int darker = 0;
  for (int v = 0; v < plain.height; ++v) {
    for (int u = 0; u < plain.width; ++u) {
      const double rho_squared = ((u - 100.0) * (u - 100.0) + (v - 80.0) * (v - 80.0)) / (100.0 * 100.0 + 80.0 * 80.0);
      ASSERT_EQ(vignetted.at(u, v), std::lround(plain.at(u, v) * (1.0 - 0.4 * rho_squared))) << u << ", " << v;
      darker += vignetted.at(u, v) < plain.at(u, v);
    }
  }
  EXPECT_GT(darker, plain.width * plain.height / 2);
  // The moving overload applies it the same way.
  const auto still = [&](double) { return scene.T_c_t; };
  EXPECT_EQ(render_aprilgrid(scene.camera, scene.target, still, {.exposure_time_s = 0.01}, options).pixels,
            vignetted.pixels);
}

// A camera that does not move draws exactly the sharp image, blurred or rolling.
TEST(AprilGridRendering, AStillCameraBlursAndRollsToExactlyTheSharpImage) {
  const Scene scene;
  const GrayImage sharp = render_aprilgrid(scene.camera, scene.target, scene.T_c_t);
  const auto still = [&](double) { return scene.T_c_t; };
  EXPECT_EQ(render_aprilgrid(scene.camera, scene.target, still, {.exposure_time_s = 0.02, .sub_exposures = 3}).pixels,
            sharp.pixels);
  EXPECT_EQ(render_aprilgrid(scene.camera, scene.target, still, {.line_delay_s = 3e-5}).pixels, sharp.pixels);
  EXPECT_EQ(render_aprilgrid(scene.camera, scene.target, still,
                             {.exposure_time_s = 0.01, .sub_exposures = 2, .line_delay_s = 3e-5})
                .pixels,
            sharp.pixels);
  // e = 0 and δ = 0: the single-pose image at τ = 0, whatever the motion.
  EXPECT_EQ(render_aprilgrid(scene.camera, scene.target, moving_camera(scene.T_c_t), {}).pixels, sharp.pixels);
}

// Motion blur widens the edges; the detector finds the corners near their mid-exposure projections.
TEST(AprilGridRendering, MotionBlurWidensTheEdgesAndTheCornersStayAtMidExposure) {
  const Scene scene;
  const PoseAtTime pose_at = moving_camera(scene.T_c_t);
  const GrayImage sharp = render_aprilgrid(scene.camera, scene.target, pose_at(0.0));
  // 6 ms: about 1.3 px of motion at the corners (measured: 0.66 px between start and mid-exposure).
  const GrayImage blurred = render_aprilgrid(scene.camera, scene.target, pose_at, {.exposure_time_s = 0.006});
  const long sharp_grey = grey_pixels(sharp), blurred_grey = grey_pixels(blurred);
  EXPECT_GT(blurred_grey, 3 * sharp_grey / 2);  // measured 1.73 times

  const AprilGridDetection detection = detect_aprilgrid(blurred, scene.target, scene.camera);
  ASSERT_TRUE(detection.accepted()) << detection.why_rejected;
  const auto projection_at = [&](double tau_s) {
    return [&, tau_s](int id) {
      Eigen::Vector2d pixel;
      EXPECT_TRUE(scene.camera.project(pose_at(tau_s) * scene.target.corner_position(id), &pixel));
      return pixel;
    };
  };
  Accuracy accuracy;
  accumulate(detection, scene.camera, scene.target, pose_at(0.0), &accuracy);
  const double rms_start = rms_against(detection, projection_at(-0.003));
  std::printf("[ vision   ] blur 6 ms: grey pixels %ld -> %ld, corners %d of %d, RMS %.4f px against mid-exposure, "
              "%.4f px against the exposure's start\n",
              sharp_grey, blurred_grey, accuracy.detected, accuracy.visible, accuracy.rms(), rms_start);
  EXPECT_EQ(accuracy.wrong_ids, 0);
  EXPECT_GE(accuracy.detected, 0.9 * accuracy.visible);
  EXPECT_LT(accuracy.rms(), 0.15);
  EXPECT_GT(rms_start, 2.0 * accuracy.rms());
}

// Row r of a rolling-shutter image is row r of the global-shutter image at row r's time, blurred
// or not; the detected corners sit at their projections at their own row's time.
TEST(AprilGridRendering, RollingShutterRowsAreTheGlobalShutterRowsAtTheirTime) {
  const Scene scene;
  const PoseAtTime pose_at = moving_camera(scene.T_c_t);
  const double line_delay_s = 3e-5;  // 15 ms readout: about 3 px of motion from the top row to the bottom
  const GrayImage rolling = render_aprilgrid(scene.camera, scene.target, pose_at, {.line_delay_s = line_delay_s});
  const AprilGridExposure blur{.exposure_time_s = 0.004, .sub_exposures = 2};
  AprilGridExposure rolling_blur = blur;
  rolling_blur.line_delay_s = line_delay_s;
  const GrayImage rolling_blurred = render_aprilgrid(scene.camera, scene.target, pose_at, rolling_blur);
  const auto row_of = [](const GrayImage& image, int v) {
    return std::vector<std::uint8_t>(image.pixels.begin() + std::ptrdiff_t(v) * image.width,
                                     image.pixels.begin() + std::ptrdiff_t(v + 1) * image.width);
  };
#ifndef LIESPLINE_SHORT_FITS
  const std::vector<int> rows = {0, 130, 256, 377, 511};
#else
  const std::vector<int> rows = {0, 256, 511};  // sanitizer builds: three rows, each two more images
#endif
  for (const int v : rows) {
    const double row_time_s = v * line_delay_s;
    const GrayImage global = render_aprilgrid(scene.camera, scene.target, pose_at(row_time_s));
    EXPECT_EQ(row_of(rolling, v), row_of(global, v)) << "row " << v;
    const auto shifted = [&](double tau_s) { return pose_at(row_time_s + tau_s); };
    EXPECT_EQ(row_of(rolling_blurred, v), row_of(render_aprilgrid(scene.camera, scene.target, shifted, blur), v))
        << "blurred row " << v;
  }

  const AprilGridDetection detection = detect_aprilgrid(rolling, scene.target, scene.camera);
  ASSERT_TRUE(detection.accepted()) << detection.why_rejected;
  // Corner id's pixel at its own row's time: v = project(T_c_t(v·δ)·p).y by fixed-point
  // iteration (each step shrinks the error by the image motion over the readout, ~1 %).
  const auto at_own_row = [&](int id) {
    Eigen::Vector2d pixel(0.0, 0.0);
    for (int step = 0; step < 20; ++step) {
      const double row = std::clamp(pixel.y(), 0.0, kSize - 1.0);
      EXPECT_TRUE(scene.camera.project(pose_at(row * line_delay_s) * scene.target.corner_position(id), &pixel));
    }
    return pixel;
  };
  const auto at_frame_time = [&](int id) {
    Eigen::Vector2d pixel;
    EXPECT_TRUE(scene.camera.project(pose_at(0.0) * scene.target.corner_position(id), &pixel));
    return pixel;
  };
  int wrong_ids = 0;
  for (const io::CornerPixel& corner : detection.corners) wrong_ids += (corner.pixel - at_own_row(corner.corner_id)).norm() > 1.0;
  const double rms_own_row = rms_against(detection, at_own_row), rms_frame = rms_against(detection, at_frame_time);
  std::printf("[ vision   ] rolling shutter 30 us/row: %zu corners, RMS %.4f px at their row's time, %.4f px at the "
              "frame's\n",
              detection.corners.size(), rms_own_row, rms_frame);
  EXPECT_EQ(wrong_ids, 0);
  EXPECT_GE(detection.corners.size(), 100u);
  EXPECT_LT(rms_own_row, 0.1);
  EXPECT_GT(rms_frame, 10.0 * rms_own_row);
}

TEST(AprilGridRendering, BadExposureAndVignettingNameTheValue) {
  const Scene scene;
  const auto still = [&](double) { return scene.T_c_t; };
  const auto message_for = [&](const AprilGridExposure& exposure, const AprilGridRenderOptions& options = {}) {
    return message_of<InvalidArgument>([&] { render_aprilgrid(scene.camera, scene.target, still, exposure, options); });
  };
  EXPECT_NE(message_for({.exposure_time_s = -0.001}).find("exposure_time_s -0.001 is invalid; it must be finite and >= 0"),
            std::string::npos);
  EXPECT_NE(message_for({.exposure_time_s = std::nan("")}).find("exposure_time_s nan"), std::string::npos);
  EXPECT_NE(message_for({.exposure_time_s = 0.01, .sub_exposures = 0}).find("sub_exposures 0 is invalid; it must be in [1, 256]"),
            std::string::npos);
  EXPECT_NE(message_for({.line_delay_s = -1e-5}).find("line_delay_s -1e-05 is invalid; it must be finite and >= 0 [s/row]"),
            std::string::npos);
  EXPECT_NE(message_for({.line_delay_s = INFINITY}).find("line_delay_s inf"), std::string::npos);
  AprilGridRenderOptions options;
  options.vignetting = 1.5;
  EXPECT_NE(message_for({}, options).find("vignetting 1.5 is invalid; it must be in [0, 1]"), std::string::npos);
  options.vignetting = std::nan("");
  EXPECT_NE(message_of<InvalidArgument>([&] { render_aprilgrid(scene.camera, scene.target, scene.T_c_t, options); })
                .find("vignetting nan"),
            std::string::npos);
  const auto broken = [](double tau_s) {
    return tau_s > 0.0 ? SE3d(SO3d(), Eigen::Vector3d(NAN, 0.0, 0.0)) : SE3d();
  };
  EXPECT_NE(message_of<InvalidArgument>([&] {
              render_aprilgrid(scene.camera, scene.target, broken, {.line_delay_s = 1e-5});
            }).find("not finite"),
            std::string::npos);
}

}  // namespace
}  // namespace liespline::vision
