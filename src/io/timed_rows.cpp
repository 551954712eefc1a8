#include "timed_rows.hpp"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <system_error>

#include "liespline/io/io_errors.hpp"

namespace liespline::io {

std::string_view non_finite_policy_name(NonFinitePolicy policy) {
  switch (policy) {
    case NonFinitePolicy::kError: return "error";
    case NonFinitePolicy::kKeep: return "keep";
    case NonFinitePolicy::kSkipRow: return "skip";
  }
  return "?";
}

std::optional<NonFinitePolicy> non_finite_policy_named(std::string_view name) {
  for (const auto policy : {NonFinitePolicy::kError, NonFinitePolicy::kKeep, NonFinitePolicy::kSkipRow}) {
    if (non_finite_policy_name(policy) == name) return policy;
  }
  return std::nullopt;
}

}  // namespace liespline::io

namespace liespline::io::detail {

namespace {
constexpr TimeNs kMaxTimeNs = std::numeric_limits<TimeNs>::max();
}  // namespace

void read_timed_rows(TextLineReader& reader, const RowFormat& format, const ReadOptions& options,
                     ReadReport& report, const std::function<bool(TimeNs)>& parse_row) {
  bool have_previous = false;
  TimeNs first_t = 0, previous_t = 0;
  std::size_t first_line = 0;
  std::size_t previous_line = 0;
  std::size_t kept = 0;
  // The caller may already stand on the first data line (after a header check).
  bool have_line = !reader.text().empty() && !reader.is_comment();
  if (!have_line) have_line = reader.next_data_line();
  for (; have_line; have_line = reader.next_data_line()) {
    ++report.data_rows;
    reader.require_field_count(format.field_count, format.layout);
    const TextField& time_field = reader.fields()[format.time_field];
    const TimeNs t = reader.time(time_field, format.time_unit);
    if (have_previous && t < previous_t) {
      reader.fail(time_field, "time " + format_time(t, format.time_unit) + " " +
                                  std::string(time_unit_name(format.time_unit)) + " is before " +
                                  format_time(previous_t, format.time_unit) + " on line " +
                                  std::to_string(previous_line) + "; timestamps must be strictly increasing");
    }
    if (have_previous && t == previous_t) {
      if (options.duplicates == DuplicatePolicy::kError) {
        reader.fail(time_field, "time " + format_time(t, format.time_unit) + " " +
                                    std::string(time_unit_name(format.time_unit)) + " repeats line " +
                                    std::to_string(previous_line) +
                                    "; timestamps must be strictly increasing (the duplicates policy keep-first "
                                    "keeps the first row and reports the others)");
      }
      report.skipped_duplicate_lines.push_back(reader.line_number());
      continue;
    }
    // Everything downstream takes differences of times (spans, knot counts): refuse a file whose
    // span does not fit in int64 ns rather than let a difference overflow.
    if (have_previous && std::uint64_t(t) - std::uint64_t(first_t) > std::uint64_t(kMaxTimeNs)) {
      reader.fail(time_field, "time " + format_time(t, format.time_unit) + " " +
                                  std::string(time_unit_name(format.time_unit)) + " is too far after " +
                                  format_time(first_t, format.time_unit) + " on line " + std::to_string(first_line) +
                                  ": the times of a file must span at most the int64 ns range, so valid times "
                                  "here are [" + format_time(first_t, format.time_unit) + ", " +
                                  format_time(TimeNs(std::uint64_t(first_t) + std::uint64_t(kMaxTimeNs)),
                                              format.time_unit) + "] " +
                                  std::string(time_unit_name(format.time_unit)));
    }
    if (!parse_row(t)) continue;
    if (kept == 0) {
      first_t = t;
      first_line = reader.line_number();
    }
    ++kept;
    have_previous = true;
    previous_t = t;
    previous_line = reader.line_number();
  }
  if (kept == 0) {
    reader.fail_at_end(report.data_rows == 0 ? "no data rows; expected lines of " + std::string(format.layout)
                                             : "every data row was skipped (see the policies); no samples left");
  }
}

void check_optional_header(TextLineReader& reader, const RowFormat& format, std::string_view format_name) {
  if (!reader.next_line()) reader.fail_at_end("empty file; expected " + std::string(format_name) + " rows of " +
                                              std::string(format.layout));
  if (!reader.is_comment()) return;
  if (reader.fields().size() != format.field_count) {
    reader.fail(1, "header " + quoted_excerpt(reader.text()) + " has " + std::to_string(reader.fields().size()) +
                       " columns; " + std::string(format_name) + " has " + std::to_string(format.field_count) +
                       ": " + std::string(format.layout));
  }
  reader.next_data_line();
}

bool skip_non_finite_row(const TextLineReader& reader, std::size_t first, const ReadOptions& options,
                         ReadReport& report) {
  if (options.non_finite != NonFinitePolicy::kSkipRow) return false;
  const auto& fields = reader.fields();
  for (std::size_t i = first; i < fields.size(); ++i) {
    const Parsed<double> number = parse_number_text(fields[i].text);
    if (number.ok() && !std::isfinite(number.value)) {
      report.skipped_non_finite_lines.push_back(reader.line_number());
      return true;
    }
  }
  return false;
}

Eigen::Vector3d vector3(const TextLineReader& reader, std::size_t first, std::string_view prefix) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    v(i) = reader.finite_number(reader.fields()[first + std::size_t(i)], prefix, std::string_view("xyz").substr(i, 1));
  }
  return v;
}

