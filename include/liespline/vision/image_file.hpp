#pragma once
// Reads an image file (PNG as the ASL folders hold it, or any format OpenCV decodes) into a
// GrayImage: 8-bit gray as is, 16-bit gray shifted right by 8 bits (its top byte: 257·g becomes g),
// colour converted to gray (cv::cvtColor's BGR weights), an alpha channel dropped.
//
// Why OpenCV's imgcodecs and not libpng: the vision layer links OpenCV already (core, imgproc and
// aruco, src/CMakeLists.txt), and imgcodecs ships with it (Debian's libopencv-imgcodecs), so it
// adds no dependency; libpng would be a second decoder to keep, for PNG only, with its setjmp
// error handling to wrap. imgcodecs decodes through libpng itself.

#include <filesystem>
#include <string>

#include "liespline/vision/gray_image.hpp"

namespace liespline::vision {

/// The image at `path`. io::FileError if the file does not exist or is no regular file;
/// io::FormatError if it cannot be decoded (a corrupt or truncated PNG, not an image) or has a
/// depth other than 8 or 16 bits. `what` says in the message where the path came from
/// ("listed at mav0/cam0/data.csv:3").
GrayImage read_gray_image(const std::filesystem::path& path, const std::string& what = {});

}  // namespace liespline::vision
