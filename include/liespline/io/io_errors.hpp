#pragma once
// Errors of the file layer. Content errors (FormatError) and file-system errors (FileError) are
// separate so that callers can tell "fix the file" from "fix the path or the disk".

#include <cstddef>
#include <string>
#include <utility>

#include "liespline/core/errors.hpp"

namespace liespline::io {

/// A spline file (or a times file of the CLI) whose content is malformed or invalid. The message
/// names the source, the offending value and the valid range.
class FormatError : public Error {
 public:
  using Error::Error;
};

/// A FormatError in a line-oriented text file (TUM, EuRoC CSV, sensor.yaml, named-column CSV). The
/// message starts "source:line:column: " (1-based) so editors and users can jump to the spot; the
/// parts are also available separately.
class TextFormatError : public FormatError {
 public:
  TextFormatError(std::string source, std::size_t line, std::size_t column, const std::string& what)
      : FormatError(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what),
        source_(std::move(source)), line_(line), column_(column) {}
  const std::string& source() const { return source_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }

 private:
  std::string source_;
  std::size_t line_, column_;
};

/// A file that cannot be opened, read, written or renamed.
class FileError : public Error {
 public:
  using Error::Error;
};

}  // namespace liespline::io
