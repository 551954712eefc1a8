// Exact time parsing, number parsing and the line tokenizer shared by every text reader.

#include "liespline/io/text_parsing.hpp"

#include "liespline/io/read_options.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <limits>
#include <system_error>

namespace liespline::io {
namespace {

constexpr std::string_view kBlank = " \t";

bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(kBlank);
  if (first == std::string_view::npos) return s.substr(s.size());
  return s.substr(first, s.find_last_not_of(kBlank) - first + 1);
}

std::string time_syntax(TimeUnit unit) {
  return unit == TimeUnit::kNanoseconds
             ? "an integer number of nanoseconds in the int64 range"
             : "decimal seconds with at most 9 decimals and no exponent, within the int64 ns range "
               "(about ±292 years)";
}

}  // namespace

std::string_view time_unit_name(TimeUnit unit) { return unit == TimeUnit::kNanoseconds ? "ns" : "s"; }

Parsed<TimeNs> parse_time_text(std::string_view text, TimeUnit unit) {
  const auto failure = [&](std::string why) {
    return Parsed<TimeNs>{0, "time " + quoted_excerpt(text) + " " + why + "; expected " + time_syntax(unit)};
  };
  std::size_t i = 0;
  const bool negative = !text.empty() && text[0] == '-';
  if (!text.empty() && (text[0] == '-' || text[0] == '+')) ++i;
  // Magnitude in ns, accumulated as unsigned so that INT64_MIN (2^63) is reachable.
  const std::uint64_t max_magnitude = std::uint64_t(std::numeric_limits<TimeNs>::max()) + (negative ? 1 : 0);
  const std::uint64_t scale = unit == TimeUnit::kNanoseconds ? 1 : std::uint64_t(kNanosecondsPerSecond);
  std::uint64_t whole = 0;
  std::size_t digits = 0;
  for (; i < text.size() && is_digit(text[i]); ++i, ++digits) {
    const std::uint64_t d = std::uint64_t(text[i] - '0');
    if (whole > (max_magnitude / scale - d) / 10) return failure("does not fit in int64 nanoseconds");
    whole = whole * 10 + d;
  }
  std::uint64_t fraction_ns = 0;
  if (unit == TimeUnit::kSeconds && i < text.size() && text[i] == '.') {
    ++i;
    std::uint64_t place = std::uint64_t(kNanosecondsPerSecond);
    std::size_t decimals = 0;
    for (; i < text.size() && is_digit(text[i]); ++i, ++decimals, ++digits) {
      if (decimals == 9) return failure("has more than 9 decimals (finer than 1 ns)");
      place /= 10;
      fraction_ns += std::uint64_t(text[i] - '0') * place;
    }
  }
  if (digits == 0 || i != text.size()) {
    return failure(i < text.size() ? "has an unexpected character " + quoted_excerpt(text.substr(i, 1)) : "has no digits");
  }
  const std::uint64_t magnitude = whole * scale;
  if (fraction_ns > max_magnitude - magnitude) return failure("does not fit in int64 nanoseconds");
  const std::uint64_t total = magnitude + fraction_ns;
  // Two's complement negation in unsigned arithmetic is well defined, also for 2^63.
  return {negative ? static_cast<TimeNs>(~total + 1) : static_cast<TimeNs>(total), {}};
}

Parsed<double> parse_number_text(std::string_view text) {
  std::string_view digits = text;
  // from_chars rejects a leading '+'; accept one, but not "+-1" or "+nan" oddities.
  if (digits.size() > 1 && digits[0] == '+' && (is_digit(digits[1]) || digits[1] == '.')) digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) {
    return {0.0, "number " + quoted_excerpt(text) + " is outside the range of double (about ±1.8e308, or below 2.2e-308)"};
  }
  if (error != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    return {0.0, (text.empty() ? std::string("empty field") : "number " + quoted_excerpt(text) + " is malformed") +
                     "; expected a decimal or scientific number like -1.25 or 3e-5"};
  }
  return {value, {}};
}

std::string format_time(TimeNs t_ns, TimeUnit unit) {
  if (unit == TimeUnit::kNanoseconds) return std::to_string(t_ns);
  const std::uint64_t magnitude = t_ns < 0 ? ~std::uint64_t(t_ns) + 1 : std::uint64_t(t_ns);
  const std::uint64_t ns_per_s = std::uint64_t(kNanosecondsPerSecond);
  std::string fraction = std::to_string(magnitude % ns_per_s);
  fraction.insert(0, 9 - fraction.size(), '0');
  return (t_ns < 0 ? "-" : "") + std::to_string(magnitude / ns_per_s) + "." + fraction;
}

