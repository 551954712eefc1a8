#pragma once
// The content of a spline file, "liespline-spline/1", independent of any C++ spline type:
//
//   {"format": "liespline-spline/1", "group": "SO3" | "SE3" | "R3xSO3" | "Rn",
//    "dim": n (Rn only), "order": k, "t0_ns": int64, "dt_ns": int64,
//    "control_points": [[...], ...],
//    "measurement_gaps": [{"list": "poses", "begin_ns": int64, "end_ns": int64}, ...]}  (optional)
//
// Control points: SO3 [qx,qy,qz,qw]; SE3 and R3xSO3 [qx,qy,qz,qw,tx,ty,tz]; Rn [x1,...,xn].
// measurement_gaps: the gaps of the data a fitted spline came from (written only when there are
// any); inside them the spline is bridged by its prior, and `eval` warns about times there.
// Parsing checks everything that does not need the group's arithmetic (fields, types, lengths,
// finiteness, dt > 0, count ≥ order); quaternion norms are checked when a spline is built.
// This is the only part of the library that sees JSON (nlohmann_json, in src/io).

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "liespline/core/time.hpp"
#include "liespline/io/io_errors.hpp"
#include "liespline/measurements/measurement_gap.hpp"

namespace liespline::io {

inline constexpr std::string_view kSplineFormat = "liespline-spline/1";

enum class GroupKind { kSO3, kSE3, kR3xSO3, kRn };

/// The name used in files: "SO3", "SE3", "R3xSO3", "Rn".
std::string_view group_name(GroupKind group);

/// Values per control point: 4 for SO3, 7 for SE3 and R3xSO3, dim for Rn.
constexpr int parameters_per_control_point(GroupKind group, int dim) {
  switch (group) {
    case GroupKind::kSO3: return 4;
    case GroupKind::kSE3:
    case GroupKind::kR3xSO3: return 7;
    case GroupKind::kRn: return dim;
  }
  return 0;
}

struct SplineDescription {
  GroupKind group = GroupKind::kSO3;
  int dim = 0;  ///< n for Rn; 0 for the other groups (the key is only written for Rn)
  int order = 0;
  TimeNs t0_ns = 0;
  TimeNs dt_ns = 0;
  std::vector<Eigen::VectorXd> control_points;
  /// Gaps of the fitted data, sorted by begin_ns, each inside the valid interval (see the file comment).
  std::vector<MeasurementGap> measurement_gaps;
  std::string source = "<memory>";  ///< file name or similar, prefixed to every error message
};

/// Throws FormatError, naming the source, the value and the valid range, if the description is
/// not a well-formed spline: dim, order, dt, the count and length of the control points, and
/// non-finite values, and gaps outside the valid interval. Group membership (unit quaternions) is checked when a spline is built.
void validate(const SplineDescription& description);

/// Parses and validates JSON text; `source` names it in error messages.
SplineDescription parse_spline_description(std::string_view json_text, std::string source = "<string>");

/// JSON text, one control point a line. Doubles are written in the shortest form that reads
/// back to the same double, so parse(format(d)) reproduces d exactly.
std::string format_spline_description(const SplineDescription& description);

/// File versions; throw FileError when the file cannot be read or written. Writing goes through
/// a temporary file in the same directory and a rename, so a failed save leaves no partial file.
SplineDescription read_spline_description(const std::filesystem::path& path);
void write_spline_description(const SplineDescription& description, const std::filesystem::path& path);

}  // namespace liespline::io
