#pragma once
// Private to src/io: the row loop every time-series reader runs (field count, time, strictly
// increasing order with the duplicate policy, "no data" error), the quaternion check, the
// sample-side checks of the writers, and opening/writing files with FileError.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "liespline/io/read_options.hpp"
#include "liespline/io/text_parsing.hpp"

namespace liespline::io::detail {

/// What a row loop needs to know about the format.
struct RowFormat {
  std::size_t field_count;  ///< fields per data row
  std::string_view layout;  ///< their names, for messages
  std::size_t time_field;   ///< index of the time field
  TimeUnit time_unit;
};

/// Reads every data row of `reader`: checks the field count, parses the time, enforces strictly
/// increasing times (DuplicatePolicy decides about equal ones) and calls parse_row(t_ns) for each
/// row; parse_row reads the other fields from reader.fields() and returns false if it skipped the
/// row under a policy (and reported it). Throws if no row is kept.
void read_timed_rows(TextLineReader& reader, const RowFormat& format, const ReadOptions& options,
                     ReadReport& report, const std::function<bool(TimeNs)>& parse_row);

/// If the current line is a '#' comment, checks that it has the format's column count (a header
/// of another format, e.g. an IMU file given as ground truth, is caught here) and advances.
/// Leaves the reader on the first data line (or at the end); throws for an empty input.
void check_optional_header(TextLineReader& reader, const RowFormat& format, std::string_view format_name);

/// Under NonFinitePolicy::kSkipRow: true (and the line reported) if a field from `first` on is
/// "nan"/"inf"; the fixed-layout readers call it before parsing a row. False otherwise.
bool skip_non_finite_row(const TextLineReader& reader, std::size_t first, const ReadOptions& options,
                         ReadReport& report);

/// Parses fields [first, first+3) as a finite vector named prefix+"x", prefix+"y", prefix+"z".
Eigen::Vector3d vector3(const TextLineReader& reader, std::size_t first, std::string_view prefix);

/// The rotation of quaternion fields at indices (x, y, z, w): finite, |‖q‖ − 1| within the
/// options' tolerance (then normalised; the deviation goes into the report), else an error at
/// the first of the four fields naming the norm.
SO3d unit_quaternion(const TextLineReader& reader, std::size_t x, std::size_t y, std::size_t z, std::size_t w,
                     const ReadOptions& options, ReadReport& report);
/// The same rule for a quaternion (x, y, z, w) already parsed; an error is reported at `first_field`.
SO3d unit_quaternion(const TextLineReader& reader, const TextField& first_field, const Eigen::Vector4d& q,
                     const ReadOptions& options, ReadReport& report);

void check_writable_time(TimeNs previous, TimeNs current, std::size_t index);
void check_writable_values(const Eigen::Ref<const Eigen::VectorXd>& values, std::size_t index);

void write_row(std::ostream& out, TimeNs t_ns, TimeUnit unit, const Eigen::Ref<const Eigen::VectorXd>& values,
               char separator);

/// Writes `header` and one row per sample: the time in `unit`, then values_of(sample) with 17
/// significant digits. Refuses what the reader would reject: times not strictly increasing or
/// non-finite values (InvalidArgument naming the sample index).
template <class Sample, class ValuesOf>
void write_samples(std::ostream& out, std::string_view header, std::span<const Sample> samples, TimeUnit unit,
                   char separator, ValuesOf&& values_of) {
  out << header << '\n';
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i > 0) check_writable_time(samples[i - 1].t_ns, samples[i].t_ns, i);
    const auto values = values_of(samples[i]);
    check_writable_values(values, i);
    write_row(out, samples[i].t_ns, unit, values, separator);
  }
}

/// Writes through write(stream) into path + ".tmp" and renames it over path, so that a failed
/// write leaves no partial file; FileError otherwise.
void write_text_file(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);


}  // namespace liespline::io::detail
