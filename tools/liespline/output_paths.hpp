#pragma once
// Output paths, checked before a subcommand starts its work: a run that cannot write its result
// fails at once (exit status 1, "--option: cannot write 'PATH': why") and writes nothing, rather
// than after a long fit. Writing onto a symbolic link writes the file it points to.

#include <filesystem>
#include <string>
#include <vector>

namespace liespline::cli {

/// The file that writing `path` replaces: `path` itself, or for a symbolic link (a chain of them)
/// the file it points to, which need not exist yet. The link itself is kept.
std::filesystem::path output_target(const std::filesystem::path& path);

/// What an output option names: a file, or a directory to write files into (created if needed).
struct OutputPath {
  enum class Kind { kFile, kFileInNewDirectories, kDirectory };
  std::string option;  ///< "--out", for messages
  std::filesystem::path path;
  Kind kind = Kind::kFile;
};

/// Throws io::FileError naming the option and the path when one cannot be written: a file that is
/// a directory, a directory that is a file, a missing parent directory (kFile), a directory this
/// process may not create files in, or two options naming the same file.
void check_output_paths(const std::vector<OutputPath>& outputs);

/// Creates `directory` and its missing parents; io::FileError "<what>cannot create directory '...':
/// <reason>" if that fails (`what` names the option, e.g. "--plot: ", or is empty).
void create_output_directory(const std::filesystem::path& directory, const std::string& what = {});

}  // namespace liespline::cli
