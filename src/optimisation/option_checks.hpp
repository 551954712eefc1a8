#pragma once
// Internal to liespline::fit: what the fitter's and the calibration's option checks share. They
// name an option by its field path ({0} in the text, InvalidFitOption), so that the command line
// can name its own flag instead.

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "liespline/io/text_parsing.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"

namespace liespline::fitting {

/// The shortest text that reads back to the value ("0.2", not "0.20000000000000001").
inline std::string number(double value) { return io::format_shortest(value); }

[[noreturn]] inline void fail(const std::string& text, std::vector<std::string> option_paths) {
  throw InvalidFitOption(text, std::move(option_paths));
}

inline void require_positive(double value, const std::string& option_path) {
  if (!std::isfinite(value) || !(value > 0.0)) fail("{0} = " + number(value) + " is invalid; it must be finite and > 0", {option_path});
}

}  // namespace liespline::fitting
