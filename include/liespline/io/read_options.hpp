#pragma once
// What every time-series reader (TUM, EuRoC, named-column CSV) accepts as policy and reports
// back. Defaults are strict: anything a reader would have to drop or bend is an error unless the
// caller opts in, and then the report says what was done.

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "liespline/groups/so3.hpp"

namespace liespline::io {

/// What to do with a row whose timestamp equals the previous kept one (e.g. TUM fr2/desk repeats
/// 1311868229.5760 with two different poses). A decreasing timestamp is always an error.
enum class DuplicatePolicy {
  kError,      ///< throw, naming both lines (default)
  kKeepFirst,  ///< keep the first row, skip the later ones; their lines are reported
};

/// What a reader does with "nan"/"inf" in a value it reads (e.g. BROAD's mocap columns, or EuRoC
/// mocap0 rows, while tracking was lost).
enum class NonFinitePolicy {
  kError,    ///< throw, naming line, column and text (default)
  kKeep,     ///< keep the row with its NaN/inf; the rows are reported (named-column CSV only)
  kSkipRow,  ///< skip the row; its line is reported
};

/// The user-facing names ("error", "keep", "skip") of `liespline fit --non-finite` and the Python
/// keyword non_finite; messages use these, never the enumerator names.
std::string_view non_finite_policy_name(NonFinitePolicy policy);
std::optional<NonFinitePolicy> non_finite_policy_named(std::string_view name);

/// Appended to every "is not finite" error of the readers: how to skip such rows instead.
inline constexpr std::string_view kNonFiniteHint =
    " (to skip rows with NaN or inf and report them: liespline fit --non-finite skip, Python non_finite='skip')";

/// The one quaternion unit-norm tolerance of every measurement-file reader (TUM, EuRoC, CSV), the
/// CLI and Python: the largest |‖q‖ − 1| accepted (then q is normalised). Why 1e-3: dataset files
/// print 4–6 decimals (TUM's 4 give |‖q‖ − 1| up to ~1e-4, EuRoC's 6 up to ~1.5e-4), while a wrong
/// column order or a corrupted value is off by far more than 1e-3. (Spline files are written
/// exactly and use the group's own SO3d::kUnitNormTolerance.)
inline constexpr double kRoundedQuaternionTolerance = 1e-3;

struct ReadOptions {
  DuplicatePolicy duplicates = DuplicatePolicy::kError;
  /// Largest |‖q‖ − 1| accepted (then q is normalised); beyond it the row is an error.
  double quaternion_norm_tolerance = kRoundedQuaternionTolerance;
  NonFinitePolicy non_finite = NonFinitePolicy::kError;
};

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
