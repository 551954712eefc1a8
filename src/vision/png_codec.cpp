#include "liespline/vision/png_codec.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "liespline/core/errors.hpp"

namespace liespline::vision {

std::vector<std::uint8_t> encode_png(const GrayImage& image) {
  image.check();
  if (image.empty()) throw InvalidArgument("encode_png: the image is empty (0 pixels); there is nothing to encode");
  // A header over the pixels, no copy: imencode only reads them.
  const cv::Mat mat(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", mat, bytes)) throw InvalidArgument("encode_png: OpenCV could not encode the image");
  return bytes;
}

}  // namespace liespline::vision
