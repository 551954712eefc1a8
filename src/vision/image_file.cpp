#include "liespline/vision/image_file.hpp"

#include <cstdint>
#include <cstring>
#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "liespline/io/io_errors.hpp"

namespace liespline::vision {
namespace {

std::string where(const std::filesystem::path& path, const std::string& what) {
  return "image '" + path.string() + "'" + (what.empty() ? std::string() : " (" + what + ")");
}

}  // namespace

GrayImage read_gray_image(const std::filesystem::path& path, const std::string& what) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) throw io::FileError(where(path, what) + " does not exist");
  if (!std::filesystem::is_regular_file(status)) throw io::FileError(where(path, what) + " is not a regular file");
  cv::Mat decoded;
  try {
    decoded = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {  // some decoders throw instead of returning an empty Mat
    throw io::FormatError(where(path, what) + " cannot be decoded: " + e.what());
  }
  if (decoded.empty()) {
    throw io::FormatError(where(path, what) + " cannot be decoded (a corrupt or truncated file, or no image format "
                          "OpenCV reads)");
  }
  if (decoded.depth() == CV_16U) {
    // The top byte, by a shift: convertTo(CV_8U, 1/256) would round (65535 -> 256 -> saturated,
    // 384 -> 2), and the header promises >> 8.
    cv::Mat shifted(decoded.size(), CV_MAKETYPE(CV_8U, decoded.channels()));
    const int values_per_row = decoded.cols * decoded.channels();
    for (int r = 0; r < decoded.rows; ++r) {
      const auto* in = decoded.ptr<std::uint16_t>(r);
      auto* out = shifted.ptr<std::uint8_t>(r);
      for (int k = 0; k < values_per_row; ++k) out[k] = static_cast<std::uint8_t>(in[k] >> 8);
    }
    decoded = shifted;
  } else if (decoded.depth() != CV_8U) {
    throw io::FormatError(where(path, what) + " has " + std::to_string(decoded.elemSize1() * 8) +
                          "-bit samples; 8- and 16-bit images are read");
  }
  if (decoded.channels() == 3) {
    cv::cvtColor(decoded, decoded, cv::COLOR_BGR2GRAY);
  } else if (decoded.channels() == 4) {
    cv::cvtColor(decoded, decoded, cv::COLOR_BGRA2GRAY);
  } else if (decoded.channels() != 1) {
    throw io::FormatError(where(path, what) + " has " + std::to_string(decoded.channels()) +
                          " channels; gray (1), BGR (3) or BGRA (4) images are read");
  }
  GrayImage image(decoded.cols, decoded.rows);
  for (int r = 0; r < decoded.rows; ++r) {
    std::memcpy(image.pixels.data() + std::size_t(r) * std::size_t(decoded.cols), decoded.ptr<std::uint8_t>(r),
                std::size_t(decoded.cols));
  }
  return image;
}

}  // namespace liespline::vision
