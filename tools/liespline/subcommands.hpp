#pragma once
// Each subcommand lives in its own source file and registers itself on the app; main() only
// calls these. A subcommand's work runs from its CLI11 callback and reports bad input by throwing
// a liespline::Error, which main() turns into a message and exit status 1 (usage errors throw
// CLI::ParseError: exit status 2).

#include <CLI/CLI.hpp>

namespace liespline::cli {

/// `liespline eval SPLINE.json (--times FILE | --rate HZ) [--format csv|tum] [--frame body|world] [--out FILE]`
void add_eval_command(CLI::App& app);

/// `liespline info SPLINE.json [--json]`
void add_info_command(CLI::App& app);

/// `liespline simulate --out-dir DIR (--spline FILE | --trajectory handheld|drone) [...]`
void add_simulate_command(CLI::App& app);

/// `liespline fit --poses FILE [--imu FILE --imu-noise sensor.yaml] --out SPLINE.json [...]`
void add_fit_command(CLI::App& app);

/// `liespline demo [--plot DIR] [--json] [...]`: simulate, fit twice, report
void add_demo_command(CLI::App& app);

/// `liespline calibrate --target Y --cams Y --imu Y --imu-data CSV --corners CSV --out Y [...]`:
/// camera–IMU extrinsics and time shifts (Kalibr camchain-imucam.yaml)
void add_calibrate_command(CLI::App& app);

/// `liespline detect --cams-dir mav0 --target aprilgrid.yaml --out corners.csv [--cams Y] [...]`:
/// AprilGrid corners of an ASL recording's images
void add_detect_command(CLI::App& app);

}  // namespace liespline::cli
