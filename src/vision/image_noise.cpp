#include "liespline/vision/image_noise.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace liespline::vision {

namespace {

// |r| = 0.6745 · 6σ at its median (image_noise.hpp).
constexpr double kMedianResponsePerSigma = 0.6744897501960817 * 6.0;
// The second pass keeps windows whose range (largest minus smallest of the 9 pixels) is at most
// this many σ̂ of the first pass, plus a grey level for the rounding: 9 samples of pure noise span
// more than 6σ in 0.07 % of windows only, an edge's window spans its contrast.
constexpr double kMaxNoiseRangeSigmas = 6.0;

// σ from the median of |r| (8-bit, saturated at 255) over the pixels of `mask`; 0 when it has none.
double sigma_from_median_response(const cv::Mat& magnitude, const cv::Mat& mask) {
  const int channel = 0, bins = 256;
  const float range[] = {0.0f, 256.0f};
  const float* ranges[] = {range};
  cv::Mat histogram;
  cv::calcHist(&magnitude, 1, &channel, mask, histogram, 1, &bins, ranges);
  const double samples = cv::sum(histogram)[0];
  if (samples == 0.0) return 0.0;
  // The median with the integer values spread over [v − 1/2, v + 1/2) (0 over [0, 1/2)), so that
  // the estimate does not move in steps of whole grey levels at σ of one or two.
  const double half = 0.5 * samples;
  double below_bin = 0.0;
  for (int v = 0; v < bins; ++v) {
    const double count = histogram.at<float>(v);
    if (below_bin + count >= half) {
      const double start = v == 0 ? 0.0 : v - 0.5;
      const double width = v == 0 ? 0.5 : 1.0;
      return (start + width * (half - below_bin) / count) / kMedianResponsePerSigma;
    }
    below_bin += count;
  }
  return 0.0;  // not reached: the bins hold all samples
}

}  // namespace

double estimate_noise_sigma(const GrayImage& image) {
  image.check();
  if (image.width < 3 || image.height < 3) return 0.0;
  const cv::Mat pixels(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  // r: the mask is the outer product of [1 −2 1] with itself.
  const cv::Mat second_difference = (cv::Mat_<float>(3, 1) << 1.0f, -2.0f, 1.0f);
  cv::Mat response, magnitude;
  cv::sepFilter2D(pixels, response, CV_16S, second_difference, second_difference);
  cv::convertScaleAbs(response, magnitude);
  // The 3 × 3 windows' smallest and largest pixel.
  cv::Mat lowest, highest;
  cv::erode(pixels, lowest, cv::Mat());
  cv::dilate(pixels, highest, cv::Mat());
  cv::Mat kept = (lowest > 0) & (highest < 255);
  // Only windows inside the image (the filters extrapolate at the edge).
  kept.row(0).setTo(0);
  kept.row(kept.rows - 1).setTo(0);
  kept.col(0).setTo(0);
  kept.col(kept.cols - 1).setTo(0);
  const double first = sigma_from_median_response(magnitude, kept);
  const cv::Mat narrow = (highest - lowest) <= kMaxNoiseRangeSigmas * first + 1.0;
  return sigma_from_median_response(magnitude, kept & narrow);
}

}  // namespace liespline::vision
