#pragma once
// Temporary output files that SIGINT and SIGTERM must not leave behind. The handler may only call
// async-signal-safe functions, so the paths live in a fixed table of character buffers (no
// allocation, no locks): it unlinks every registered path, restores the default action and raises
// the signal again, so the process still ends with the signal's status (128 + N in a shell).

#include <filesystem>

namespace liespline::cli {

/// Installs the handler for SIGINT and SIGTERM; main() calls it once, before any work.
void remove_temporary_files_on_signals();

/// A registered path, removed by the handler until the registration ends (destructor). Register
/// before creating the file, so that there is no moment at which a signal would leave it behind.
class TemporaryFileRegistration {
 public:
  /// Throws liespline::Error when the path is too long or every slot of the table is taken.
  explicit TemporaryFileRegistration(const std::filesystem::path& path);
  TemporaryFileRegistration(const TemporaryFileRegistration&) = delete;
  TemporaryFileRegistration& operator=(const TemporaryFileRegistration&) = delete;
  ~TemporaryFileRegistration();

 private:
  int slot_;
};

}  // namespace liespline::cli
