#pragma once
// Drawing figures with tools/plots/liespline_plots.py through Debian's /usr/bin/python3 and
// matplotlib (MPLBACKEND=Agg, no display needed).

#include <filesystem>

namespace liespline::cli {

/// The script: $LIESPLINE_PLOTS_SCRIPT if set, else <prefix>/share/liespline/liespline_plots.py
/// beside an installed tool, else the source tree's tools/plots/liespline_plots.py.
std::filesystem::path plot_script_path();

/// Runs `$LIESPLINE_PYTHON (default /usr/bin/python3) SCRIPT DIR`. Throws liespline::Error with
/// the script's last output lines (and a hint to install python3-matplotlib) if it fails.
void run_plot_script(const std::filesystem::path& directory);

}  // namespace liespline::cli
