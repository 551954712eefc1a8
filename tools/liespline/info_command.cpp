// `liespline info`: a summary of a spline file — group, order, knots, interval and the largest
// speeds and accelerations found by dense sampling.

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "liespline/io/text_parsing.hpp"
#include "loaded_spline.hpp"
#include "number_checks.hpp"
#include "subcommands.hpp"

namespace liespline::cli {
namespace {

struct InfoOptions {
  std::string spline_path;
  bool json = false;
  int samples_per_knot = 32;
};

/// The largest norm of one quantity over the samples, and where it occurs.
struct Peak {
  std::string name, unit;
  double value = -1.0;  // below any norm: the first sample always sets it
  TimeNs t_ns = 0;
  const MeasurementGap* in_gap = nullptr;  // the measurement gap t_ns lies in, if any
  void update(double norm, TimeNs t) {
    if (norm > value) {
      value = norm;
      t_ns = t;
    }
  }
};

struct SplineInfo {
  std::string group;
  int dim = 0, order = 0;
  TimeNs t0_ns = 0, dt_ns = 0, t_min_ns = 0, t_max_ns = 0;
  std::size_t control_points = 0, segments = 0;
  std::size_t evaluations = 0;
  std::vector<Peak> peaks;
  std::vector<MeasurementGap> gaps;  ///< of the data the spline was fitted to (spline file)
  TimeNs gaps_total_ns = 0, longest_gap_ns = 0;
};

// Where the spline was fitted across gaps, its maxima there come from the bridging prior.
void note_gaps(SplineInfo& info) {
  for (const MeasurementGap& gap : info.gaps) {
    info.gaps_total_ns += gap.end_ns - gap.begin_ns;
    info.longest_gap_ns = std::max(info.longest_gap_ns, gap.end_ns - gap.begin_ns);
    for (Peak& peak : info.peaks) {
      if (!peak.in_gap && inside(gap, peak.t_ns)) peak.in_gap = &gap;
    }
  }
}

// Samples t = t_i + j·Δt/S for every segment i and j = 0 … S − 1 (integer ns, rounded down), and
// t_max: S·segments + 1 evaluations.
template <class Visit>
std::size_t for_each_sample_time(const SplineShape& shape, int per_knot, Visit&& visit) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < shape.num_segments; ++i) {
    for (int j = 0; j < per_knot; ++j) {
      // floor(j·Δt/S) without overflow: j·(Δt mod S) < S².
      const TimeNs dt = shape.dt_ns, s = per_knot, jj = j;
      visit(shape.t0_ns + static_cast<TimeNs>(i) * dt + jj * (dt / s) + jj * (dt % s) / s);
      ++count;
    }
  }
  visit(shape.t_max_ns);
  return count + 1;
}

SplineInfo summarise(const LoadedSpline& spline, std::vector<MeasurementGap> gaps, int per_knot) {
  const SplineShape& shape = spline.shape();
  SplineInfo info;
  info.gaps = std::move(gaps);
  info.group = std::string(io::group_name(shape.group));
  info.dim = shape.dim;
  info.order = shape.order;
  info.t0_ns = shape.t0_ns;
  info.dt_ns = shape.dt_ns;
  info.t_min_ns = shape.t_min_ns;
  info.t_max_ns = shape.t_max_ns;
  info.control_points = shape.num_control_points;
  info.segments = shape.num_segments;
  const bool pose = shape.is_pose_spline;
  if (pose || shape.is_rotation_spline) {
    std::vector<Peak> peaks = {{"max angular speed |w|", "rad/s"}, {"max angular acceleration |dw/dt|", "rad/s^2"}};
    if (pose) {
      peaks.push_back({"max linear speed |dp/dt|", "m/s"});
      peaks.push_back({"max linear acceleration |d2p/dt2|", "m/s^2"});
    }
    info.evaluations = for_each_sample_time(shape, per_knot, [&](TimeNs t) {
      const PoseKinematics<double> k = spline.kinematics(t);
      peaks[0].update(k.body_angular_velocity.norm(), t);
      peaks[1].update(k.body_angular_acceleration.norm(), t);
      if (pose) {
        peaks[2].update(k.world_linear_velocity.norm(), t);
        peaks[3].update(k.world_linear_acceleration.norm(), t);
      }
    });
    info.peaks = std::move(peaks);
  } else {
    std::vector<Peak> peaks = {{"max speed |dx/dt|", "units/s"}, {"max acceleration |d2x/dt2|", "units/s^2"}};
    info.evaluations = for_each_sample_time(shape, per_knot, [&](TimeNs t) {
      const VectorRateNorms norms = spline.rate_norms(t);
      peaks[0].update(norms.speed, t);
      peaks[1].update(norms.acceleration, t);
    });
    info.peaks = std::move(peaks);
  }
  note_gaps(info);
  return info;
}

std::string seconds(TimeNs t_ns) { return io::format_time(t_ns, io::TimeUnit::kSeconds); }

