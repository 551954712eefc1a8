#pragma once
// The demos' clock: the wall time since the run began, and "[  1.2 s] what" lines on stderr as
// each stage starts when stderr is a terminal (nothing in a pipe or a test, so that the report
// on stdout stays the whole output).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace liespline::cli {

class DemoStages {
 public:
  using Clock = std::chrono::steady_clock;

  /// Seconds since `start`.
  static double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

  /// Seconds since the run began.
  double elapsed() const { return seconds_since(start_); }

  /// Announces a stage on a terminal.
  void operator()(const std::string& what) const {
    if (terminal_) std::fprintf(stderr, "[%5.1f s] %s\n", elapsed(), what.c_str());
  }

 private:
  Clock::time_point start_ = Clock::now();
  bool terminal_ = ::isatty(STDERR_FILENO) == 1;
};

}  // namespace liespline::cli