std::string format_double(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17);
  return std::string(buffer, result.ptr);
}

std::string format_shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string escaped_text(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte >= 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

std::string quoted_excerpt(std::string_view text) {
  constexpr std::size_t kShown = 40;
  return "'" + escaped_text(text.substr(0, kShown)) + (text.size() > kShown ? "...'" : "'");
}

std::string_view without_byte_order_mark(std::string_view text) {
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  return text.starts_with(kByteOrderMark) ? text.substr(kByteOrderMark.size()) : text;
}

std::ifstream open_text_file(const std::filesystem::path& path, std::string_view kind) {
  const std::string named = kind.empty() ? std::string() : std::string(kind) + " ";
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    throw FileError("cannot open " + named + "'" + path.string() + "': it is a directory; expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open " + named + "'" + path.string() + "': " + std::strerror(errno));
  return in;
}

TextLineReader::TextLineReader(std::istream& in, std::string source, FieldSeparator separator)
    : in_(in), source_(std::move(source)), separator_(separator) {}

bool TextLineReader::next_line() {
  while (std::getline(in_, line_)) {
    ++line_number_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    // A UTF-8 byte order mark (spreadsheet exports) would otherwise glue itself to the first name.
    if (line_number_ == 1) line_.erase(0, line_.size() - without_byte_order_mark(line_).size());
    if (trimmed(line_).empty()) continue;
    split();
    return true;
  }
  line_.clear();
  fields_.clear();
  return false;
}

bool TextLineReader::next_data_line() {
  while (next_line()) {
    if (!is_comment()) return true;
  }
  return false;
}

bool TextLineReader::is_comment() const { return trimmed(line_).starts_with('#'); }

std::string_view TextLineReader::comment_text() const {
  const std::string_view text(line_);
  return is_comment() ? text.substr(text.find('#') + 1) : std::string_view{};
}

void TextLineReader::split() {
  fields_.clear();
  const std::string_view text(line_);
  // A comment line is split after its '#', so a header "#timestamp [ns],w_x" yields its names.
  const std::size_t start = is_comment() ? text.find('#') + 1 : 0;
  if (separator_ == FieldSeparator::kWhitespace) {
    std::size_t i = text.find_first_not_of(kBlank, start);
    while (i != std::string_view::npos) {
      const std::size_t end = std::min(text.find_first_of(kBlank, i), text.size());
      fields_.push_back({text.substr(i, end - i), i + 1});
      i = text.find_first_not_of(kBlank, end);
    }
    return;
  }
  for (std::size_t begin = start;;) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    const std::string_view raw = text.substr(begin, comma - begin);
    const std::size_t lead = std::min(raw.find_first_not_of(kBlank), raw.size());
    fields_.push_back({trimmed(raw), begin + lead + 1});
    if (comma == text.size()) break;
    begin = comma + 1;
  }
}

void TextLineReader::fail(std::size_t column, const std::string& what) const {
  throw TextFormatError(source_, line_number_, column, what);
}

void TextLineReader::fail_at_end(const std::string& what) const {
  throw TextFormatError(source_, line_number_ + 1, 1, what);
}

void TextLineReader::require_field_count(std::size_t expected, std::string_view layout) const {
  if (fields_.size() == expected) return;
  // Point at the first surplus field, or just past the end of the line when fields are missing.
  const std::size_t column = fields_.size() > expected ? fields_[expected].column : line_.size() + 1;
  fail(column, "line " + quoted_excerpt(line_) + " has " + std::to_string(fields_.size()) + " columns; expected " +
                   std::to_string(expected) + ": " + std::string(layout));
}

double TextLineReader::finite_number(const TextField& field, std::string_view name,
                                     std::string_view name_suffix) const {
  const Parsed<double> number = parse_number_text(field.text);
  const auto named = [&] { return std::string(name) + std::string(name_suffix) + ": "; };
  if (!number.ok()) fail(field, named() + number.error);
  if (!std::isfinite(number.value)) {
    fail(field, named() + quoted_excerpt(field.text) + " is not finite; expected a finite number" + std::string(kNonFiniteHint));
  }
  return number.value;
}

TimeNs TextLineReader::time(const TextField& field, TimeUnit unit) const {
  const Parsed<TimeNs> t = parse_time_text(field.text, unit);
  if (!t.ok()) fail(field, t.error);
  return t.value;
}

}  // namespace liespline::io
