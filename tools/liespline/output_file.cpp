#include "output_file.hpp"

#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>
#include <system_error>

#include <unistd.h>

#include "liespline/io/io_errors.hpp"

namespace liespline::cli {

OutputFile::OutputFile(const std::optional<std::filesystem::path>& path) : path_(path) {
  if (!path_) return;
  // The process id keeps two concurrent runs writing the same target from sharing a temporary.
  temporary_ = *path_;
  temporary_ += ".tmp-" + std::to_string(::getpid());
  file_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!file_) {
    throw io::FileError("cannot create output file '" + temporary_.string() + "': " + std::strerror(errno));
  }
}

OutputFile::~OutputFile() {
  if (path_ && !committed_) {
    file_.close();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

std::ostream& OutputFile::stream() { return path_ ? static_cast<std::ostream&>(file_) : std::cout; }

void OutputFile::commit() {
  if (!path_) {
    std::cout.flush();
    if (!std::cout) throw io::FileError("writing to standard output failed; the output is incomplete");
    committed_ = true;
    return;
  }
  file_.close();
  if (!file_) throw io::FileError("cannot write output file '" + temporary_.string() + "'; nothing was written to '" + path_->string() + "'");
  std::error_code error;
  std::filesystem::rename(temporary_, *path_, error);
  if (error) {
    throw io::FileError("cannot rename '" + temporary_.string() + "' to '" + path_->string() + "': " + error.message());
  }
  committed_ = true;
}

}  // namespace liespline::cli
