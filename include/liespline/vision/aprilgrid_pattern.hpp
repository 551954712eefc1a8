#pragma once
// What a printed Kalibr AprilGrid looks like at a point of its plane: black, white, or off the
// board. The layout follows Kalibr's kalibr_create_target_pdf (ethz-asl/kalibr,
// aslam_offline_calibration/kalibr/python), checked there and against the corner numbering of
// GridCalibrationTargetAprilgrid.cpp (aslam_cv/aslam_cameras_april) and calibration_target.hpp:
//
//  * tag t = i·tagCols + j (row i along y, column j along x) has its lower-left corner at
//    (j, i)·(1 + tagSpacing)·tagSize and spans tagSize in x and y;
//  * a tag is 10 × 10 cells of tagSize / 10: a black border two cells wide (Kalibr's borderBits = 2,
//    "blackTagBorder(2)" in its detector options) around 6 × 6 data cells of the tag36h11 code;
//  * the code is printed upright when the board is seen from its printed side with x to the right
//    and y up: the code's first row (its most significant bits) is the top data row, the one at
//    the largest y. Kalibr rotates its LSB-first bit matrix by 180° (np.rot90(·, 2)) to get there;
//    OpenCV's DICT_APRILTAG_36h11 bit matrix is the same code rotated by 180° (checked bit by bit
//    against Kalibr's 0xd5d628584 and 0xd97f18b49 for ids 0 and 1), so its row r lies r + 2 cells
//    above the tag's lower edge, its columns mirrored;
//  * a black square of side tagSpacing·tagSize sits diagonally outside each of a tag's four corners
//    (Kalibr's "symmCorners"): at every crossing of the gaps and around the board's edge, so that
//    every tag corner is an X-junction, which sub-pixel refinement locates symmetrically;
//  * the board (the squares' outer extent, [−s, cols·pitch] × [−s, rows·pitch] with s =
//    tagSpacing·tagSize) is surrounded by a white margin; beyond it lies what is not the board.
//
// The printed side faces +z: a camera at z > 0 looking down sees x to the right and y up unmirrored
// (as the calibration simulator's rig does); from z < 0 one sees the back of the paper.

#include <array>
#include <cstdint>
#include <vector>

#include "liespline/calibration/calibration_target.hpp"

namespace liespline::vision {

enum class BoardShade : std::uint8_t { kBlack, kWhite, kOffBoard };

class AprilGridPattern {
 public:
  /// InvalidArgument for an invalid grid, a negative or non-finite margin, more tags than
  /// tag36h11 has codes (587), or a hidden tag outside the grid.
  AprilGridPattern(const calibration::AprilGrid& grid, double white_margin_m, const std::vector<int>& hidden_tags = {});

  /// The shade at (x, y) on the board's plane, in metres in the target frame.
  BoardShade shade_at(double x, double y) const;

  const calibration::AprilGrid& grid() const { return grid_; }
  /// The board with its white margin: x in [x_min, x_max), y in [y_min, y_max) [m].
  struct Bounds {
    double x_min, x_max, y_min, y_max;
  };
  Bounds bounds() const { return {x_min_, x_max_, y_min_, y_max_}; }

 private:
  calibration::AprilGrid grid_;
  double pitch_ = 0.0;  ///< one tag's start to the next: (1 + tagSpacing)·tagSize
  double cell_ = 0.0;   ///< tagSize / 10
  double x_min_ = 0.0, x_max_ = 0.0, y_min_ = 0.0, y_max_ = 0.0;  ///< the white margin's outer edge
  /// Per tag, the 6 × 6 data cells in board order: index a·6 + k is the cell a + 2 cells above
  /// the tag's lower edge and k + 2 cells right of its left edge; 1 = white. A hidden tag is all
  /// white, border included (Kalibr's --skip-ids leaves such a tag blank).
  std::vector<std::array<std::uint8_t, 36>> data_cells_;
  std::vector<bool> hidden_;
};

}  // namespace liespline::vision
