#pragma once
// PNG bytes of a GrayImage, through OpenCV's imgcodecs (image_file.hpp, which reads them back, says
// why imgcodecs). Bytes rather than a file: the caller does the writing.

#include <cstdint>
#include <vector>

#include "liespline/vision/gray_image.hpp"

namespace liespline::vision {

/// An 8-bit grayscale PNG of `image` (lossless). InvalidArgument for an empty image or one whose
/// pixels do not match its size.
std::vector<std::uint8_t> encode_png(const GrayImage& image);

}  // namespace liespline::vision
