#pragma once
// Errors of the file layer. Content errors (FormatError) and file-system errors (FileError) are
// separate so that callers can tell "fix the file" from "fix the path or the disk".

#include "liespline/core/errors.hpp"

namespace liespline::io {

/// A spline file (or a times file of the CLI) whose content is malformed or invalid. The message
/// names the source, the offending value and the valid range.
class FormatError : public Error {
 public:
  using Error::Error;
};

/// A file that cannot be opened, read, written or renamed.
class FileError : public Error {
 public:
  using Error::Error;
};

}  // namespace liespline::io