std::string number(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

std::string as_text(const SplineInfo& info, const std::string& path, int per_knot) {
  std::ostringstream out;
  out << "file            " << path << "\n"
      << "group           " << info.group << (info.group == "Rn" ? " (dim " + std::to_string(info.dim) + ")" : "")
      << "\n"
      << "order           " << info.order << " (degree " << info.order - 1 << ")\n"
      << "knot spacing    " << info.dt_ns << " ns = " << number(ns_to_seconds(info.dt_ns)) << " s\n"
      << "knots           " << info.segments + 1 << " in the valid interval (t_i = t0 + i*dt, i = 0.."
      << info.segments << ")\n"
      << "control points  " << info.control_points << " (" << info.segments << " segments)\n"
      << "interval        [" << info.t_min_ns << ", " << info.t_max_ns << "] ns = [" << seconds(info.t_min_ns)
      << ", " << seconds(info.t_max_ns) << "] s\n"
      << "duration        " << info.t_max_ns - info.t_min_ns << " ns = "
      << seconds(info.t_max_ns - info.t_min_ns) << " s\n";
  for (const Peak& peak : info.peaks) {
    std::string label = peak.name;
    label.resize(std::max<std::size_t>(label.size(), 34), ' ');
    out << label << " " << number(peak.value) << " " << peak.unit << " at t = " << peak.t_ns << " ns"
        << (peak.in_gap ? " (inside a gap in the " + peak.in_gap->list + ": bridged, not measured)" : "") << "\n";
  }
  out << "(maxima sampled at " << per_knot << " points per knot interval, t_i + j*dt/" << per_knot
      << ", and at t_max: " << info.evaluations << " evaluations; angular quantities in the body frame, "
      << "linear ones world-frame derivatives of the position, gravity not included)\n";
  if (!info.gaps.empty()) {
    out << "measurement gaps  " << info.gaps.size() << ", " << seconds(info.gaps_total_ns) << " s in all, the longest "
        << seconds(info.longest_gap_ns) << " s (the fitted data had none there; the spline is bridged by its prior)\n";
  }
  return out.str();
}

std::string as_json(const SplineInfo& info, const std::string& path, int per_knot) {
  nlohmann::ordered_json j;
  j["file"] = path;
  j["group"] = info.group;
  if (info.group == "Rn") j["dim"] = info.dim;
  j["order"] = info.order;
  j["t0_ns"] = info.t0_ns;
  j["dt_ns"] = info.dt_ns;
  j["dt_s"] = ns_to_seconds(info.dt_ns);
  j["t_min_ns"] = info.t_min_ns;
  j["t_max_ns"] = info.t_max_ns;
  j["duration_s"] = ns_to_seconds(info.t_max_ns - info.t_min_ns);
  j["num_control_points"] = info.control_points;
  j["num_segments"] = info.segments;
  j["num_knots"] = info.segments + 1;
  nlohmann::ordered_json peaks = nlohmann::ordered_json::object();
  static const char* const kKeys[4] = {"max_angular_speed", "max_angular_acceleration", "max_linear_speed",
                                       "max_linear_acceleration"};
  static const char* const kRnKeys[2] = {"max_speed", "max_acceleration"};
  for (std::size_t i = 0; i < info.peaks.size(); ++i) {
    const char* key = info.group == "Rn" ? kRnKeys[i] : kKeys[i];
    peaks[key] = {{"value", info.peaks[i].value}, {"unit", info.peaks[i].unit}, {"t_ns", info.peaks[i].t_ns},
                  {"inside_gap", info.peaks[i].in_gap != nullptr}};
  }
  j["maxima"] = peaks;
  j["samples_per_knot"] = per_knot;
  j["evaluations"] = info.evaluations;
  j["measurement_gaps"] = {{"count", info.gaps.size()},
                           {"total_s", ns_to_seconds(info.gaps_total_ns)},
                           {"longest_s", ns_to_seconds(info.longest_gap_ns)}};
  return j.dump(2) + "\n";
}

void run_info(const InfoOptions& options) {
  const io::SplineDescription description = io::read_spline_description(options.spline_path);
  const SplineInfo info = summarise(*load_spline(description), description.measurement_gaps, options.samples_per_knot);
  std::cout << (options.json ? as_json(info, options.spline_path, options.samples_per_knot)
                             : as_text(info, options.spline_path, options.samples_per_knot));
  std::cout.flush();
  if (!std::cout) throw io::FileError("writing to standard output failed; the output is incomplete");
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* info = app.add_subcommand(
      "info", "Summarise a spline file: group, order, knots, interval, largest speeds and accelerations");
  info->add_option("SPLINE", options->spline_path, "spline file (liespline-spline/1 JSON)")->required();
  info->add_flag("--json", options->json, "print a JSON object instead of text");
  info->add_option("--samples-per-knot", options->samples_per_knot,
                   "the maxima are searched at S points per knot interval, t_i + j*dt/S (j = 0..S-1, integer ns), "
                   "and at t_max")
      ->check(integer_in(1, 10000))
      ->capture_default_str();
  info->footer(
      "Maxima: |w| body angular speed [rad/s], |dw/dt| angular acceleration [rad/s^2]; for SE3 and R3xSO3 also "
      "|dp/dt| linear speed [m/s] and |d2p/dt2| linear acceleration [m/s^2] (world frame, gravity not "
      "included); for Rn |dx/dt| and |d2x/dt2| of the vector. Dense sampling finds the maxima to within the "
      "change of the quantity over dt/S.");
  info->callback([options] { run_info(*options); });
}

}  // namespace liespline::cli
