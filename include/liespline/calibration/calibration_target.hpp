#pragma once
// Planar calibration targets as Kalibr describes them: an AprilGrid (tags with four corners each)
// or a checkerboard (its inner corners), with Kalibr's corner numbering, so that corner ids in a
// corner-observation file mean the same point as in Kalibr.
//
// The target frame: x along the columns, y along the rows, z = 0 on the board, the printed
// pattern facing +z (seen from its front, x points right and y up, tag 0 at the bottom left,
// as in Kalibr; vision/aprilgrid_pattern.hpp says how that was checked). Positions are in metres.
//
//  * AprilGrid (tagCols × tagRows tags): a grid of (2·tagRows) × (2·tagCols) corners, id =
//    row·(2·tagCols) + col; corner (row, col) sits at
//      x = ⌊col/2⌋·(1 + tagSpacing)·tagSize + (col mod 2)·tagSize   (y likewise from row),
//    so corners 2j and 2j+1 of a row are the two edges of tag column j. Tag t = i·tagCols + j
//    owns the corners (2i, 2j), (2i, 2j+1), (2i+1, 2j+1), (2i+1, 2j), in this order.
//  * Checkerboard (targetCols × targetRows inner corners): id = row·targetCols + col at
//    x = col·colSpacingMeters, y = row·rowSpacingMeters.

#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <variant>

#include <Eigen/Core>

#include "liespline/core/choice_names.hpp"
#include "liespline/core/errors.hpp"

namespace liespline::calibration {

/// Kalibr's aprilgrid.yaml: tagCols, tagRows, tagSize [m], tagSpacing (gap / tagSize).
struct AprilGrid {
  int tag_cols = 6;
  int tag_rows = 6;
  double tag_size_m = 0.088;
  double tag_spacing = 0.3;  ///< the gap between neighbouring tags as a ratio of tag_size_m
};

/// Kalibr's checkerboard.yaml: targetCols × targetRows inner corners, spaced along y (rows) and
/// x (columns).
struct Checkerboard {
  int target_cols = 6;
  int target_rows = 7;
  double row_spacing_m = 0.06;
  double col_spacing_m = 0.06;
};

enum class TargetType { kAprilGrid, kCheckerboard };

/// The largest tag or corner count along one side of a target. Real boards have tens; the bound
/// keeps every corner count and id within int.
inline constexpr int kMaxTargetGridSide = 10000;
/// The fewest tags along a side of an AprilGrid, and inner corners along a side of a checkerboard.
inline constexpr int kMinAprilGridSide = 1;
inline constexpr int kMinCheckerboardSide = 2;

}  // namespace liespline::calibration

namespace liespline {

/// Kalibr's target_type values.
template <>
struct ChoiceNames<calibration::TargetType> {
  static constexpr std::string_view option = "target_type";
  static constexpr std::array<NamedChoice<calibration::TargetType>, 2> values{
      {{"aprilgrid", calibration::TargetType::kAprilGrid}, {"checkerboard", calibration::TargetType::kCheckerboard}}};
};

}  // namespace liespline

namespace liespline::calibration {

namespace detail {

inline void require_grid_side(int value, int minimum, const char* name) {
  if (value < minimum || value > kMaxTargetGridSide) {
    throw InvalidArgument(std::string(name) + " = " + std::to_string(value) + " is invalid; it must be in [" +
                          std::to_string(minimum) + ", " + std::to_string(kMaxTargetGridSide) + "]");
  }
}

inline void require_length(double value, bool zero_allowed, const char* name, const char* unit) {
  const bool valid = std::isfinite(value) && (zero_allowed ? value >= 0.0 : value > 0.0);
  if (!valid) {
    std::ostringstream message;
    message << name << " = " << value << unit << " is invalid; it must be finite and " << (zero_allowed ? ">= 0" : "> 0");
    throw InvalidArgument(message.str());
  }
}

}  // namespace detail

/// InvalidArgument naming the field and its valid range: tag_cols, tag_rows in [1, 10000],
/// tag_size_m finite > 0, tag_spacing finite >= 0.
inline void validate(const AprilGrid& grid) {
  detail::require_grid_side(grid.tag_cols, kMinAprilGridSide, "AprilGrid tag_cols (tagCols)");
  detail::require_grid_side(grid.tag_rows, kMinAprilGridSide, "AprilGrid tag_rows (tagRows)");
  detail::require_length(grid.tag_size_m, false, "AprilGrid tag_size_m (tagSize)", " m");
  detail::require_length(grid.tag_spacing, true, "AprilGrid tag_spacing (tagSpacing)", "");
}

/// InvalidArgument naming the field and its valid range: target_cols, target_rows in [2, 10000]
/// (a board has at least 2 × 2 inner corners), spacings finite > 0.
inline void validate(const Checkerboard& board) {
  detail::require_grid_side(board.target_cols, kMinCheckerboardSide, "Checkerboard target_cols (targetCols)");
  detail::require_grid_side(board.target_rows, kMinCheckerboardSide, "Checkerboard target_rows (targetRows)");
  detail::require_length(board.row_spacing_m, false, "Checkerboard row_spacing_m (rowSpacingMeters)", " m");
  detail::require_length(board.col_spacing_m, false, "Checkerboard col_spacing_m (colSpacingMeters)", " m");
}

/// An AprilGrid or a checkerboard, validated on construction, with its corners' ids and positions.
class CalibrationTarget {
 public:
  using Geometry = std::variant<AprilGrid, Checkerboard>;

