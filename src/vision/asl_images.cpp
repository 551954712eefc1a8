#include "liespline/vision/asl_images.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <system_error>

#include "liespline/core/errors.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/io/text_parsing.hpp"

namespace liespline::vision {
namespace {

constexpr std::string_view kRowLayout = "timestamp [ns], filename";

/// N for a folder name "camN" (decimal, no leading zeros), or -1.
int camera_index(const std::string& name) {
  if (name.size() < 4 || name.compare(0, 3, "cam") != 0 || name.size() > 3 + 6) return -1;
  const std::string digits = name.substr(3);
  if (!std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) return -1;
  if (digits.size() > 1 && digits[0] == '0') return -1;
  return std::stoi(digits);
}

void require_directory(const std::filesystem::path& dir, const std::string& what) {
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) {
    throw io::FileError(what + " '" + dir.string() + "' " +
                        (std::filesystem::exists(dir, error) ? "is not a directory" : "does not exist"));
  }
}

}  // namespace

std::string AslCamera::listed_at(std::size_t i) const {
  return data_csv.string() + ":" + std::to_string(images.at(i).line);
}

AslCamera read_asl_camera(const std::filesystem::path& cam_dir, int index) {
  AslCamera camera;
  camera.index = index;
  camera.data_csv = cam_dir / "data.csv";
  std::ifstream in = io::open_text_file(camera.data_csv, "ASL camera list");
  io::TextLineReader reader(in, camera.data_csv.string(), io::FieldSeparator::kComma);
  const std::filesystem::path data_dir = cam_dir / "data";
  while (reader.next_data_line()) {
    reader.require_field_count(2, kRowLayout);
    const io::TextField& time_field = reader.fields()[0];
    const io::TextField& name_field = reader.fields()[1];
    const TimeNs t_ns = reader.time(time_field, io::TimeUnit::kNanoseconds);
    if (!camera.images.empty() && t_ns <= camera.images.back().t_ns) {
      reader.fail(time_field, "time stamp " + std::to_string(t_ns) + " ns is " +
                                  (t_ns == camera.images.back().t_ns ? "the same as" : "earlier than") +
                                  " the previous row's (" + std::to_string(camera.images.back().t_ns) + " ns, line " +
                                  std::to_string(camera.images.back().line) +
                                  "); the images must be listed in strictly increasing time order");
    }
    if (name_field.text.empty()) reader.fail(name_field, "empty file name; expected the image's name in " + data_dir.string());
    const std::filesystem::path path = data_dir / std::string(name_field.text);
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) {
      reader.fail(name_field, "image '" + path.string() + "' " +
                                  (std::filesystem::exists(path, error) ? "is not a regular file" : "does not exist"));
    }
    camera.images.push_back({t_ns, path, reader.line_number()});
  }
  if (camera.images.empty()) {
    reader.fail_at_end("no images listed; expected rows of " + std::string(kRowLayout) + " (EuRoC/TUM-VI data.csv)");
  }
  return camera;
}

std::vector<std::filesystem::path> asl_camera_folders(const std::filesystem::path& mav0) {
  require_directory(mav0, "ASL folder");
  std::map<int, std::filesystem::path> found;
  std::error_code error;
  for (const std::filesystem::directory_entry& entry : std::filesystem::directory_iterator(mav0, error)) {
    const int n = camera_index(entry.path().filename().string());
    if (n >= 0 && entry.is_directory(error)) found.emplace(n, entry.path());
  }
  if (error) throw io::FileError("cannot list ASL folder '" + mav0.string() + "': " + error.message());
  if (found.empty()) {
    throw io::FileError("ASL folder '" + mav0.string() + "' holds no camera folder (cam0, cam1, ...)");
  }
  std::vector<std::filesystem::path> folders;
  for (const auto& [n, path] : found) {
    if (n != static_cast<int>(folders.size())) {
      throw io::FileError("ASL folder '" + mav0.string() + "' has " + path.filename().string() + " but no cam" +
                          std::to_string(folders.size()) + "; the cameras must be cam0, cam1, ... without gaps");
    }
    folders.push_back(path);
  }
  return folders;
}

std::vector<std::filesystem::path> asl_camera_folders(const std::filesystem::path& mav0, int count) {
  if (count < 1) throw InvalidArgument("camera count " + std::to_string(count) + " is invalid; it must be >= 1");
  require_directory(mav0, "ASL folder");
  std::vector<std::filesystem::path> folders;
  for (int n = 0; n < count; ++n) {
    folders.push_back(mav0 / ("cam" + std::to_string(n)));
    require_directory(folders.back(), "camera folder");
  }
  return folders;
}

std::vector<AslCamera> read_asl_cameras(const std::vector<std::filesystem::path>& folders) {
  std::vector<AslCamera> cameras;
  for (std::size_t n = 0; n < folders.size(); ++n) cameras.push_back(read_asl_camera(folders[n], static_cast<int>(n)));
  return cameras;
}

}  // namespace liespline::vision
