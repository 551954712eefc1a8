// estimate_noise_sigma (vision/image_noise.hpp): the σ of Gaussian pixel noise recovered from one
// image, on shaded images (the mask ignores planes), on rendered AprilGrids whose edges cover a
// large part of the image, with and without saturated black and white; near 0 without noise; 0
// where no unsaturated window exists; a malformed image refused. The tolerances: 3 % where every
// window is noise, 5 % on the boards (measured 0.2-1.4 % off).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "liespline/vision/aprilgrid_renderer.hpp"
#include "liespline/vision/image_noise.hpp"
#include "test_support/aprilgrid_scenes.hpp"
#include "test_support/exception_message.hpp"

namespace liespline::vision {
namespace {

using test::kSize;

// Rounding to grey levels adds the variance of a uniform step, 1/12, to the noise's.
double rounded_sigma(double sigma) { return std::sqrt(sigma * sigma + 1.0 / 12.0); }

TEST(ImageNoise, RecoversGaussianNoiseOnAShadedImage) {
  std::mt19937_64 random(11);
  for (const double sigma : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    std::normal_distribution<double> noise(0.0, sigma);
    GrayImage image(kSize, kSize);
    for (int v = 0; v < kSize; ++v) {
      for (int u = 0; u < kSize; ++u) {
        // A ramp across and a parabola down (vignetting-like): 60 to 220 grey levels, never clipped.
        const double level = 60.0 + 100.0 * u / kSize + 60.0 * std::pow(double(v) / kSize, 2) + noise(random);
        image.at(u, v) = std::uint8_t(std::lround(level));
      }
    }
    const double estimate = estimate_noise_sigma(image);
    std::printf("[ noise    ] shaded image, sigma %.1f: estimate %.3f (with rounding %.3f)\n", sigma, estimate,
                rounded_sigma(sigma));
    EXPECT_NEAR(estimate, rounded_sigma(sigma), 0.03 * rounded_sigma(sigma)) << sigma;
  }
}

// A close board: tags cover most of the image, so that anti-aliased edges are a large share of
// the pixels; the median must not follow them.
TEST(ImageNoise, TheEdgesOfACloseBoardDoNotMoveTheEstimate) {
  const calibration::CalibrationTarget target = test::tum_vi_board();
  const CameraIntrinsics camera = test::camera_of(CameraModelKind::kPinhole);
  const SE3d T_c_t = test::pose_looking_at_board(target, 0.45, 0.2, 0.4, 0.1);
  for (const bool saturated : {false, true}) {
    AprilGridRenderOptions options;
    if (!saturated) {
      options.black = 30;
      options.white = 220;
    }
    const double clean = estimate_noise_sigma(render_aprilgrid(camera, target, T_c_t, options));
    std::printf("[ noise    ] close board, %s, no noise: estimate %.3f\n", saturated ? "black 0 white 255" : "black 30 white 220",
                clean);
    EXPECT_LT(clean, 0.07);  // the resolution of whole grey levels (below)
    for (const double sigma : {1.0, 2.0, 4.0}) {
      options.noise_sigma = sigma;
      const double estimate = estimate_noise_sigma(render_aprilgrid(camera, target, T_c_t, options));
      std::printf("[ noise    ] close board, %s, sigma %.1f: estimate %.3f\n",
                  saturated ? "black 0 white 255" : "black 30 white 220", sigma, estimate);
      EXPECT_NEAR(estimate, rounded_sigma(sigma), 0.05 * rounded_sigma(sigma)) << sigma << " " << saturated;
    }
  }
}

TEST(ImageNoise, NoUnsaturatedWindowGivesZeroAndAMalformedImageIsRefused) {
  EXPECT_EQ(estimate_noise_sigma(GrayImage()), 0.0);
  EXPECT_EQ(estimate_noise_sigma(GrayImage(2, 2, 100)), 0.0);  // no interior pixel
  GrayImage binary(64, 64);
  for (int v = 0; v < 64; ++v) {
    for (int u = 0; u < 64; ++u) binary.at(u, v) = ((u / 4 + v / 4) % 2) ? 255 : 0;
  }
  EXPECT_EQ(estimate_noise_sigma(binary), 0.0);
  // Flat: r = 0 everywhere, which the median's spread over [0, 1/2) puts at 1/4 grey level: the
  // estimator's resolution, 0.25 / (0.6745 · 6) = 0.062.
  EXPECT_NEAR(estimate_noise_sigma(GrayImage(64, 64, 128)), 0.25 / (0.6744897501960817 * 6.0), 1e-12);
  GrayImage broken(64, 64, 128);
  broken.pixels.pop_back();
  EXPECT_NE(test::message_of<InvalidArgument>([&] { estimate_noise_sigma(broken); }).find("4095"), std::string::npos);
}

}  // namespace
}  // namespace liespline::vision
