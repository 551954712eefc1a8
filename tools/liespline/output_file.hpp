#pragma once
// Where a subcommand writes its result: standard output, or a file that is replaced atomically
// (written to a temporary beside it, renamed on commit), so a failed or interrupted run never
// leaves a truncated file behind. An existing file keeps its permission mode; a symbolic link is
// kept and the file it points to is replaced.

#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>

#include "temporary_files.hpp"

namespace liespline::cli {

/// For the --help of every option that writes a file through OutputFile.
inline constexpr const char* kOutputFileHelp =
    "replaced atomically: a failed or interrupted run leaves no partial file; an existing file keeps its "
    "permission mode; a symbolic link is kept and the file it points to is replaced";

class OutputFile {
 public:
  /// No path: standard output.
  explicit OutputFile(const std::optional<std::filesystem::path>& path);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~OutputFile();

  std::ostream& stream();
  /// Flushes and closes the temporary; throws io::FileError when writing failed (for standard
  /// output the message says the output is incomplete). commit() calls it.
  void finish();
  /// finish(), then, for a file, renames the temporary onto the target.
  void commit();

 private:
  std::optional<std::filesystem::path> path_;
  std::filesystem::path target_, temporary_;
  std::optional<TemporaryFileRegistration> registration_;
  std::ofstream file_;
  bool finished_ = false, committed_ = false;
};

}  // namespace liespline::cli