  explicit CalibrationTarget(const AprilGrid& grid) : geometry_(grid) { validate(grid); }
  explicit CalibrationTarget(const Checkerboard& board) : geometry_(board) { validate(board); }

  TargetType type() const { return std::holds_alternative<AprilGrid>(geometry_) ? TargetType::kAprilGrid
                                                                                 : TargetType::kCheckerboard; }
  const Geometry& geometry() const { return geometry_; }

  /// Corners along y (rows) and x (columns): 2·tagRows × 2·tagCols, or targetRows × targetCols.
  int corner_rows() const {
    if (const auto* grid = std::get_if<AprilGrid>(&geometry_)) return 2 * grid->tag_rows;
    return std::get<Checkerboard>(geometry_).target_rows;
  }
  int corner_cols() const {
    if (const auto* grid = std::get_if<AprilGrid>(&geometry_)) return 2 * grid->tag_cols;
    return std::get<Checkerboard>(geometry_).target_cols;
  }
  int corner_count() const { return corner_rows() * corner_cols(); }
  bool is_valid_corner(int corner_id) const { return corner_id >= 0 && corner_id < corner_count(); }

  /// The corner's position in the target frame (z = 0); InvalidArgument for an id outside
  /// [0, corner_count() − 1].
  Eigen::Vector3d corner_position(int corner_id) const {
    require_corner(corner_id);
    const int row = corner_id / corner_cols();
    const int col = corner_id % corner_cols();
    if (const auto* grid = std::get_if<AprilGrid>(&geometry_)) {
      const double pitch = (1.0 + grid->tag_spacing) * grid->tag_size_m;  // tag edge to next tag's edge
      const auto along = [&](int index) { return (index / 2) * pitch + (index % 2) * grid->tag_size_m; };
      return {along(col), along(row), 0.0};
    }
    const Checkerboard& board = std::get<Checkerboard>(geometry_);
    return {col * board.col_spacing_m, row * board.row_spacing_m, 0.0};
  }

  /// The centre of the corners' bounding box (z = 0): where a camera calibrating on the target
  /// looks on average.
  Eigen::Vector3d centre() const { return 0.5 * (corner_position(0) + corner_position(corner_count() - 1)); }

  /// AprilGrid only (InvalidArgument for a checkerboard): tagCols·tagRows.
  int tag_count() const {
    const AprilGrid& grid = april_grid("tag_count");
    return grid.tag_cols * grid.tag_rows;
  }
  /// AprilGrid only: the tag i·tagCols + j that owns the corner (row, col), i = ⌊row/2⌋, j = ⌊col/2⌋.
  int tag_of_corner(int corner_id) const {
    const AprilGrid& grid = april_grid("tag_of_corner");
    require_corner(corner_id);
    const int row = corner_id / corner_cols();
    const int col = corner_id % corner_cols();
    return (row / 2) * grid.tag_cols + col / 2;
  }
  /// AprilGrid only: the corner ids of tag t, in Kalibr's order (2i, 2j), (2i, 2j+1), (2i+1, 2j+1),
  /// (2i+1, 2j); InvalidArgument for a tag outside [0, tag_count() − 1].
  std::array<int, 4> tag_corners(int tag) const {
    const AprilGrid& grid = april_grid("tag_corners");
    if (tag < 0 || tag >= tag_count()) {
      throw InvalidArgument("tag " + std::to_string(tag) + " is invalid; this AprilGrid has tags [0, " +
                            std::to_string(tag_count() - 1) + "]");
    }
    const int row = 2 * (tag / grid.tag_cols);
    const int col = 2 * (tag % grid.tag_cols);
    const auto id = [&](int r, int c) { return r * corner_cols() + c; };
    return {id(row, col), id(row, col + 1), id(row + 1, col + 1), id(row + 1, col)};
  }

 private:
  void require_corner(int corner_id) const {
    if (!is_valid_corner(corner_id)) {
      throw InvalidArgument("corner id " + std::to_string(corner_id) + " is invalid; this " +
                            std::string(to_name(type())) + " target has corner ids [0, " +
                            std::to_string(corner_count() - 1) + "]");
    }
  }
  const AprilGrid& april_grid(const char* what) const {
    if (const auto* grid = std::get_if<AprilGrid>(&geometry_)) return *grid;
    throw InvalidArgument(std::string(what) + " needs an aprilgrid target; this target is a checkerboard");
  }

  Geometry geometry_;
};

}  // namespace liespline::calibration
