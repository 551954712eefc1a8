// liespline.FitReport: C++ FitReport's fields as read-only attributes (vectors as numpy arrays,
// unset optionals as None) plus the bias splines of the FitResult; to_dict() is report_to_json's
// object, the one serialisation of a report.

#include "fit_report.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "any_spline.hpp"
#include "arrays.hpp"
#include "spline_classes.hpp"

namespace liespline::python {

namespace {

/// FitReport with the bias splines, which C++ keeps beside the report in FitResult.
struct PythonFitReport : FitReport {
  py::object gyroscope_bias_spline, accelerometer_bias_spline;
};

template <int N>
DoubleArray array_of(const Eigen::Matrix<double, N, 1>& v) {
  DoubleArray a(std::vector<py::ssize_t>{N});
  std::copy(v.data(), v.data() + N, a.mutable_data());
  return a;
}

py::object optional_array(const std::optional<Eigen::Vector3d>& v) {
  return v ? py::object(array_of(*v)) : py::object(py::none());
}

py::object optional_spline(const std::optional<io::SplineDescription>& d) {
  return d ? wrap_spline(make_spline(*d, Origin::kFile)) : py::object(py::none());
}

std::string repr_of(const SensorResidualRms& s) {
  return "SensorResidualRms(sensor='" + s.sensor + "', unit='" + s.unit + "', count=" + std::to_string(s.count) +
         ", rms=" + py::repr(array_of(s.rms)).cast<std::string>() + ")";
}

std::string repr_of(const SolveTimes& t) {
  return py::str("SolveTimes(residual_evaluation_s={:.6g}, jacobian_evaluation_s={:.6g}, linear_solver_s={:.6g}, "
                 "other_s={:.6g})")
      .format(t.residual_evaluation_s, t.jacobian_evaluation_s, t.linear_solver_s, t.other_s)
      .cast<std::string>();
}

std::string repr_of(const PythonFitReport& r) {
  std::string sensors;
  for (const SensorResidualRms& s : r.residual_rms) sensors += (sensors.empty() ? "'" : ", '") + s.sensor + "'";
  return py::str("FitReport(converged={}, iterations={}, solves={}, final_cost={:.6g}, solve_time_s={:.3g}, "
                 "residual_rms=[{}])")
      .format(r.converged, r.iterations, r.solves, r.final_cost, r.solve_time_s, sensors)
      .cast<std::string>();
}

}  // namespace

void bind_fit_report(py::module_& m) {
  py::class_<SolveTimes>(m, "SolveTimes", "Where Ceres spent the solve time [s] (sums over all solves).")
      .def_readonly("residual_evaluation_s", &SolveTimes::residual_evaluation_s, "residuals alone")
      .def_readonly("jacobian_evaluation_s", &SolveTimes::jacobian_evaluation_s, "residuals with Jacobians")
      .def_readonly("linear_solver_s", &SolveTimes::linear_solver_s, "forming and solving the normal equations")
      .def_readonly("other_s", &SolveTimes::other_s, "the rest of Ceres' total (preprocessing, bookkeeping)")
      .def("__repr__", [](const SolveTimes& t) { return repr_of(t); });

  py::class_<SensorResidualRms>(m, "SensorResidualRms",
                                "The residuals of one sensor per axis, over `count` measurements, against its "
                                "noise model (C++ SensorResidualRms).")
      .def_readonly("sensor", &SensorResidualRms::sensor, "'position', 'rotation', 'gyroscope' or 'accelerometer'")
      .def_readonly("unit", &SensorResidualRms::unit, "'m', 'rad', 'rad/s' or 'm/s^2'")
      .def_readonly("count", &SensorResidualRms::count)
      .def_property_readonly("rms", [](const SensorResidualRms& s) { return array_of(s.rms); },
                             "(3,) float64, residual RMS [unit]")
      .def_property_readonly("sigma", [](const SensorResidualRms& s) { return array_of(s.sigma); },
                             "(3,) float64, the noise model's sigma of one measurement [unit]")
      .def_property_readonly("normalised_rms", [](const SensorResidualRms& s) { return array_of(s.normalised_rms); },
                             "(3,) float64, rms / sigma: near 1 when the data follow the noise model")
      .def_property_readonly("lag1_correlation",
                             [](const SensorResidualRms& s) { return array_of(s.lag1_correlation); },
                             "(3,) float64, of consecutive residuals: near 0 for white noise")
      .def_property_readonly("normalised_robust_scale",
                             [](const SensorResidualRms& s) { return array_of(s.normalised_robust_scale); },
                             "(3,) float64, 1.4826 * median |residual / sigma|: the bulk's normalised RMS")
      .def_readonly("outlier_fraction", &SensorResidualRms::outlier_fraction, "share beyond 5 sigma")
      .def_readonly("sigma_scale", &SensorResidualRms::sigma_scale,
                    "sigma / the given sigma: 1, or the scale estimate_noise found")
      .def("__repr__", [](const SensorResidualRms& s) { return repr_of(s); });

  py::class_<FitWarning>(m, "FitWarning", "A sensor far from its noise model, with the likely cause.")
      .def_readonly("sensor", &FitWarning::sensor)
      .def_readonly("message", &FitWarning::message)
      .def("__repr__", [](const FitWarning& w) { return "FitWarning(sensor='" + w.sensor + "', message='" + w.message + "')"; });

  py::class_<MeasurementGap>(m, "MeasurementGap", "A stretch without measurements in one list.")
      .def_readonly("list", &MeasurementGap::list, "'poses' or 'imu'")
      .def_readonly("begin_ns", &MeasurementGap::begin_ns, "the last sample before the gap")
      .def_readonly("end_ns", &MeasurementGap::end_ns, "the first sample after it")
      .def("__repr__", [](const MeasurementGap& g) {
        return "MeasurementGap(list='" + g.list + "', begin_ns=" + std::to_string(g.begin_ns) +
               ", end_ns=" + std::to_string(g.end_ns) + ")";
      });

  py::class_<SmoothnessPrior>(m, "SmoothnessPrior", "A smoothness prior (C++ SmoothnessPrior), as the fit used it.")
      .def_readonly("derivative", &SmoothnessPrior::derivative, "2 (acceleration) or 3 (jerk)")
      .def_readonly("rotation_density", &SmoothnessPrior::rotation_density, "[rad/s^n*sqrt(s)]")
      .def_readonly("position_density", &SmoothnessPrior::position_density, "[m/s^n*sqrt(s)]")
      .def_readonly("rate_hz", &SmoothnessPrior::rate_hz, "prior samples per second; 0: four per knot interval")
      .def("__repr__", [](const SmoothnessPrior& p) {
        return "SmoothnessPrior(derivative=" + std::to_string(p.derivative) + ", rotation_density=" +
               std::to_string(p.rotation_density) + ", position_density=" + std::to_string(p.position_density) + ")";
      });

  py::class_<KnotSpacingTrial>(m, "KnotSpacingTrial",
                               "One fit of the automatic knot-spacing search, on every other measurement, with "
                               "the residuals at those left out.")
      .def_readonly("dt_ns", &KnotSpacingTrial::dt_ns)
      .def_readonly("held_out", &KnotSpacingTrial::held_out, "list of SensorResidualRms at the left-out measurements")
      .def_readonly("score", &KnotSpacingTrial::score, "mean of log(held-out normalised RMS); lower is better")
      .def_readonly("chosen", &KnotSpacingTrial::chosen)
      .def("__repr__", [](const KnotSpacingTrial& t) {
        return "KnotSpacingTrial(dt_ns=" + std::to_string(t.dt_ns) + ", score=" + std::to_string(t.score) +
               ", chosen=" + (t.chosen ? "True" : "False") + ")";
      });

  py::class_<PythonFitReport>(m, "FitReport",
                              "The report of fit_trajectory: the fields of C++ FitReport (trajectory_fitter.hpp) "
                              "and the bias splines. Vectors are (3,) float64 arrays, imu_to_body a (4,) "
                              "[qx, qy, qz, qw] array; what the fit did not estimate is None.")
      .def_readonly("iterations", &FitReport::iterations, "Levenberg-Marquardt iterations (all solves)")
      .def_readonly("solves", &FitReport::solves,
                    "Ceres solves (2 or more with the time offset: held, then free; more when estimate_noise re-fitted)")
      .def_readonly("noise_rounds", &FitReport::noise_rounds, "fits made by estimate_noise (0 when it is off)")
      .def_readonly("solve_time_s", &FitReport::solve_time_s, "Ceres total time [s]")
      .def_property_readonly("solve_times", [](const PythonFitReport& r) { return r.solve_times; },
                             "SolveTimes: solve_time_s broken down")
      .def_readonly("initial_cost", &FitReport::initial_cost, "1/2 |r|^2 at the start")
      .def_readonly("final_cost", &FitReport::final_cost, "1/2 |r|^2 at the end")
      .def_readonly("termination", &FitReport::termination, "Ceres' termination message")
      .def_readonly("converged", &FitReport::converged)
      .def_property_readonly("residual_rms", [](const PythonFitReport& r) { return r.residual_rms; },
                             "list of SensorResidualRms, one per sensor used")
      .def_property_readonly("warnings", [](const PythonFitReport& r) { return r.warnings; },
                             "list of FitWarning: sensors far from their noise model (empty when all fit)")
      .def_property_readonly("gaps", [](const PythonFitReport& r) { return r.gaps; },
                             "list of MeasurementGap: steps longer than 5 median sampling periods")
      .def_property_readonly("gyroscope_bias", [](const PythonFitReport& r) { return optional_array(r.gyroscope_bias); },
                             "[rad/s], IMU frame (the bias spline's time average); None without the gyroscope")
      .def_property_readonly("accelerometer_bias",
                             [](const PythonFitReport& r) { return optional_array(r.accelerometer_bias); },
                             "[m/s^2], IMU frame; None without the accelerometer")
      .def_property_readonly("gravity", [](const PythonFitReport& r) { return optional_array(r.gravity); },
                             "world gravity g [m/s^2]; None without the accelerometer")
      .def_property_readonly("knot_spacing_trials", [](const PythonFitReport& r) { return r.knot_spacing_trials; },
                             "list of KnotSpacingTrial, coarsest first (empty with a given knot_spacing_ns)")
      .def_readonly("knot_spacing_choice", &FitReport::knot_spacing_choice, "why dt_ns was chosen, in words")
      .def_readonly("bridging_prior", &FitReport::bridging_prior, "SmoothnessPrior added by bridge_gaps, or None")
      .def_readonly("imu_time_offset_s", &FitReport::imu_time_offset_s, "tau [s]; None without the IMU")
      .def_readonly("imu_time_offset_sigma_s", &FitReport::imu_time_offset_sigma_s,
                    "posterior sigma of tau [s]; None unless the time offset was estimated")
      .def_readonly("final_cost_without_time_offset", &FitReport::final_cost_without_time_offset,
                    "with the time offset estimated: the final cost with it held at its start value")
      .def_property_readonly(
          "imu_to_body",
          [](const PythonFitReport& r) {
            return r.imu_to_body ? py::object(array_of(r.imu_to_body->parameters())) : py::object(py::none());
          },
          "R_BI as [qx, qy, qz, qw]; None without the IMU")
      .def_readonly("dropped_poses", &FitReport::dropped_poses, "outside the interval (out_of_range='drop')")
      .def_readonly("dropped_imu", &FitReport::dropped_imu)
      .def_readonly("duplicate_poses", &FitReport::duplicate_poses, "skipped by duplicates='keep-first'")
      .def_readonly("duplicate_imu", &FitReport::duplicate_imu)
      .def_readonly("t_min_ns", &FitReport::t_min_ns)
      .def_readonly("t_max_ns", &FitReport::t_max_ns)
      .def_readonly("dt_ns", &FitReport::dt_ns)
      .def_readonly("order", &FitReport::order)
      .def_readonly("num_control_points", &FitReport::num_control_points)
      .def_readonly("num_residual_blocks", &FitReport::num_residual_blocks)
      .def_readonly("num_parameters", &FitReport::num_parameters, "tangent-space unknowns")
      .def_readonly("gyroscope_bias_spline", &PythonFitReport::gyroscope_bias_spline,
                    "RnSpline (dim 3, order 2) with bias_model='random-walk-spline', else None")
      .def_readonly("accelerometer_bias_spline", &PythonFitReport::accelerometer_bias_spline)
      .def(
          "to_dict",
          [](const PythonFitReport& r) {
            return py::module_::import("json").attr("loads")(report_to_json(r));
          },
          "The report as plain data (lists, floats, None): the object of C++ report_to_json, as in the CLI's "
          "--report-json under 'fit'. The bias splines are not in it (spline.to_json() writes them).")
      .def("__repr__", [](const PythonFitReport& r) { return repr_of(r); });
}

py::object wrap_fit_report(const FitResult& result) {
  PythonFitReport report{result.report, optional_spline(result.gyroscope_bias_spline),
                         optional_spline(result.accelerometer_bias_spline)};
  return py::cast(std::move(report));
}

}  // namespace liespline::python
