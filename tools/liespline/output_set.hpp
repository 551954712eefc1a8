#pragma once
// Files a subcommand writes together, all or none: each is staged as the temporary of an
// OutputFile, and only when every one is complete are they renamed onto their targets. A failure
// while staging removes every temporary and leaves the targets as they were.

#include <filesystem>
#include <memory>
#include <ostream>
#include <vector>

#include "output_file.hpp"

namespace liespline::cli {

class OutputSet {
 public:
  /// Starts staging `path` (its directory must exist); the stream is valid until commit().
  std::ostream& add(const std::filesystem::path& path);
  /// Completes every temporary, then renames them in the order added. Should a rename fail (the
  /// targets were checked beforehand, so only a change under our feet can), the message names the
  /// files already in place.
  void commit();

 private:
  std::vector<std::filesystem::path> paths_;
  std::vector<std::unique_ptr<OutputFile>> files_;
};

}  // namespace liespline::cli
