#pragma once
// Where a subcommand writes its result: standard output, or a file that is replaced atomically
// (written to a temporary beside it, renamed on commit), so a failed run never leaves a
// truncated file behind.

#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>

namespace liespline::cli {

class OutputFile {
 public:
  /// No path: standard output.
  explicit OutputFile(const std::optional<std::filesystem::path>& path);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~OutputFile();

  std::ostream& stream();
  /// Flushes and, for a file, renames the temporary onto the target. Throws io::FileError when
  /// writing failed (for standard output the message says the output is incomplete).
  void commit();

 private:
  std::optional<std::filesystem::path> path_;
  std::filesystem::path temporary_;
  std::ofstream file_;
  bool committed_ = false;
};

}  // namespace liespline::cli