SO3d unit_quaternion(const TextLineReader& reader, const TextField& first_field, const Eigen::Vector4d& q,
                     const ReadOptions& options, ReadReport& report) {
  const double norm = q.norm();
  const double deviation = std::abs(norm - 1.0);
  if (!(deviation <= options.quaternion_norm_tolerance)) {
    reader.fail(first_field, "quaternion (qx, qy, qz, qw) = (" + format_double(q(0)) + ", " + format_double(q(1)) +
                                 ", " + format_double(q(2)) + ", " + format_double(q(3)) + ") has norm " +
                                 format_double(norm) + "; expected |norm - 1| <= " +
                                 format_double(options.quaternion_norm_tolerance) +
                                 " (the readers' quaternion tolerance; Python keyword quaternion_norm_tolerance)");
  }
  report.max_quaternion_norm_error = std::max(report.max_quaternion_norm_error, deviation);
  // Within the group's tolerance from_parameters keeps unit-up-to-rounding quaternions bit for
  // bit (exact round trips, and equal values in any file format give bit-identical fits);
  // beyond it, normalise here.
  return SO3d::from_parameters(deviation <= SO3d::kUnitNormTolerance ? q : Eigen::Vector4d(q / norm));
}

SO3d unit_quaternion(const TextLineReader& reader, std::size_t x, std::size_t y, std::size_t z, std::size_t w,
                     const ReadOptions& options, ReadReport& report) {
  const auto& f = reader.fields();
  const Eigen::Vector4d q(reader.finite_number(f[x], "qx"), reader.finite_number(f[y], "qy"),
                          reader.finite_number(f[z], "qz"), reader.finite_number(f[w], "qw"));
  return unit_quaternion(reader, f[std::min({x, y, z, w})], q, options, report);
}

void check_writable_time(TimeNs previous, TimeNs current, std::size_t index) {
  if (!(previous < current)) {
    throw InvalidArgument("sample " + std::to_string(index) + ": time " + std::to_string(current) +
                          " ns is not after " + std::to_string(previous) +
                          " ns of the previous sample; a written file must have strictly increasing times");
  }
}

void check_writable_values(const Eigen::Ref<const Eigen::VectorXd>& values, std::size_t index) {
  if (!values.allFinite()) {
    throw InvalidArgument("sample " + std::to_string(index) +
                          " has a non-finite value; a written file must hold finite numbers only");
  }
}

void write_text_file(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  const auto discard = [&](const std::string& why) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw FileError(why);
  };
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError("cannot create '" + temporary.string() + "': " + std::strerror(errno));
    try {
      write(out);
    } catch (...) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw;
    }
    out.close();
    if (!out) discard("cannot write '" + temporary.string() + "'");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) discard("cannot rename '" + temporary.string() + "' to '" + path.string() + "': " + error.message());
}

void write_row(std::ostream& out, TimeNs t_ns, TimeUnit unit, const Eigen::Ref<const Eigen::VectorXd>& values,
               char separator) {
  std::string row = format_time(t_ns, unit);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    row += separator;
    row += format_double(values(i));
  }
  row += '\n';
  out << row;
}

}  // namespace liespline::io::detail
