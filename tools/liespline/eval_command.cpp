// `liespline eval`: value and body derivatives up to jerk of a spline file, as CSV.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "liespline/io/visit_spline.hpp"
#include "output_file.hpp"
#include "sample_csv.hpp"
#include "sample_times.hpp"
#include "subcommands.hpp"

namespace liespline::cli {
namespace {

struct EvalOptions {
  std::string spline_path;
  std::optional<std::string> times_path;
  std::optional<double> rate_hz;
  std::optional<std::string> out_path;
};

void run_eval(const EvalOptions& options) {
  const io::SplineDescription description = io::read_spline_description(options.spline_path);
  io::visit_spline(description, [&](const auto& spline) {
    // Every input check happens before the first byte is written.
    const SampleTimes samples = options.times_path
                                    ? read_times_file(*options.times_path)
                                    : rate_grid(spline.t_min_ns(), spline.t_max_ns(), *options.rate_hz);
    require_inside(samples, spline.t_min_ns(), spline.t_max_ns(), options.spline_path);
    OutputFile output(options.out_path ? std::optional<std::filesystem::path>(*options.out_path) : std::nullopt);
    write_csv(spline, samples.times, output.stream());
    output.commit();
  });
}

constexpr const char* kColumns =
    "CSV columns (one header line; numbers with 17 significant digits; angular quantities in the body frame):\n"
    "  SO3     t_ns,qx,qy,qz,qw,wx,wy,wz,dwx,dwy,dwz,ddwx,ddwy,ddwz\n"
    "  Rn      t_ns,p1..pn,v1..vn,a1..an,j1..jn\n"
    "  R3xSO3  t_ns,qx,qy,qz,qw,tx,ty,tz,wx,wy,wz,vx,vy,vz,dwx,dwy,dwz,ax,ay,az,ddwx,ddwy,ddwz,jx,jy,jz\n"
    "          (v, a, j: world-frame derivatives of the position)\n"
    "  SE3     t_ns,qx,qy,qz,qw,tx,ty,tz, body twist xi_vx..xi_wz (translation, rotation),\n"
    "          then its first and second time derivatives dxi_vx..dxi_wz, ddxi_vx..ddxi_wz\n"
    "Loadable splines: groups SO3, SE3, R3xSO3, Rn (dim 1..6), orders 2..8.";

}  // namespace

void add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* eval = app.add_subcommand(
      "eval", "Evaluate a spline file at given times: value, body velocity, acceleration and jerk, as CSV");
  eval->add_option("SPLINE", options->spline_path, "spline file (liespline-spline/1 JSON)")->required();
  CLI::Option_group* sampling = eval->add_option_group("sampling", "where to evaluate (exactly one)");
  sampling->add_option("--times", options->times_path,
                       "file with one int64 timestamp in ns per line (surrounding spaces allowed); timestamps "
                       "must be strictly increasing and inside the spline's interval [t_min, t_max]; blank, "
                       "non-integer, unsorted or duplicate lines are errors naming FILE:LINE");
  sampling->add_option("--rate", options->rate_hz,
                       "sample at HZ from t_min: t_i = t_min + i*P with the integer period P = round(1e9/HZ) ns, "
                       "up to t_max, which is included when it lies on this grid; HZ in (0, 2e9]");
  sampling->require_option(1);
  eval->add_option("--out", options->out_path,
                   "write the CSV to FILE (replaced atomically: a failed run leaves no partial file) "
                   "instead of standard output");
  eval->footer(kColumns);
  eval->callback([options] { run_eval(*options); });
}

}  // namespace liespline::cli
