#pragma once
// Poses from a comma-separated file with named columns (the header rules of csv_columns.hpp):
// a time column and seven value columns giving, in this order, the position tx, ty, tz in metres
// and the quaternion qx, qy, qz, qw (Hamilton, w last) of the body in the world. The default
// names are the columns `liespline eval` writes, so its output reads back as it is.
//
//   t_ns,tx,ty,tz,qx,qy,qz,qw
//   1403715273262142976,0.878612,2.142470,0.947262,0.060514,-0.828459,-0.058956,-0.553641
//
// The columns may be in any order in the file (they are found by name). A header field may carry
// its unit in brackets, which the reader applies:
//   time      [ns] or [s]  (overrides PoseCsvColumns::time_unit; no bracket: time_unit)
//   position  [m] or [mm]  (no bracket: m)
//   quaternion []          (no bracket: unitless)
// Any other unit is an error at the header naming the accepted ones, e.g.
//
//   time [s],qw,qx,qy,qz,x [mm],y [mm],z [mm]      (--csv-time-column time --csv-columns x,y,z,qx,qy,qz,qw)

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "liespline/io/read_options.hpp"
#include "liespline/io/text_parsing.hpp"
#include "liespline/io/trajectory_samples.hpp"

namespace liespline::io {

struct PoseCsvColumns {
  std::string time = "t_ns";
  TimeUnit time_unit = TimeUnit::kNanoseconds;
  /// Exactly seven names: tx, ty, tz, qx, qy, qz, qw in that order, whatever the file calls them.
  std::vector<std::string> values = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};

  bool operator==(const PoseCsvColumns&) const = default;
};

/// Throws InvalidArgument unless columns.values has seven names or if options.non_finite is
/// kKeep (a pose cannot hold NaN); otherwise the errors of read_csv_columns, and a quaternion
/// beyond options.quaternion_norm_tolerance is a TextFormatError at its line (quaternions within
/// the group's own tolerance are kept bit for bit, as by the TUM and EuRoC readers).
/// NonFinitePolicy::kSkipRow skips rows with NaN/inf in any of the seven columns (reported).
ReadResult<PoseSample> read_csv_poses(std::istream& in, const std::string& source, const PoseCsvColumns& columns = {},
                                      const ReadOptions& options = {});
ReadResult<PoseSample> read_csv_poses(const std::filesystem::path& path, const PoseCsvColumns& columns = {},
                                      const ReadOptions& options = {});

}  // namespace liespline::io
