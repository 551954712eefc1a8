// `liespline eval`: value and derivatives up to jerk of a spline file, as CSV (the spline's own
// derivatives, or body-frame / world-frame ones), or its poses as a TUM trajectory.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "liespline/io/tum.hpp"
#include "loaded_spline.hpp"
#include "number_checks.hpp"
#include "output_file.hpp"
#include "output_paths.hpp"
#include "sample_times.hpp"
#include "subcommands.hpp"
#include "usage_error.hpp"

namespace liespline::cli {
namespace {

struct EvalOptions {
  std::string spline_path;
  std::optional<std::string> times_path;
  std::optional<double> rate_hz;
  std::optional<std::string> out_path;
  std::string format = "csv";
  std::optional<std::string> frame;
};

void write_tum(const LoadedSpline& spline, const std::vector<TimeNs>& times, std::ostream& out) {
  std::vector<PoseSample> poses;
  poses.reserve(times.size());
  for (const TimeNs t : times) poses.push_back(spline.pose(t));
  io::write_tum_trajectory(out, poses);
}

// Throws InvalidArgument when the requested output does not exist for this spline's group.
void require_supported(const EvalOptions& options, const SplineShape& shape) {
  const std::string group(io::group_name(shape.group));
  if (options.format == "tum" && !shape.is_pose_spline) {
    throw InvalidArgument(options.spline_path + ": --format tum needs a pose spline (group SE3 or R3xSO3); this one is " +
                          group + " (use --format csv)");
  }
  if (options.frame && !shape.is_pose_spline && !shape.is_rotation_spline) {
    throw InvalidArgument(options.spline_path + ": --frame applies to SO3, SE3 and R3xSO3 splines; an " + group +
                          " spline has no frame (leave --frame out)");
  }
}

void write_output(const EvalOptions& options, const LoadedSpline& spline, const std::vector<TimeNs>& times,
                  std::ostream& out) {
  if (options.format == "tum") return write_tum(spline, times, out);
  std::optional<Frame> frame;
  if (options.frame) frame = *options.frame == "body" ? Frame::kBody : Frame::kWorld;
  write_csv(spline.csv_columns(frame), [&](TimeNs t, std::vector<double>& row) { spline.csv_values(frame, t, row); },
            times, out);
}

std::string seconds_text(TimeNs duration_ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", 1e-9 * static_cast<double>(duration_ns));
  return text;
}

// The times inside the spline file's measurement gaps, where the spline is bridged by its prior:
// a warning on stderr with the count and the gaps that hold them (the longest first).
void warn_about_times_in_gaps(const std::vector<MeasurementGap>& gaps, const std::vector<TimeNs>& times) {
  struct Held {
    const MeasurementGap* gap;
    std::size_t first, end;  // the times strictly inside the gap: times[first, end)
  };
  std::vector<Held> held;
  for (const MeasurementGap& gap : gaps) {
    const auto first = std::upper_bound(times.begin(), times.end(), gap.begin_ns);
    const auto end = std::lower_bound(first, times.end(), gap.end_ns);
    if (first != end) held.push_back({&gap, std::size_t(first - times.begin()), std::size_t(end - times.begin())});
  }
  if (held.empty()) return;
  // Gaps of different lists may overlap: count each time once (held is sorted by `first`).
  std::size_t inside = 0, covered_to = 0;
  for (const Held& h : held) {
    inside += h.end - std::min(h.end, std::max(h.first, covered_to));
    covered_to = std::max(covered_to, h.end);
  }
  std::stable_sort(held.begin(), held.end(), [](const Held& a, const Held& b) {
    return a.gap->end_ns - a.gap->begin_ns > b.gap->end_ns - b.gap->begin_ns;
  });
  std::string listed;
  constexpr std::size_t kListed = 5;
  for (std::size_t n = 0; n < std::min(held.size(), kListed); ++n) {
    const MeasurementGap& g = *held[n].gap;
    listed += (n ? "; " : "") + g.list + " " + std::to_string(g.begin_ns) + " to " + std::to_string(g.end_ns) +
              " ns (" + seconds_text(g.end_ns - g.begin_ns) + " s, " + std::to_string(held[n].end - held[n].first) +
              " times)";
  }
  if (held.size() > kListed) listed += "; and " + std::to_string(held.size() - kListed) + " more gaps";
  std::fprintf(stderr,
               "liespline eval: warning: %zu of %zu times lie inside gaps of the data the spline was fitted to, "
               "where it is bridged by its prior rather than measured: %s\n",
               inside, times.size(), listed.c_str());
}

void run_eval(const EvalOptions& options) {
  if (options.format == "tum" && options.frame) {
    throw_usage_error("--frame selects CSV columns; it cannot be combined with --format tum (poses only)");
  }
  if (options.out_path) check_output_paths({{"--out", *options.out_path}});
  const io::SplineDescription description = io::read_spline_description(options.spline_path);
  const std::unique_ptr<const LoadedSpline> spline = load_spline(description);
  const SplineShape& shape = spline->shape();
  // Every input check happens before the first byte is written.
  require_supported(options, shape);
  const SampleTimes samples = options.times_path ? read_times_file(*options.times_path)
                                                 : rate_grid(shape.t_min_ns, shape.t_max_ns, *options.rate_hz);
  require_inside(samples, shape.t_min_ns, shape.t_max_ns, options.spline_path);
  warn_about_times_in_gaps(description.measurement_gaps, samples.times);
  OutputFile output(options.out_path ? std::optional<std::filesystem::path>(*options.out_path) : std::nullopt);
  write_output(options, *spline, samples.times, output.stream());
  output.commit();
}

constexpr const char* kColumns =
    "Output (--format csv): one header line, then one row per time; numbers with 17 significant digits.\n"
    "Without --frame, the spline's own derivatives (angular quantities in the body frame):\n"
    "  SO3     t_ns,qx,qy,qz,qw,wx,wy,wz,dwx,dwy,dwz,ddwx,ddwy,ddwz\n"
    "  Rn      t_ns,p1..pn,v1..vn,a1..an,j1..jn\n"
    "  R3xSO3  t_ns,qx,qy,qz,qw,tx,ty,tz,wx,wy,wz,vx,vy,vz,dwx,dwy,dwz,ax,ay,az,ddwx,ddwy,ddwz,jx,jy,jz\n"
    "          (v, a, j: world-frame derivatives of the position)\n"
    "  SE3     t_ns,qx,qy,qz,qw,tx,ty,tz, body twist xi_vx..xi_wz (translation, rotation),\n"
    "          then its first and second time derivatives dxi_vx..dxi_wz, ddxi_vx..ddxi_wz\n"
    "With --frame F (F = body or world; SO3, SE3, R3xSO3), the same layout for both pose models:\n"
    "  t_ns,qx,qy,qz,qw,tx,ty,tz, F_vx,F_vy,F_vz,F_wx,F_wy,F_wz, F_dvx..F_dwz, F_ddvx..F_ddwz\n"
    "  (SO3: no t*, F_v*, F_dv*, F_ddv* columns). v: linear velocity, w: angular velocity, d/dd: their\n"
    "  first and second time derivatives, all in frame F:\n"
    "  body   w = body angular velocity (gyroscope), v = R^T pdot; d/dt of these body-frame vectors\n"
    "         (identical to the SE3 body twist and its derivatives, for either pose model)\n"
    "  world  v = pdot, dv = pddot, ddv = pdddot; w = R w_body, dw = R dw_body, ddw = R (w x dw + ddw)_body\n"
    "Output (--format tum, SE3 and R3xSO3): '# timestamp tx ty tz qx qy qz qw' header, then one pose\n"
    "  per time: seconds with 9 decimals (exact), position [m], quaternion (body to world) w last.\n";

/// The help footer: the column layouts, then which splines the tool loads (io::LoadableSplines).
std::string footer() {
  return kColumns + ("Loadable splines: groups SO3, SE3, R3xSO3, Rn (dim " + std::to_string(io::kMinLoadableRnDim) +
                     ".." + std::to_string(io::kMaxLoadableRnDim) + "), orders " +
                     std::to_string(io::kMinLoadableOrder) + ".." + std::to_string(io::kMaxLoadableOrder) + ".");
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* eval = app.add_subcommand(
      "eval", "Evaluate a spline file at given times: value, velocity, acceleration and jerk as CSV, or poses as TUM");
  eval->add_option("SPLINE", options->spline_path, "spline file (liespline-spline/1 JSON)")->required();
  CLI::Option_group* sampling = eval->add_option_group("sampling", "where to evaluate (exactly one)");
  sampling->add_option("--times", options->times_path,
                       "file with one int64 timestamp in ns per line (surrounding spaces allowed); timestamps "
                       "must be strictly increasing and inside the spline's interval [t_min, t_max]; blank, "
                       "non-integer, unsorted or duplicate lines are errors naming FILE:LINE");
  sampling->add_option("--rate", options->rate_hz,
                       "sample at HZ from t_min: t_i = t_min + i*P with the integer period P = round(1e9/HZ) ns, "
                       "up to t_max, which is included when it lies on this grid; HZ in (0, 2e9]")
      ->check(positive_number(2e9));  // a period that rounds to at least 1 ns
  sampling->require_option(1);
  eval->add_option("--format", options->format,
                   "csv: value and derivatives (columns below); tum: poses only, TUM trajectory format "
                   "(pose splines)")
      ->check(CLI::IsMember({"csv", "tum"}))
      ->capture_default_str();
  eval->add_option("--frame", options->frame,
                   "CSV derivatives in one frame for both pose models: body (body angular velocity, body "
                   "linear velocity R^T pdot and their time derivatives) or world (pdot, pddot, pdddot and R w "
                   "with its time derivatives); without it, the spline's own derivatives")
      ->check(CLI::IsMember({"body", "world"}));
  eval->add_option("--out", options->out_path,
                   std::string("write to FILE instead of standard output (") + kOutputFileHelp + ")")
      ->type_name("FILE");
  eval->footer(footer());
  eval->callback([options] { run_eval(*options); });
}

}  // namespace liespline::cli
