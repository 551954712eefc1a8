#pragma once
// The pieces every text reader of liespline shares (TUM, EuRoC CSV, sensor.yaml, named-column
// CSV): exact number and time parsing, a line tokenizer that knows where each field sits, and an
// error reporter that names source:line:column, the offending text and what was expected.
//
// Times are parsed digit by digit into int64 nanoseconds, never through a double:
// "1403636579.758555508" s becomes exactly 1403636579758555508 ns (a double holds only ~0.2 µs
// at Unix-epoch magnitudes). format_time writes them back exactly.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "liespline/core/time.hpp"
#include "liespline/io/io_errors.hpp"

namespace liespline::io {

enum class TimeUnit { kNanoseconds, kSeconds };

/// "ns" or "s".
std::string_view time_unit_name(TimeUnit unit);

/// A parsed value, or why the text is not one (error is empty on success).
template <class T>
struct Parsed {
  T value{};
  std::string error;
  bool ok() const { return error.empty(); }
};

/// Nanoseconds: an optionally signed integer. Seconds: an optionally signed decimal with at most
/// 9 decimals and no exponent. Either must fit in int64 ns.
Parsed<TimeNs> parse_time_text(std::string_view text, TimeUnit unit);

/// A decimal or scientific floating-point number (a leading '+' is allowed). "nan" and "inf" are
/// parsed (value non-finite); callers decide whether to accept them. Out-of-range magnitudes
/// (e.g. 1e400) are errors.
Parsed<double> parse_number_text(std::string_view text);

/// Seconds with exactly 9 decimals ("-0.000000001"), or the integer count of ns.
std::string format_time(TimeNs t_ns, TimeUnit unit);

/// 17 significant digits, shortest notation (%.17g): reads back to the same double.
std::string format_double(double value);

/// The shortest text that reads back to the same double ("0.2", not "0.20000000000000001"), for
/// messages and files people read.
std::string format_shortest(double value);

/// "'text'" shortened to 40 characters, for error messages. Control characters, NUL and bytes
/// outside ASCII are shown escaped (\x00, \xff, \t), so binary input never reaches a terminal raw,
/// a NUL cannot cut a message off and every message is valid UTF-8 (Python can decode it).
std::string quoted_excerpt(std::string_view text);
/// The same escaping without the quotes or the shortening (e.g. for header names).
std::string escaped_text(std::string_view text);

/// The text without a leading UTF-8 byte order mark (spreadsheet exports write one). Every reader
/// (TUM, EuRoC, CSV, sensor.yaml, spline JSON, the CLI's times files) drops it the same way.
std::string_view without_byte_order_mark(std::string_view text);

/// Opens a file for reading; FileError ("cannot open KIND 'path': ...") if it cannot be opened or
/// is a directory (an ifstream opens a directory and then reads nothing: "no data rows").
std::ifstream open_text_file(const std::filesystem::path& path, std::string_view kind = {});

/// One field of a line: its text without surrounding spaces/tabs and its 1-based column.
struct TextField {
  std::string_view text;
  std::size_t column = 1;
};

enum class FieldSeparator {
  kComma,       ///< "a, b,c": fields are trimmed; an empty field is a field
  kWhitespace,  ///< "a  b\tc": runs of spaces and tabs separate fields
};

/// Reads a text input line by line (LF or CRLF; a UTF-8 byte order mark is dropped), splits each
/// line into fields and reports errors at a line and column. Lines whose first non-blank
/// character is '#' are comments.
class TextLineReader {
 public:
  TextLineReader(std::istream& in, std::string source, FieldSeparator separator);

  /// Advances to the next non-blank line, comments included; false at the end of the input.
  bool next_line();
  /// Advances to the next line that is neither blank nor a comment.
  bool next_data_line();

  bool is_comment() const;
  /// The current line without its line ending; for a comment, the text after the '#' is
  /// comment_text() (its column is comment_column()).
  std::string_view text() const { return line_; }
  std::string_view comment_text() const;
  std::size_t line_number() const { return line_number_; }
  const std::string& source() const { return source_; }

  /// The fields of the current line; for a comment line, of the text after the '#' (a header).
  const std::vector<TextField>& fields() const { return fields_; }

  /// Throws TextFormatError at (current line, column).
  [[noreturn]] void fail(std::size_t column, const std::string& what) const;
  [[noreturn]] void fail(const TextField& field, const std::string& what) const { fail(field.column, what); }
  /// Throws TextFormatError at the line after the last one read (for "no data" errors).
  [[noreturn]] void fail_at_end(const std::string& what) const;

  /// Requires exactly `expected` fields; `layout` describes them ("timestamp tx ty tz qx qy qz qw").
  void require_field_count(std::size_t expected, std::string_view layout) const;

  /// The field as a finite double; name + name_suffix says what it is ("t" "x"), joined only
  /// for the message. Throws otherwise.
  double finite_number(const TextField& field, std::string_view name, std::string_view name_suffix = {}) const;
  /// The field as a time in `unit`; throws naming the text and the accepted syntax.
  TimeNs time(const TextField& field, TimeUnit unit) const;

 private:
  void split();

  std::istream& in_;
  std::string source_;
  FieldSeparator separator_;
  std::string line_;
  std::size_t line_number_ = 0;
  std::vector<TextField> fields_;
};

}  // namespace liespline::io
