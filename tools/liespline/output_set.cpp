#include "output_set.hpp"

#include <string>

#include "liespline/io/io_errors.hpp"

namespace liespline::cli {

std::ostream& OutputSet::add(const std::filesystem::path& path) {
  files_.push_back(std::make_unique<OutputFile>(path));
  paths_.push_back(path);
  return files_.back()->stream();
}

void OutputSet::commit() {
  for (const auto& file : files_) file->finish();
  std::string written;
  for (std::size_t i = 0; i < files_.size(); ++i) {
    try {
      files_[i]->commit();
    } catch (const io::FileError& e) {
      throw io::FileError(std::string(e.what()) +
                          (written.empty() ? "; no file was replaced" : "; already replaced:" + written));
    }
    written += " '" + paths_[i].string() + "'";
  }
}

}  // namespace liespline::cli
