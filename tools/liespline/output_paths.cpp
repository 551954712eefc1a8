#include "output_paths.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <system_error>

#include "liespline/io/io_errors.hpp"

namespace liespline::cli {
namespace fs = std::filesystem;
namespace {

constexpr int kMaxSymlinkHops = 40;  // Linux's limit (ELOOP)

[[noreturn]] void refuse(const OutputPath& output, const std::string& why) {
  throw io::FileError(output.option + ": cannot write '" + output.path.string() + "': " + why);
}

fs::file_type type_of(const fs::path& path) {
  std::error_code ignored;  // not_found on error: the checks below then name the missing directory
  return fs::status(path, ignored).type();
}

// `directory` must be a directory this process may create files in; with `may_create`, a missing
// one is fine when its nearest existing ancestor is such a directory (create_directories).
void check_directory(const OutputPath& output, fs::path directory, bool may_create) {
  if (directory.empty()) directory = ".";
  while (may_create && type_of(directory) == fs::file_type::not_found) {
    fs::path up = directory.parent_path();
    if (up.empty()) up = ".";
    if (up == directory) break;
    directory = up;
  }
  const fs::file_type type = type_of(directory);
  if (type == fs::file_type::not_found) refuse(output, "the directory '" + directory.string() + "' does not exist");
  if (type != fs::file_type::directory) refuse(output, "'" + directory.string() + "' is not a directory");
  if (::access(directory.c_str(), W_OK | X_OK) != 0) {
    refuse(output, "cannot create files in '" + directory.string() + "': " + std::strerror(errno));
  }
}

void check_output_path(const OutputPath& output) {
  using Kind = OutputPath::Kind;
  if (output.kind == Kind::kDirectory) {
    const fs::file_type type = type_of(output.path);
    if (type != fs::file_type::not_found && type != fs::file_type::directory) refuse(output, "it is not a directory");
    return check_directory(output, output.path, true);
  }
  const fs::path target = output_target(output.path);
  if (type_of(target) == fs::file_type::directory) refuse(output, "it is a directory");
  check_directory(output, target.parent_path(), output.kind == Kind::kFileInNewDirectories);
}

}  // namespace

fs::path output_target(const fs::path& path) {
  fs::path target = path;
  for (int hops = 0; fs::is_symlink(target); ++hops) {
    if (hops == kMaxSymlinkHops) throw io::FileError("'" + path.string() + "': too many levels of symbolic links");
    const fs::path next = fs::read_symlink(target);
    target = next.is_absolute() ? next : target.parent_path() / next;
  }
  return target;
}

void check_output_paths(const std::vector<OutputPath>& outputs) {
  std::map<fs::path, const OutputPath*> files;  // by target, to refuse two options writing one file
  for (const OutputPath& output : outputs) {
    check_output_path(output);
    if (output.kind == OutputPath::Kind::kDirectory) continue;
    const fs::path key = fs::absolute(output_target(output.path)).lexically_normal();
    const auto [other, inserted] = files.emplace(key, &output);
    if (!inserted) refuse(output, "the same file as " + other->second->option + " '" + other->second->path.string() + "'");
  }
}

void create_output_directory(const std::filesystem::path& directory, const std::string& what) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) throw io::FileError(what + "cannot create directory '" + directory.string() + "': " + error.message());
}

}  // namespace liespline::cli
