#pragma once
// The camera folders of an ASL recording (EuRoC, TUM-VI: the "mav0" folder):
//
//   mav0/cam0/data.csv        #timestamp [ns],filename
//                             1403715273262142976,1403715273262142976.png
//   mav0/cam0/data/1403715273262142976.png
//   mav0/cam1/...
//
// One row per image: its time stamp (int64 ns, the camera's clock) and its file name relative to
// camN/data/. The rows must be in strictly increasing time order, and every listed image must
// exist, so that a bad folder fails before any image is decoded (read_gray_image reads them).
//
// The cameras are cam0, cam1, ... in index order, which is their index in the camchain and in the
// corner file; a gap (cam0 and cam2 without cam1) is an error, not a renumbering.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "liespline/core/time.hpp"

namespace liespline::vision {

/// One listed image.
struct AslImage {
  TimeNs t_ns = 0;
  std::filesystem::path path;  ///< camN/data/<filename>
  std::size_t line = 0;        ///< its row in data.csv (1-based), for messages
};

/// One camera folder.
struct AslCamera {
  int index = 0;                   ///< N of camN
  std::filesystem::path data_csv;  ///< camN/data.csv
  std::vector<AslImage> images;    ///< by increasing time
  /// "mav0/cam0/data.csv:12", where image i is listed.
  std::string listed_at(std::size_t i) const;
};

/// The images of `cam_dir` (camN) from its data.csv. io::FileError if data.csv cannot be opened
/// (a missing folder or file); io::TextFormatError at data.csv:line:column for a row without
/// exactly two fields, a time that is not an int64 integer, a time not after the previous row's
/// (out of order or a duplicate, naming both), an empty file name, a listed image that does not
/// exist, and a file without rows.
AslCamera read_asl_camera(const std::filesystem::path& cam_dir, int index);

/// The camera folders of `mav0`: cam0 .. camN-1, every camN directory there (N a decimal index
/// without leading zeros). io::FileError if mav0 is no directory, holds no camN folder, or the
/// indices have a gap (naming the missing folder).
std::vector<std::filesystem::path> asl_camera_folders(const std::filesystem::path& mav0);
/// cam0 .. cam(count-1) of `mav0` (the cameras of a camchain): io::FileError naming the first
/// that is missing. count >= 1 (InvalidArgument otherwise).
std::vector<std::filesystem::path> asl_camera_folders(const std::filesystem::path& mav0, int count);

/// The cameras of those folders, read_asl_camera on each.
std::vector<AslCamera> read_asl_cameras(const std::vector<std::filesystem::path>& folders);

}  // namespace liespline::vision
