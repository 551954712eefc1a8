// The fit report as text and as JSON: the one place that spells a FitReport out, for the CLI's
// text output, its --report-json, demo --json and the tests.

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "liespline/optimisation/trajectory_fitter.hpp"
#include "fixed_format.hpp"

namespace liespline {
namespace {

using fitting::fixed;

const char* axis_name(int a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

}  // namespace

std::vector<FitWarning> noise_model_warnings(const std::vector<SensorResidualRms>& residuals) {
  std::vector<FitWarning> warnings;
  for (const SensorResidualRms& s : residuals) {
    if (s.count == 0) continue;
    if (s.sigma_scale != 1.0) {
      // The level was estimated: what remains worth a warning is a given σ that was far off, and
      // a systematic error, which no noise level describes.
      if (s.sigma_scale <= kNoiseModelFactor && s.sigma_scale >= 1.0 / kNoiseModelFactor) continue;
      int axis = 0;
      s.lag1_correlation.maxCoeff(&axis);
      std::string message = s.sensor + ": noise estimated at " + fixed(s.sigma_scale, 2) + "× the given σ (σ = " +
                            fixed(s.sigma[0], 6) + " " + s.unit + "), far from the given noise model";
      if (s.lag1_correlation[axis] > 0.5) {
        message += "; the residuals are correlated in time (lag-1 correlation " + fixed(s.lag1_correlation[axis], 2) +
                   " on " + axis_name(axis) + "), so part of them is a systematic error that no noise level "
                   "describes: knots too coarse (a smaller knot spacing), a time offset between the sensors "
                   "(estimate it), or an unmodelled bias";
      }
      warnings.push_back({s.sensor, message});
      continue;
    }
    int worst = 0;
    s.normalised_rms.maxCoeff(&worst);
    int best = 0;
    s.normalised_rms.minCoeff(&best);
    const std::string level = [&](int a) {
      return "residual RMS " + fixed(s.normalised_rms[a], 2) + "σ on " + axis_name(a) + " (σ = " +
             fixed(s.sigma[a], 6) + " " + s.unit + ")";
    }(s.normalised_rms[worst] > kNoiseModelFactor ? worst : best);
    std::string cause;
    if (s.normalised_rms[worst] > kNoiseModelFactor) {
      if (s.lag1_correlation[worst] > 0.5) {
        cause = "the residuals are correlated in time (lag-1 correlation " + fixed(s.lag1_correlation[worst], 2) +
                "), a systematic error: the spline cannot follow the motion (knots too coarse: a smaller knot "
                "spacing), a time offset between the sensors (estimate it), or an unmodelled bias";
      } else if (s.normalised_robust_scale[worst] < kNoiseModelFactor && s.outlier_fraction > 0.01) {
        cause = "the bulk of the residuals is at " + fixed(s.normalised_robust_scale[worst], 2) + "σ (median-based), but " +
                fixed(100.0 * s.outlier_fraction, 1) + "% of the measurements lie beyond " + fixed(kOutlierSigmas, 0) +
                "σ: outliers (a robust loss, Huber or Cauchy, limits their weight)";
      } else {
        cause = "the residuals are larger than the stated noise throughout, neither a systematic error nor a "
                "few outliers: σ is too small for these data (a larger σ for this sensor, or estimate the noise)";
      }
    } else if (s.normalised_rms[best] < 1.0 / kNoiseModelFactor) {
      cause = "σ is too large for these data, and this sensor gets less weight than its data deserve (a "
              "smaller σ, or estimate the noise)";
    } else {
      continue;
    }
    warnings.push_back({s.sensor, s.sensor + ": " + level + ", far from its noise model: " + cause});
  }
  return warnings;
}

std::string format_report(const FitReport& r) {
  std::ostringstream out;
  out.precision(6);
  out << "spline: order " << r.order << ", " << r.num_control_points << " control points, dt " << r.dt_ns
      << " ns, interval [" << r.t_min_ns << ", " << r.t_max_ns << "] ns\n";
  if (!r.knot_spacing_choice.empty()) {
    out << "knot spacing: " << r.knot_spacing_choice << "\n";
    for (const KnotSpacingTrial& trial : r.knot_spacing_trials) {
      out << "  trial dt " << 1e-9 * static_cast<double>(trial.dt_ns) << " s" << (trial.chosen ? " (chosen)" : "")
          << ": held-out rms";
      for (const SensorResidualRms& s : trial.held_out) {
        out << " " << s.sensor << " " << s.rms.norm() / std::sqrt(3.0) << " " << s.unit;
      }
      out << "\n";
    }
  }
  if (r.bridging_prior) {
    out << "gaps bridged: acceleration prior, densities rotation " << r.bridging_prior->rotation_density
        << " rad/s^2*sqrt(s), position " << r.bridging_prior->position_density << " m/s^2*sqrt(s)\n";
  }
  out << "solver: " << r.iterations << " iterations in " << r.solves << " solve(s), " << r.solve_time_s << " s, "
      << (r.converged ? "converged" : "not converged") << " (" << r.termination << ")\n";
  if (r.noise_rounds > 0) out << "noise: estimated from the residuals in " << r.noise_rounds << " fits\n";
  const SolveTimes& t = r.solve_times;
  out << "solve time [s]: residual evaluation " << t.residual_evaluation_s << ", Jacobian evaluation "
      << t.jacobian_evaluation_s << ", linear solver " << t.linear_solver_s << ", other " << t.other_s << "\n";
  out << "cost: initial " << r.initial_cost << ", final " << r.final_cost << " (" << r.num_residual_blocks
      << " residual blocks, " << r.num_parameters << " parameters)\n";
  for (const SensorResidualRms& s : r.residual_rms) {
    out << "rms " << s.sensor << " [" << s.unit << "]: " << s.rms.x() << " " << s.rms.y() << " " << s.rms.z()
        << " (" << s.count << " measurements)\n";
    if (s.count == 0) continue;
    out << "  " << s.sensor << " vs noise (sigma " << s.sigma.x() << " " << s.unit;
    if (s.sigma_scale != 1.0) out << ", estimated: " << s.sigma_scale << " x the given";
    out << "): rms/sigma "
        << s.normalised_rms.x() << " " << s.normalised_rms.y() << " " << s.normalised_rms.z()
        << ", lag-1 correlation " << s.lag1_correlation.x() << " " << s.lag1_correlation.y() << " "
        << s.lag1_correlation.z() << ", robust scale " << s.normalised_robust_scale.x() << " "
        << s.normalised_robust_scale.y() << " " << s.normalised_robust_scale.z() << ", beyond " << kOutlierSigmas
        << " sigma " << 100.0 * s.outlier_fraction << "%\n";
  }
  for (const FitWarning& w : r.warnings) out << "warning: " << w.message << "\n";
  for (const MeasurementGap& g : r.gaps) {
    out << "gap in " << g.list << ": " << g.begin_ns << " to " << g.end_ns << " ns ("
        << 1e-9 * static_cast<double>(g.end_ns - g.begin_ns) << " s)\n";
  }
  const auto vec = [&](const char* name, const std::optional<Eigen::Vector3d>& v, const char* unit) {
    if (v) out << name << " [" << unit << "]: " << v->x() << " " << v->y() << " " << v->z() << "\n";
  };
  vec("gyroscope bias", r.gyroscope_bias, "rad/s");
  vec("accelerometer bias", r.accelerometer_bias, "m/s^2");
  vec("gravity", r.gravity, "m/s^2");
  if (r.imu_time_offset_s) {
    out << "imu time offset [s]: " << *r.imu_time_offset_s;
    if (r.imu_time_offset_sigma_s) out << " +- " << *r.imu_time_offset_sigma_s << " (1 sigma)";
    if (r.final_cost_without_time_offset) out << "; final cost without it " << *r.final_cost_without_time_offset;
    out << "\n";
  }
  if (r.imu_to_body) {
    const Eigen::Vector4d q = r.imu_to_body->parameters();
    out << "imu to body [qx qy qz qw]: " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  }
  out << "dropped: " << r.dropped_poses << " poses, " << r.dropped_imu << " imu outside the interval; "
      << r.duplicate_poses << " poses, " << r.duplicate_imu << " imu duplicate time stamps\n";
  return out.str();
}

std::string report_to_json(const FitReport& r) {
  // Ordered: the keys keep FitReport's order, which reads like the text report.
  using json = nlohmann::ordered_json;
  const auto vec = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
  const auto optional_vec = [&](const std::optional<Eigen::Vector3d>& v) { return v ? vec(*v) : json(nullptr); };
  const auto residuals = [&](const std::vector<SensorResidualRms>& list) {
    json out = json::array();
    for (const SensorResidualRms& s : list) {
      out.push_back({{"sensor", s.sensor}, {"unit", s.unit}, {"count", s.count}, {"rms", vec(s.rms)},
                     {"sigma", vec(s.sigma)}, {"normalised_rms", vec(s.normalised_rms)},
                     {"lag1_correlation", vec(s.lag1_correlation)},
                     {"normalised_robust_scale", vec(s.normalised_robust_scale)},
                     {"outlier_fraction", s.outlier_fraction}, {"sigma_scale", s.sigma_scale}});
    }
    return out;
  };
  json trials = json::array();
  for (const KnotSpacingTrial& t : r.knot_spacing_trials) {
    trials.push_back({{"dt_ns", t.dt_ns}, {"held_out", residuals(t.held_out)}, {"score", t.score}, {"chosen", t.chosen}});
  }
  json bridging = nullptr;
  if (r.bridging_prior) {
    bridging = {{"derivative", r.bridging_prior->derivative}, {"rotation_density", r.bridging_prior->rotation_density},
                {"position_density", r.bridging_prior->position_density}};
  }
  const auto optional_number = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json gaps = json::array();
  for (const MeasurementGap& g : r.gaps) gaps.push_back({{"list", g.list}, {"begin_ns", g.begin_ns}, {"end_ns", g.end_ns}});
  json warnings = json::array();
  for (const FitWarning& w : r.warnings) warnings.push_back({{"sensor", w.sensor}, {"message", w.message}});
  json imu_to_body = nullptr;
  if (r.imu_to_body) {
    const Eigen::Vector4d q = r.imu_to_body->parameters();
    imu_to_body = json::array({q[0], q[1], q[2], q[3]});
  }
  const SolveTimes& t = r.solve_times;
  const json j = {
      {"iterations", r.iterations}, {"solves", r.solves}, {"noise_rounds", r.noise_rounds},
      {"solve_time_s", r.solve_time_s},
      {"solve_times",
       {{"residual_evaluation_s", t.residual_evaluation_s}, {"jacobian_evaluation_s", t.jacobian_evaluation_s},
        {"linear_solver_s", t.linear_solver_s}, {"other_s", t.other_s}}},
      {"initial_cost", r.initial_cost}, {"final_cost", r.final_cost},
      {"termination", r.termination}, {"converged", r.converged},
      {"residual_rms", residuals(r.residual_rms)}, {"warnings", warnings}, {"gaps", gaps},
      {"knot_spacing_trials", trials}, {"knot_spacing_choice", r.knot_spacing_choice}, {"bridging_prior", bridging},
      {"gyroscope_bias", optional_vec(r.gyroscope_bias)}, {"accelerometer_bias", optional_vec(r.accelerometer_bias)},
      {"gravity", optional_vec(r.gravity)},
      {"imu_time_offset_s", optional_number(r.imu_time_offset_s)},
      {"imu_time_offset_sigma_s", optional_number(r.imu_time_offset_sigma_s)},
      {"final_cost_without_time_offset", optional_number(r.final_cost_without_time_offset)},
      {"imu_to_body", imu_to_body},
      {"dropped_poses", r.dropped_poses}, {"dropped_imu", r.dropped_imu},
      {"duplicate_poses", r.duplicate_poses}, {"duplicate_imu", r.duplicate_imu},
      {"t_min_ns", r.t_min_ns}, {"t_max_ns", r.t_max_ns}, {"dt_ns", r.dt_ns}, {"order", r.order},
      {"num_control_points", r.num_control_points}, {"num_residual_blocks", r.num_residual_blocks},
      {"num_parameters", r.num_parameters}};
  return j.dump(2);
}

}  // namespace liespline
