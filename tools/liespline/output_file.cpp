#include "output_file.hpp"

#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>
#include <system_error>

#include <unistd.h>

#include "liespline/io/io_errors.hpp"
#include "output_paths.hpp"

namespace liespline::cli {
namespace fs = std::filesystem;

OutputFile::OutputFile(const std::optional<fs::path>& path) : path_(path) {
  if (!path_) return;
  target_ = output_target(*path_);
  // Beside the target, so that the rename stays on one file system; the process id keeps two
  // concurrent runs writing the same target from sharing a temporary.
  temporary_ = target_;
  temporary_ += ".tmp-" + std::to_string(::getpid());
  registration_.emplace(temporary_);
  file_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!file_) {
    throw io::FileError("cannot create output file '" + temporary_.string() + "': " + std::strerror(errno));
  }
  // The replacement gets the replaced file's mode (a private 600 file stays private), set before
  // anything is written into it.
  std::error_code error;
  const fs::file_status existing = fs::status(target_, error);
  if (!error && fs::is_regular_file(existing)) {
    fs::permissions(temporary_, existing.permissions(), fs::perm_options::replace, error);
    if (error) {
      file_.close();
      std::error_code ignored;
      fs::remove(temporary_, ignored);  // no destructor runs for a constructor that throws
      throw io::FileError("cannot give '" + temporary_.string() + "' the mode of '" + target_.string() +
                          "': " + error.message());
    }
  }
}

OutputFile::~OutputFile() {
  if (path_ && !committed_) {
    file_.close();
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
}

std::ostream& OutputFile::stream() { return path_ ? static_cast<std::ostream&>(file_) : std::cout; }

void OutputFile::finish() {
  if (finished_) return;
  if (!path_) {
    std::cout.flush();
    if (!std::cout) throw io::FileError("writing to standard output failed; the output is incomplete");
  } else {
    file_.close();
    if (!file_) {
      throw io::FileError("cannot write output file '" + temporary_.string() + "'; nothing was written to '" +
                          path_->string() + "'");
    }
  }
  finished_ = true;
}

void OutputFile::commit() {
  finish();
  if (path_) {
    std::error_code error;
    fs::rename(temporary_, target_, error);
    if (error) {
      throw io::FileError("cannot rename '" + temporary_.string() + "' to '" + target_.string() + "': " +
                          error.message());
    }
    registration_.reset();  // the temporary is gone: nothing for a signal to remove
  }
  committed_ = true;
}

}  // namespace liespline::cli
