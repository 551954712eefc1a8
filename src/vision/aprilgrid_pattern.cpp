#include "liespline/vision/aprilgrid_pattern.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "tag36h11_dictionary.hpp"

namespace liespline::vision {

namespace {

constexpr int kCellsPerSide = 10;  // 2 border + 6 data + 2 border
constexpr int kBorderCells = 2;
constexpr int kDataCells = 6;

}  // namespace

AprilGridPattern::AprilGridPattern(const calibration::AprilGrid& grid, double white_margin_m,
                                   const std::vector<int>& hidden_tags)
    : grid_(grid) {
  calibration::validate(grid);
  if (!(std::isfinite(white_margin_m) && white_margin_m >= 0.0)) {
    std::ostringstream message;
    message << "AprilGrid white margin " << white_margin_m << " m is invalid; it must be finite and >= 0";
    throw InvalidArgument(message.str());
  }
  const cv::aruco::Dictionary& dictionary = *detail::tag36h11_dictionary();
  const long tag_count = long(grid.tag_cols) * long(grid.tag_rows);
  if (tag_count > dictionary.bytesList.rows) {
    throw InvalidArgument("AprilGrid of " + std::to_string(grid.tag_cols) + " x " + std::to_string(grid.tag_rows) +
                          " tags is invalid for drawing; tag36h11 has " + std::to_string(dictionary.bytesList.rows) +
                          " codes");
  }
  pitch_ = (1.0 + grid.tag_spacing) * grid.tag_size_m;
  cell_ = grid.tag_size_m / kCellsPerSide;
  const double square = grid.tag_spacing * grid.tag_size_m;
  x_min_ = -square - white_margin_m;
  y_min_ = x_min_;
  x_max_ = grid.tag_cols * pitch_ + white_margin_m;
  y_max_ = grid.tag_rows * pitch_ + white_margin_m;

  data_cells_.resize(std::size_t(tag_count));
  for (int tag = 0; tag < tag_count; ++tag) {
    const cv::Mat bits = cv::aruco::Dictionary::getBitsFromByteList(dictionary.bytesList.rowRange(tag, tag + 1),
                                                                    dictionary.markerSize);
    // OpenCV's matrix is Kalibr's printed code turned by 180° (aprilgrid_pattern.hpp): its row a
    // is board row a (from the bottom), its column c is board column 5 − c.
    for (int a = 0; a < kDataCells; ++a) {
      for (int k = 0; k < kDataCells; ++k) {
        data_cells_[std::size_t(tag)][std::size_t(a * kDataCells + k)] = bits.at<std::uint8_t>(a, kDataCells - 1 - k);
      }
    }
  }
  hidden_.assign(std::size_t(tag_count), false);
  for (const int tag : hidden_tags) {
    if (tag < 0 || tag >= tag_count) {
      throw InvalidArgument("hidden tag " + std::to_string(tag) + " is invalid; this AprilGrid has tags [0, " +
                            std::to_string(tag_count - 1) + "]");
    }
    hidden_[std::size_t(tag)] = true;
  }
}

BoardShade AprilGridPattern::shade_at(double x, double y) const {
  if (!(x >= x_min_ && x < x_max_ && y >= y_min_ && y < y_max_)) return BoardShade::kOffBoard;
  const double column_start = std::floor(x / pitch_);
  const double row_start = std::floor(y / pitch_);
  const double local_x = x - column_start * pitch_;  // in [0, pitch)
  const double local_y = y - row_start * pitch_;
  const int j = int(column_start);
  const int i = int(row_start);
  const double tag = grid_.tag_size_m;
  if (local_x >= tag && local_y >= tag) {
    // A crossing of the gaps, from the one below-left of the first tag (j = i = −1) to the one
    // above-right of the last: Kalibr's corner squares.
    const bool on_board = j >= -1 && j < grid_.tag_cols && i >= -1 && i < grid_.tag_rows;
    return on_board ? BoardShade::kBlack : BoardShade::kWhite;
  }
  if (local_x >= tag || local_y >= tag || j < 0 || j >= grid_.tag_cols || i < 0 || i >= grid_.tag_rows) {
    return BoardShade::kWhite;  // a gap or the margin
  }
  const int id = i * grid_.tag_cols + j;
  if (hidden_[std::size_t(id)]) return BoardShade::kWhite;
  const int cell_x = std::min(int(local_x / cell_), kCellsPerSide - 1);
  const int cell_y = std::min(int(local_y / cell_), kCellsPerSide - 1);
  const int data_x = cell_x - kBorderCells;
  const int data_y = cell_y - kBorderCells;
  if (data_x < 0 || data_x >= kDataCells || data_y < 0 || data_y >= kDataCells) return BoardShade::kBlack;
  return data_cells_[std::size_t(id)][std::size_t(data_y * kDataCells + data_x)] ? BoardShade::kWhite
                                                                                   : BoardShade::kBlack;
}

}  // namespace liespline::vision
