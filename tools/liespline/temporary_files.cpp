#include "temporary_files.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <string>

#include "liespline/core/errors.hpp"

namespace liespline::cli {
namespace {

// Far more than one run needs: `fit` stages at most four files at once, `simulate` five.
constexpr int kSlots = 16;
constexpr std::size_t kMaxPathBytes = 4096;  // PATH_MAX on Linux, terminator included

struct Slot {
  std::atomic<bool> taken{false};  // owned by a registration
  std::atomic<bool> armed{false};  // path is complete: the handler may unlink it
  char path[kMaxPathBytes];
};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler reads the flags");

Slot slots[kSlots];

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_and_reraise(int signal_number) {
  for (Slot& slot : slots) {
    if (slot.armed.load(std::memory_order_acquire)) ::unlink(slot.path);
  }
  // The signal is blocked while its handler runs: re-raised, it ends the process as soon as the
  // handler returns, with the default action and the status a parent expects.
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

}  // namespace

void remove_temporary_files_on_signals() {
  for (const int signal_number : kSignals) {
    struct sigaction current {};
    ::sigaction(signal_number, nullptr, &current);
    if (current.sa_handler == SIG_IGN) continue;  // e.g. started with nohup: stay immune
    struct sigaction action {};
    action.sa_handler = remove_and_reraise;
    sigemptyset(&action.sa_mask);
    for (const int other : kSignals) sigaddset(&action.sa_mask, other);  // one cleanup at a time
    ::sigaction(signal_number, &action, nullptr);
  }
}

TemporaryFileRegistration::TemporaryFileRegistration(const std::filesystem::path& path) : slot_(-1) {
  const std::string& text = path.native();
  if (text.size() >= kMaxPathBytes) {
    throw Error("output path too long (" + std::to_string(text.size()) + " bytes; at most " +
                std::to_string(kMaxPathBytes - 1) + "): '" + text + "'");
  }
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (slots[i].taken.compare_exchange_strong(expected, true)) {
      slot_ = i;
      break;
    }
  }
  if (slot_ < 0) throw Error("more than " + std::to_string(kSlots) + " temporary output files at once");
  std::memcpy(slots[slot_].path, text.c_str(), text.size() + 1);
  slots[slot_].armed.store(true, std::memory_order_release);
}

TemporaryFileRegistration::~TemporaryFileRegistration() {
  slots[slot_].armed.store(false, std::memory_order_release);
  slots[slot_].taken.store(false, std::memory_order_release);
}

}  // namespace liespline::cli
