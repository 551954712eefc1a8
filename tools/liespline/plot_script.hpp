#pragma once
// Drawing figures with the scripts of tools/plots (liespline_plots.py for `demo`,
// liespline_calibration_plots.py for `calibrate`) through Debian's /usr/bin/python3 and
// matplotlib (MPLBACKEND=Agg, no display needed).

#include <filesystem>
#include <string>

namespace liespline::cli {

inline constexpr const char* kDemoPlotScript = "liespline_plots.py";
inline constexpr const char* kCalibrationPlotScript = "liespline_calibration_plots.py";

/// The script `name`: for liespline_plots.py $LIESPLINE_PLOTS_SCRIPT if set, for another the file
/// `name` in that script's directory; else <prefix>/share/liespline/NAME beside an installed
/// tool, else the source tree's tools/plots/NAME.
std::filesystem::path plot_script_path(const std::string& name = kDemoPlotScript);

/// Runs `$LIESPLINE_PYTHON (default /usr/bin/python3) SCRIPT DIR`. Throws liespline::Error with
/// the script's last output lines (and a hint to install python3-matplotlib) if it fails.
void run_plot_script(const std::filesystem::path& directory, const std::string& script_name = kDemoPlotScript);

}  // namespace liespline::cli
