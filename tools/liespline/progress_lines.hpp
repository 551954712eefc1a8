#pragma once
// The progress lines of the commands that solve (fit, calibrate): one line per solver iteration
// on stderr, only when it is a terminal and --quiet is not given, so that logs and pipes stay clean.

#include <unistd.h>

#include <cstdio>
#include <functional>

#include "liespline/optimisation/trajectory_fitter.hpp"

namespace liespline::cli {

/// The progress function to give the solver; empty (no lines) when quiet or stderr is no terminal.
inline std::function<void(const FitProgress&)> terminal_progress(bool quiet) {
  if (quiet || ::isatty(STDERR_FILENO) != 1) return {};
  return [](const FitProgress& p) {
    std::fprintf(stderr, "iteration %3d  cost %.6e  change %+.3e  |gradient| %.3e  %s  %.2f s\n", p.iteration, p.cost,
                 p.cost_change, p.gradient_max_norm, p.step_accepted ? "accepted" : "rejected", p.elapsed_s);
  };
}

}  // namespace liespline::cli
