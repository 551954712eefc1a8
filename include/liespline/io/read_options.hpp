#pragma once
// What every time-series reader (TUM, EuRoC, named-column CSV) accepts as policy and reports
// back. Defaults are strict: anything a reader would have to drop or bend is an error unless the
// caller opts in, and then the report says what was done.

#include <cstddef>
#include <vector>

#include "liespline/groups/so3.hpp"

namespace liespline::io {

/// What to do with a row whose timestamp equals the previous kept one (e.g. TUM fr2/desk repeats
/// 1311868229.5760 with two different poses). A decreasing timestamp is always an error.
enum class DuplicatePolicy {
  kError,      ///< throw, naming both lines (default)
  kKeepFirst,  ///< keep the first row, skip the later ones; their lines are reported
};

/// What the named-column CSV reader does with "nan"/"inf" in a selected column (e.g. BROAD's
/// mocap columns while tracking was lost).
enum class NonFinitePolicy {
  kError,    ///< throw, naming line, column and text (default)
  kKeep,     ///< keep the row with its NaN/inf; the rows are reported
  kSkipRow,  ///< skip the row; its line is reported
};

struct ReadOptions {
  DuplicatePolicy duplicates = DuplicatePolicy::kError;
  /// Largest |‖q‖ − 1| accepted (then q is normalised); beyond it the row is an error. The default
  /// is the group's own tolerance. Files that print quaternions with few decimals need more:
  /// TUM's 4 decimals give |‖q‖ − 1| up to ~1e-4, EuRoC's 6 up to ~1.5e-4 (see kRoundedQuaternionTolerance).
  double quaternion_norm_tolerance = SO3d::kUnitNormTolerance;
  NonFinitePolicy non_finite = NonFinitePolicy::kError;  ///< named-column CSV only
};

/// A tolerance for quaternions printed with 4–6 decimals (TUM, EuRoC ground truth); it still
/// rejects a wrong column order or a corrupted value.
inline constexpr double kRoundedQuaternionTolerance = 1e-3;

/// What a reader did besides returning samples.
struct ReadReport {
  std::size_t data_rows = 0;                          ///< non-comment, non-header rows in the input
  std::vector<std::size_t> skipped_duplicate_lines;   ///< rows skipped by DuplicatePolicy::kKeepFirst
  std::vector<std::size_t> skipped_non_finite_lines;  ///< rows skipped by NonFinitePolicy::kSkipRow
  std::vector<std::size_t> kept_non_finite_lines;     ///< rows kept with NaN/inf by NonFinitePolicy::kKeep
  double max_quaternion_norm_error = 0.0;             ///< largest |‖q‖ − 1| normalised on load
};

/// Samples and the report of how they were read.
template <class Sample>
struct ReadResult {
  std::vector<Sample> samples;
  ReadReport report;
};

}  // namespace liespline::io
