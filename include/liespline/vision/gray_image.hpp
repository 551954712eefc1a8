#pragma once
// An 8-bit grayscale image, row-major, with the centre of the top-left pixel at (0, 0).
//
// liespline's own type rather than cv::Mat in the public headers: the vision layer's users (the
// calibration, the CLI, the tests) then need neither OpenCV's headers nor its ABI, and the layer can
// change detectors without changing its interface. Inside src/vision a cv::Mat header wraps the
// pixels without copying them.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "liespline/core/errors.hpp"

namespace liespline::vision {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width · height values, row after row

  GrayImage() = default;
  /// A width × height image filled with `value`; InvalidArgument for a negative size.
  GrayImage(int width_, int height_, std::uint8_t value = 0) : width(width_), height(height_) {
    if (width_ < 0 || height_ < 0) {
      throw InvalidArgument("image size " + std::to_string(width_) + " x " + std::to_string(height_) +
                            " is invalid; width and height must be >= 0");
    }
    pixels.assign(std::size_t(width_) * std::size_t(height_), value);
  }

  bool empty() const { return width == 0 || height == 0; }
  std::uint8_t& at(int u, int v) { return pixels[std::size_t(v) * std::size_t(width) + std::size_t(u)]; }
  std::uint8_t at(int u, int v) const { return pixels[std::size_t(v) * std::size_t(width) + std::size_t(u)]; }

  /// InvalidArgument unless the size is >= 0 and pixels holds width · height values.
  void check() const {
    if (width < 0 || height < 0 || pixels.size() != std::size_t(width) * std::size_t(height)) {
      throw InvalidArgument("image of " + std::to_string(width) + " x " + std::to_string(height) + " pixels holds " +
                            std::to_string(pixels.size()) + " values; it must hold width * height");
    }
  }
};

}  // namespace liespline::vision
