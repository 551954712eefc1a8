// AprilGrid detection time per rendered 512 × 512 frame (issue 14's target: 100 frames/s on two
// cores, so 50 per core): liespline::vision's detector (libapriltag with the two-cell tag36h11,
// then cornerSubPix and the homography check) on one thread and on two (a detector per thread,
// images in parallel), at quad_decimate 1 and 2, on noiseless frames and on frames with Gaussian
// pixel noise of σ = 2 grey levels (as real sensors and `simulate --render` give); on the noisy
// frames also at libapriltag's default threshold contrast (min_white_black_diff 5) instead of the
// detector's choice from the noise, the setting that segments the noise. And, for the choice of
// detector, OpenCV's aruco (DICT_APRILTAG_36h11, markerBorderBits = 2) on the same noiseless
// frames, decoding only; and the noise estimate alone. Counters: frames/s and tags decoded per
// frame (36 per frame would be every tag).
//
// The frames: TUM-VI's 6 × 6 board through pinhole-radtan (EuRoC-like) and double sphere (TUM-VI),
// each at the tests' three views (tests/test_support/aprilgrid_scenes.hpp).

#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "liespline/vision/aprilgrid_detector.hpp"
#include "liespline/vision/aprilgrid_renderer.hpp"
#include "liespline/vision/image_noise.hpp"
#include "test_support/aprilgrid_scenes.hpp"

namespace {

using namespace liespline;

struct Frame {
  CameraIntrinsics camera;
  vision::GrayImage image;
};

// The six views, with pixel noise of `noise_sigma` grey levels (0: none).
std::vector<Frame> render_frames(double noise_sigma) {
  std::vector<Frame> list;
  const calibration::CalibrationTarget target = test::tum_vi_board();
  const double views[3][3] = {{0.05, 0.3, 0.2}, {0.55, 0.8, -0.6}, {0.7, 3.6, 2.8}};
  vision::AprilGridRenderOptions options;
  options.noise_sigma = noise_sigma;
  for (const CameraModelKind kind : {CameraModelKind::kPinholeRadtan, CameraModelKind::kDoubleSphere}) {
    const CameraIntrinsics camera = test::camera_of(kind);
    for (const auto& view : views) {
      const SE3d T_c_t = test::pose_looking_at_board(target, 0.002 * test::centre_focal_length_px(camera), view[0],
                                                     view[1], view[2]);
      options.noise_seed = list.size() + 1;
      list.push_back({camera, vision::render_aprilgrid(camera, target, T_c_t, options)});
    }
  }
  return list;
}

const std::vector<Frame>& frames(int noise_sigma) {
  static const std::vector<Frame> noiseless = render_frames(0.0);
  static const std::vector<Frame> noisy = render_frames(2.0);
  return noise_sigma == 0 ? noiseless : noisy;
}

void report(benchmark::State& state, double tags) {
  state.SetItemsProcessed(state.iterations());
  state.counters["frames_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["tags_per_frame"] = benchmark::Counter(tags / double(state.iterations()), benchmark::Counter::kAvgThreads);
}

// liespline::vision: the whole detection (decode, refine, check), with the intrinsics. Arguments:
// quad_decimate, the frames' noise σ [grey levels], and min_white_black_diff (-1: the detector's
// choice from the noise).
void BM_DetectAprilGrid(benchmark::State& state) {
  const std::vector<Frame>& list = frames(int(state.range(1)));
  vision::AprilGridDetectionOptions options;
  options.quad_decimate = double(state.range(0));
  if (state.range(2) >= 0) options.min_white_black_diff = int(state.range(2));
  vision::AprilGridDetector detector(test::tum_vi_board(), options);
  std::size_t next = 0;
  double tags = 0.0;
  for (auto _ : state) {
    const Frame& frame = list[next++ % list.size()];
    const vision::AprilGridDetection detection = detector.detect(frame.image, frame.camera);
    tags += detection.tags_found;
    benchmark::DoNotOptimize(detection.corners.data());
  }
  report(state, tags);
}
BENCHMARK(BM_DetectAprilGrid)
    ->ArgNames({"quad_decimate", "noise", "min_white_black_diff"})
    ->Args({1, 0, -1})
    ->Args({1, 2, -1})
    ->Args({1, 2, 5})
    ->Args({2, 0, -1})
    ->Args({2, 2, -1})
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The noise estimate alone (vision/image_noise.hpp), part of every detection above.
void BM_EstimateNoiseSigma(benchmark::State& state) {
  const std::vector<Frame>& list = frames(2);
  std::size_t next = 0;
  for (auto _ : state) benchmark::DoNotOptimize(vision::estimate_noise_sigma(list[next++ % list.size()].image));
  state.counters["frames_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EstimateNoiseSigma)->UseRealTime()->Unit(benchmark::kMillisecond);

// OpenCV's aruco on the same brightened frames, decoding only (no refinement or check): the
// alternative the detector was chosen against.
void BM_ArucoDecodeOnly(benchmark::State& state) {
  const std::vector<Frame>& list = frames(0);
  const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  const cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
  parameters->markerBorderBits = 2;
  cv::Mat brightening(1, 256, CV_8U);
  for (int v = 0; v < 256; ++v) brightening.at<std::uint8_t>(v) = cv::saturate_cast<std::uint8_t>(255.0 * std::sqrt(v / 255.0));
  std::size_t next = 0;
  double tags = 0.0;
  cv::Mat brightened;
  for (auto _ : state) {
    const Frame& frame = list[next++ % list.size()];
    const cv::Mat pixels(frame.image.height, frame.image.width, CV_8UC1,
                         const_cast<std::uint8_t*>(frame.image.pixels.data()));
    cv::LUT(pixels, brightening, brightened);
    std::vector<std::vector<cv::Point2f>> quads;
    std::vector<int> ids;
    cv::aruco::detectMarkers(brightened, dictionary, quads, ids, parameters);
    tags += double(ids.size());
    benchmark::DoNotOptimize(ids.data());
  }
  report(state, tags);
}
BENCHMARK(BM_ArucoDecodeOnly)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
