// The vision layer's image input: read_gray_image's conversions (16-bit by its top byte, colour
// to gray, 8-bit as is) and refusals, and read_asl_camera / asl_camera_folders on hand-made folders.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "liespline/io/io_errors.hpp"
#include "liespline/vision/asl_images.hpp"
#include "liespline/vision/image_file.hpp"
#include "test_support/exception_message.hpp"

namespace liespline::vision {
namespace {

namespace fs = std::filesystem;
using test::message_of;

class VisionImages : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("liespline_vision_images_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const cv::Mat& image) const {
    EXPECT_TRUE(cv::imwrite((dir_ / name).string(), image)) << name;
    return dir_ / name;
  }

  fs::path dir_;
};

TEST_F(VisionImages, SixteenBitIsItsTopByte) {
  // Values that rounding (× 1/256) would change: 0x00ff → 1, 0x12ff → 0x13, 0xffff → 256.
  const std::vector<std::uint16_t> values = {0x0000, 0x00ff, 0x0100, 0x12ff, 0x8000, 0xffff};
  cv::Mat image(1, int(values.size()), CV_16UC1);
  for (std::size_t k = 0; k < values.size(); ++k) image.at<std::uint16_t>(0, int(k)) = values[k];
  const GrayImage gray = read_gray_image(write("sixteen.png", image));
  ASSERT_EQ(gray.width, int(values.size()));
  ASSERT_EQ(gray.height, 1);
  for (std::size_t k = 0; k < values.size(); ++k) EXPECT_EQ(gray.pixels[k], values[k] >> 8) << k;
}

TEST_F(VisionImages, EightBitIsReadAsIsAndColourAsGray) {
  cv::Mat eight(2, 3, CV_8UC1);
  for (int k = 0; k < 6; ++k) eight.at<std::uint8_t>(k / 3, k % 3) = std::uint8_t(40 * k + 3);
  const GrayImage gray = read_gray_image(write("eight.png", eight));
  ASSERT_EQ(gray.width, 3);
  ASSERT_EQ(gray.height, 2);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(gray.at(k % 3, k / 3), 40 * k + 3) << k;

  // Pure blue, green, red (BGR order): gray = 0.114 B + 0.587 G + 0.299 R.
  cv::Mat colour(1, 3, CV_8UC3, cv::Scalar(0, 0, 0));
  colour.at<cv::Vec3b>(0, 0) = {255, 0, 0};
  colour.at<cv::Vec3b>(0, 1) = {0, 255, 0};
  colour.at<cv::Vec3b>(0, 2) = {0, 0, 255};
  const GrayImage converted = read_gray_image(write("colour.png", colour));
  ASSERT_EQ(converted.pixels.size(), 3u);
  EXPECT_EQ(converted.pixels[0], 29);
  EXPECT_EQ(converted.pixels[1], 150);
  EXPECT_EQ(converted.pixels[2], 76);
}

TEST_F(VisionImages, MissingAndCorruptFilesAreNamed) {
  const fs::path missing = dir_ / "missing.png";
  EXPECT_EQ(message_of<io::FileError>([&] { read_gray_image(missing, "listed at x.csv:3"); }),
            "image '" + missing.string() + "' (listed at x.csv:3) does not exist");
  const fs::path garbage = dir_ / "garbage.png";
  std::ofstream(garbage) << "not a PNG at all";
  EXPECT_NE(message_of<io::FormatError>([&] { read_gray_image(garbage); }).find("image '" + garbage.string() +
                                                                                "' cannot be decoded"),
            std::string::npos);
  EXPECT_NE(message_of<io::FileError>([&] { read_gray_image(dir_); }).find("is not a regular file"), std::string::npos);
}

TEST_F(VisionImages, AslCameraListsItsImages) {
  fs::create_directories(dir_ / "cam0" / "data");
  std::ofstream(dir_ / "cam0" / "data" / "10.png") << "x";
  std::ofstream(dir_ / "cam0" / "data" / "20.png") << "x";
  std::ofstream(dir_ / "cam0" / "data.csv") << "#timestamp [ns],filename\r\n10,10.png\r\n20, 20.png\r\n";
  const AslCamera camera = read_asl_camera(dir_ / "cam0", 0);
  ASSERT_EQ(camera.images.size(), 2u);
  EXPECT_EQ(camera.images[0].t_ns, 10);
  EXPECT_EQ(camera.images[1].t_ns, 20);
  EXPECT_EQ(camera.images[1].path, dir_ / "cam0" / "data" / "20.png");
  EXPECT_EQ(camera.listed_at(1), (dir_ / "cam0" / "data.csv").string() + ":3");

  std::ofstream(dir_ / "cam0" / "data.csv") << "#timestamp [ns],filename\n10,10.png,extra\n";
  EXPECT_NE(message_of<io::TextFormatError>([&] { read_asl_camera(dir_ / "cam0", 0); })
                .find((dir_ / "cam0" / "data.csv").string() + ":2:11: line '10,10.png,extra' has 3 columns"),
            std::string::npos);
  std::ofstream(dir_ / "cam0" / "data.csv") << "1.5,10.png\n";
  EXPECT_NE(message_of<io::TextFormatError>([&] { read_asl_camera(dir_ / "cam0", 0); })
                .find((dir_ / "cam0" / "data.csv").string() + ":1:1:"),
            std::string::npos);
}

TEST_F(VisionImages, CameraFoldersInIndexOrder) {
  for (const char* name : {"cam10", "cam1", "cam0", "cam2", "cam3", "cam4", "cam5", "cam6", "cam7", "cam8", "cam9",
                           "imu0", "cam01"}) {
    fs::create_directories(dir_ / name);
  }
  std::ofstream(dir_ / "cam11") << "a file, not a camera folder";
  const std::vector<fs::path> folders = asl_camera_folders(dir_);
  ASSERT_EQ(folders.size(), 11u);  // cam0 .. cam10 by number, not by name; cam01 and the file are no cameras
  for (std::size_t n = 0; n < folders.size(); ++n) EXPECT_EQ(folders[n], dir_ / ("cam" + std::to_string(n)));
  EXPECT_EQ(asl_camera_folders(dir_, 2).size(), 2u);
  EXPECT_EQ(message_of<io::FileError>([&] { asl_camera_folders(dir_, 12); }),
            "camera folder '" + (dir_ / "cam11").string() + "' is not a directory");
  EXPECT_EQ(message_of<io::FileError>([&] { asl_camera_folders(dir_ / "nothing"); }),
            "ASL folder '" + (dir_ / "nothing").string() + "' does not exist");
}

}  // namespace
}  // namespace liespline::vision
