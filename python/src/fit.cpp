// liespline.fit_trajectory: the fitter of liespline::fit (trajectory_fitter.hpp) with measurements
// as numpy arrays and options as keywords (nested structs as dicts with the C++ field names, choices
// as the names of fit_choice_names.hpp), returning the fitted spline object and a FitReport.

#include "fit.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "fit_report.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "spline_classes.hpp"

namespace liespline::python {

namespace {

/// A choice given as one of its table's names (a str; anything else is a TypeError).
template <class Enum>
Enum as_choice(py::handle obj, const std::string& name) {
  if (!py::isinstance<py::str>(obj)) {
    throw py::type_error(name + " must be a str, one of: " + choice_names_text<Enum>());
  }
  return from_name<Enum>(obj.cast<std::string>(), name);
}

double as_double(py::handle obj, const std::string& name) {
  if (PyBool_Check(obj.ptr()) || !PyNumber_Check(obj.ptr())) throw py::type_error(name + " must be a number");
  return obj.cast<double>();
}

bool as_bool(py::handle obj, const std::string& name) {
  if (!PyBool_Check(obj.ptr()) && !py::isinstance(obj, py::module_::import("numpy").attr("bool_"))) {
    throw py::type_error(name + " must be a bool");
  }
  return obj.cast<bool>();
}

SO3d as_rotation(py::handle obj, const std::string& name) {
  const DoubleArray q = as_matrix(py::module_::import("numpy").attr("reshape")(obj, py::make_tuple(1, -1)), name, 4,
                                  "[qx, qy, qz, qw]");
  try {
    return SO3d::from_parameters(Eigen::Vector4d(q.data()[0], q.data()[1], q.data()[2], q.data()[3]));
  } catch (const InvalidControlPoint& e) {
    throw InvalidArgument(name + ": " + e.what());
  }
}

/// The entries of a dict option, each converted once; unknown keys are an error naming the valid ones.
class DictOption {
 public:
  DictOption(py::handle obj, std::string name) : name_(std::move(name)) {
    if (!py::isinstance<py::dict>(obj)) throw py::type_error(name_ + " must be a dict");
    dict_ = py::reinterpret_borrow<py::dict>(obj);
  }
  /// Calls set(value, "name['key']") if the key is present.
  template <class Set>
  void get(const char* key, const Set& set) {
    keys_.push_back(key);
    if (dict_.contains(key)) set(dict_[key], name_ + "['" + key + "']");
  }
  void reject_unknown_keys() const {
    for (const auto& [key, value] : dict_) {
      const std::string k = py::str(key);
      if (std::find(keys_.begin(), keys_.end(), k) == keys_.end()) {
        std::string valid;
        for (const std::string& v : keys_) valid += (valid.empty() ? "" : ", ") + v;
        throw InvalidArgument("unknown key '" + k + "' in " + name_ + "; valid: " + valid);
      }
    }
  }

 private:
  py::dict dict_;
  std::string name_;
  std::vector<std::string> keys_;
};

io::ImuNoise parse_noise(py::handle obj, const std::string& name) {
  io::ImuNoise noise;
  DictOption d(obj, name);
  d.get("gyroscope_noise_density", [&](py::handle v, const std::string& n) { noise.gyroscope_noise_density = as_double(v, n); });
  d.get("gyroscope_random_walk", [&](py::handle v, const std::string& n) { noise.gyroscope_random_walk = as_double(v, n); });
  d.get("accelerometer_noise_density",
        [&](py::handle v, const std::string& n) { noise.accelerometer_noise_density = as_double(v, n); });
  d.get("accelerometer_random_walk",
        [&](py::handle v, const std::string& n) { noise.accelerometer_random_walk = as_double(v, n); });
  d.get("rate_hz", [&](py::handle v, const std::string& n) { noise.rate_hz = as_double(v, n); });
  d.get("T_BS", [](py::handle, const std::string&) {});  // read_imu_noise's extrinsics; the fitter ignores them
  d.reject_unknown_keys();
  return noise;
}

ImuFitOptions parse_imu_options(py::handle obj) {
  ImuFitOptions o;
  DictOption d(obj, "imu_options");
  const auto flag = [&](const char* key, bool& out) {
    d.get(key, [&](py::handle v, const std::string& n) { out = as_bool(v, n); });
  };
  const auto number = [&](const char* key, double& out) {
    d.get(key, [&](py::handle v, const std::string& n) { out = as_double(v, n); });
  };
  const auto optional_vector = [&](const char* key, std::optional<Eigen::Vector3d>& out) {
    d.get(key, [&](py::handle v, const std::string& n) {
      out = v.is_none() ? std::nullopt : std::optional<Eigen::Vector3d>(as_vector3(v, n));
    });
  };
  d.get("noise", [&](py::handle v, const std::string& n) { o.noise = parse_noise(v, n); });
  d.get("imu_to_body", [&](py::handle v, const std::string& n) { o.imu_to_body = as_rotation(v, n); });
  flag("use_gyroscope", o.use_gyroscope);
  flag("use_accelerometer", o.use_accelerometer);
  flag("estimate_gyroscope_bias", o.estimate_gyroscope_bias);
  flag("estimate_accelerometer_bias", o.estimate_accelerometer_bias);
  d.get("bias_model", [&](py::handle v, const std::string& n) { o.bias_model = as_choice<BiasModel>(v, n); });
  d.get("bias_knot_spacing_ns", [&](py::handle v, const std::string& n) { o.bias_knot_spacing_ns = as_int64(v, n); });
  optional_vector("initial_gyroscope_bias", o.initial_gyroscope_bias);
  optional_vector("initial_accelerometer_bias", o.initial_accelerometer_bias);
  d.get("gravity", [&](py::handle v, const std::string& n) { o.gravity = as_vector3(v, n); });
  flag("estimate_gravity", o.estimate_gravity);
  flag("estimate_imu_rotation", o.estimate_imu_rotation);
  flag("estimate_time_offset", o.estimate_time_offset);
  number("initial_time_offset_s", o.initial_time_offset_s);
  number("max_time_offset_s", o.max_time_offset_s);
  d.reject_unknown_keys();
  return o;
}

SmoothnessPrior parse_smoothness(py::handle obj) {
  SmoothnessPrior prior;
  DictOption d(obj, "smoothness");
  d.get("derivative", [&](py::handle v, const std::string& n) { prior.derivative = static_cast<int>(as_int64(v, n)); });
  d.get("rotation_density", [&](py::handle v, const std::string& n) { prior.rotation_density = as_double(v, n); });
  d.get("position_density", [&](py::handle v, const std::string& n) { prior.position_density = as_double(v, n); });
  d.get("rate_hz", [&](py::handle v, const std::string& n) { prior.rate_hz = as_double(v, n); });
  d.reject_unknown_keys();
  return prior;
}

/// A measurement dict's entry: required, or absent (std::nullopt) when optional.
std::optional<py::object> entry(py::handle measurements, const char* list, const char* key, bool required) {
  if (!py::isinstance<py::dict>(measurements)) {
    throw py::type_error(std::string(list) + " must be a dict of arrays (e.g. from liespline.read_*)");
  }
  const py::dict d = py::reinterpret_borrow<py::dict>(measurements);
  if (d.contains(key)) return py::reinterpret_borrow<py::object>(d[key]);
  if (required) throw InvalidArgument(std::string(list) + "['" + key + "'] is missing");
  return std::nullopt;
}

/// Rows of a (M, 3) array, or zeros when absent.
std::vector<Eigen::Vector3d> vectors(const std::optional<py::object>& obj, const std::string& name, std::size_t count) {
  std::vector<Eigen::Vector3d> out(count, Eigen::Vector3d::Zero());
  if (!obj) return out;
  const DoubleArray a = as_matrix(*obj, name, 3, "[x, y, z]");
  if (static_cast<std::size_t>(a.shape(0)) != count) {
    throw InvalidArgument(name + " has " + std::to_string(a.shape(0)) + " rows but t_ns has " + std::to_string(count));
  }
  for (std::size_t i = 0; i < count; ++i) out[i] = Eigen::Vector3d(a.data() + 3 * i);
  return out;
}

std::vector<PoseSample> parse_poses(py::handle poses) {
  const TimeArray t = as_times_ns(*entry(poses, "poses", "t_ns", true), "poses['t_ns']");
  const auto count = static_cast<std::size_t>(t.size());
  const DoubleArray q = as_matrix(*entry(poses, "poses", "quaternion", true), "poses['quaternion']", 4,
                                  "[qx, qy, qz, qw]");
  if (static_cast<std::size_t>(q.shape(0)) != count) {
    throw InvalidArgument("poses['quaternion'] has " + std::to_string(q.shape(0)) + " rows but t_ns has " +
                          std::to_string(count));
  }
  const std::vector<Eigen::Vector3d> p = vectors(entry(poses, "poses", "position", false), "poses['position']", count);
  std::vector<PoseSample> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    try {
      out[i].rotation = SO3d::from_parameters(Eigen::Vector4d(q.data() + 4 * i));
    } catch (const InvalidControlPoint& e) {
      throw InvalidArgument("poses['quaternion'][" + std::to_string(i) + "]: " + e.what());
    }
    out[i].t_ns = t.data()[i];
    out[i].position = p[i];
  }
  return out;
}

std::vector<ImuSample> parse_imu(py::handle imu) {
  const TimeArray t = as_times_ns(*entry(imu, "imu", "t_ns", true), "imu['t_ns']");
  const auto count = static_cast<std::size_t>(t.size());
  const std::vector<Eigen::Vector3d> gyro = vectors(entry(imu, "imu", "gyro", true), "imu['gyro']", count);
  const std::vector<Eigen::Vector3d> accel = vectors(entry(imu, "imu", "accel", false), "imu['accel']", count);
  std::vector<ImuSample> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = {t.data()[i], gyro[i], accel[i]};
  return out;
}

/// "'split', 'se3' or 'so3'": a table's names for the docstring.
template <class Enum>
std::string quoted_names() {
  const auto& values = ChoiceNames<Enum>::values;
  std::string text;
  for (std::size_t i = 0; i < values.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + ("'" + std::string(values[i].name) + "'");
  }
  return text;
}

std::string order_range(int lo, int hi) { return std::to_string(lo) + ".." + std::to_string(hi); }

// The docstring names the compiled order ranges (fit_orders.hpp, generated from the CMake list)
// and the choices' names from their tables.
std::string fit_doc() {
  return R"(fit_trajectory(poses=None, imu=None, *, model='split', order=4, ...) -> (Spline, FitReport)

Fits a uniform B-spline trajectory to pose and IMU measurements with Ceres (the C++ fitter of
liespline::fit, trajectory_fitter.hpp; the GIL is released while it runs).

poses: {'t_ns': (M,) int64, 'quaternion': (M, 4) [qx, qy, qz, qw] body -> world,
        'position': (M, 3) body origin in the world (may be omitted for model='so3')}
imu:   {'t_ns': (M,) int64, 'gyro': (M, 3) rad/s, 'accel': (M, 3) m/s^2 (may be omitted when the
        accelerometer is not used)}, raw IMU-frame readings.
Each list strictly increasing in time. read_tum_trajectory, read_euroc_ground_truth and
read_euroc_imu return exactly these dicts (extra keys are ignored).

Options (defaults from the C++ FitOptions). A choice is a str, one of its names in
liespline.FIT_CHOICES (the CLI's names too):
  model            )" + quoted_names<TrajectoryModel>() + R"(: R^3 x SO(3), joint SE(3), orientation only
  order            spline order K: )" + order_range(kMinFitOrder, kMaxFitOrder) + R"( analytic, )" +
         order_range(kMinAutodiffFitOrder, kMaxAutodiffFitOrder) + R"( with jacobians='autodiff'
  knot_spacing_ns  None (default): chosen from the data by held-out residuals (report.knot_spacing_choice);
                   or the largest knot spacing in int ns (shortened so whole segments span the data)
  bridge_gaps      where a gap leaves knots without measurements, add a weak acceleration prior
                   with densities from the data (report.bridging_prior); False: such gaps raise
  interval_begin_ns, interval_end_ns   the spline's interval (default: the measurements')
  out_of_range     )" + quoted_names<OutOfRangePolicy>() + R"( (OutOfRangeError naming the list and index; dropped and counted)
  duplicates       )" + quoted_names<io::DuplicatePolicy>() + R"( for equal consecutive time stamps
  position_sigma_m, rotation_sigma_rad, use_pose_rotation, use_pose_position
  imu_options      dict with the fields of C++ ImuFitOptions: noise (the dict of read_imu_noise),
                   imu_to_body (quaternion R_BI), use_gyroscope, use_accelerometer,
                   estimate_gyroscope_bias, estimate_accelerometer_bias, bias_model
                   ()" + quoted_names<BiasModel>() + R"(), bias_knot_spacing_ns, initial_gyroscope_bias,
                   initial_accelerometer_bias, gravity (world g, e.g. (0, 0, -9.81)),
                   estimate_gravity, estimate_imu_rotation, estimate_time_offset,
                   initial_time_offset_s, max_time_offset_s. IMU residuals only when it is given.
  smoothness       dict: derivative (2 or 3), rotation_density, position_density, rate_hz
  jacobians        )" + quoted_names<JacobianMode>() + R"(
  residual_blocks  )" + quoted_names<ResidualBlocks>() + R"( (analytic Jacobians: one Ceres block per
                   sensor and knot interval, or per measurement)
  loss, loss_scale )" + quoted_names<RobustLoss>() + R"(, scale in sigma units
  threads, max_iterations, function_tolerance, gradient_tolerance, parameter_tolerance
  estimate_noise   re-fit with each sensor's sigma scaled to its residuals until the scales settle
                   (C++ FitOptions::estimate_noise; the scales: SensorResidualRms.sigma_scale)
  progress         callable(dict) called after each solver iteration with iteration, cost,
                   cost_change, gradient_max_norm, elapsed_s, step_accepted; an exception it
                   raises stops further calls and is re-raised when the fit returns

Returns (spline, report): the fitted SplitSpline, SE3Spline or SO3Spline, and a FitReport with
the fields of C++ FitReport as attributes (numpy arrays for vectors, None for what was not
estimated; to_dict() gives report_to_json's dict) and gyroscope_bias_spline and
accelerometer_bias_spline (RnSpline, dim 3, with bias_model='random-walk-spline'; else None).)";
}

/// FIT_CHOICES: {option: (name, ...)} of every table, the option being the keyword it is given to.
py::dict fit_choices() {
  py::dict choices;
  FitChoices::for_each([&]<class Enum>() {
    choices[py::str(std::string(ChoiceNames<Enum>::option))] = py::tuple(py::cast(choice_names<Enum>()));
  });
  return choices;
}

}  // namespace

// The Python spelling of a FitOptions path, for the library's InvalidFitOption messages: the pose
// noise is given as keywords, the IMU options as the imu_options dict, nested values as keys.
std::string python_option_name(const std::string& option_path) {
  std::string name;
  std::size_t begin = 0;
  for (bool first = true; begin <= option_path.size(); first = false) {
    const std::size_t end = std::min(option_path.find('.', begin), option_path.size());
    const std::string part = option_path.substr(begin, end - begin);
    if (first) {
      name = part == "pose_noise" ? "" : part == "imu" ? "imu_options" : part;
    } else {
      name += name.empty() ? part : "['" + part + "']";
    }
    begin = end + 1;
  }
  return name;
}

void bind_fit(py::module_& m) {
  bind_fit_report(m);
  m.attr("FIT_CHOICES") = fit_choices();
  const FitOptions defaults;
  const auto name = [](auto value) { return std::string(to_name(value)); };
  m.def(
      "fit_trajectory",
      [](py::handle poses, py::handle imu, py::handle model, int order, py::handle knot_spacing_ns,
         py::handle interval_begin_ns, py::handle interval_end_ns, py::handle out_of_range, py::handle duplicates,
         double position_sigma_m, double rotation_sigma_rad, bool use_pose_rotation, bool use_pose_position,
         py::handle imu_options, py::handle smoothness, py::handle jacobians, py::handle residual_blocks,
         py::handle loss, double loss_scale, int threads, int max_iterations, double function_tolerance,
         double gradient_tolerance, double parameter_tolerance, bool estimate_noise, bool bridge_gaps,
         py::handle progress) {
        FitInput input;
        if (!poses.is_none()) input.poses = parse_poses(poses);
        if (!imu.is_none()) input.imu = parse_imu(imu);

        FitOptions o;
        o.model = as_choice<TrajectoryModel>(model, "model");
        o.order = order;
        if (!knot_spacing_ns.is_none()) o.knot_spacing_ns = as_int64(knot_spacing_ns, "knot_spacing_ns");
        o.bridge_gaps = bridge_gaps;
        if (!interval_begin_ns.is_none()) o.interval_begin_ns = as_int64(interval_begin_ns, "interval_begin_ns");
        if (!interval_end_ns.is_none()) o.interval_end_ns = as_int64(interval_end_ns, "interval_end_ns");
        o.out_of_range = as_choice<OutOfRangePolicy>(out_of_range, "out_of_range");
        o.duplicates = as_choice<io::DuplicatePolicy>(duplicates, "duplicates");
        o.pose_noise = {position_sigma_m, rotation_sigma_rad};
        o.use_pose_rotation = use_pose_rotation;
        o.use_pose_position = use_pose_position;
        if (!imu_options.is_none()) o.imu = parse_imu_options(imu_options);
        if (!smoothness.is_none()) o.smoothness = parse_smoothness(smoothness);
        o.jacobians = as_choice<JacobianMode>(jacobians, "jacobians");
        o.residual_blocks = as_choice<ResidualBlocks>(residual_blocks, "residual_blocks");
        o.loss = as_choice<RobustLoss>(loss, "loss");
        o.loss_scale = loss_scale;
        o.threads = threads;
        o.max_iterations = max_iterations;
        o.function_tolerance = function_tolerance;
        o.gradient_tolerance = gradient_tolerance;
        o.parameter_tolerance = parameter_tolerance;
        o.estimate_noise = estimate_noise;

        // The callback runs on the solver's thread while the GIL is released; a Python exception
        // cannot unwind through Ceres, so it is kept and re-raised after the fit.
        std::optional<py::error_already_set> callback_error;
        if (!progress.is_none()) {
          if (!PyCallable_Check(progress.ptr())) throw py::type_error("progress must be callable or None");
          // A handle (no reference counting without the GIL, whatever copies the fitter makes):
          // `progress`, an argument of this call, keeps the callable alive.
          const py::handle callback = progress;
          o.progress = [callback, &callback_error](const FitProgress& p) {
            py::gil_scoped_acquire gil;
            if (callback_error) return;
            try {
              using namespace pybind11::literals;
              callback(py::dict("iteration"_a = p.iteration, "cost"_a = p.cost, "cost_change"_a = p.cost_change,
                                "gradient_max_norm"_a = p.gradient_max_norm, "elapsed_s"_a = p.elapsed_s,
                                "step_accepted"_a = p.step_accepted));
            } catch (py::error_already_set& e) {
              callback_error.emplace(std::move(e));
            }
          };
        }

        FitResult result;
        {
          py::gil_scoped_release release;
          try {
            result = fit_trajectory(input, o);
          } catch (const InvalidFitOption& e) {
            throw InvalidArgument(e.message(python_option_name));
          }
        }
        if (callback_error) throw std::move(*callback_error);
        return py::make_tuple(wrap_spline(make_spline(result.spline, Origin::kFile)), wrap_fit_report(result));
      },
      py::arg("poses") = py::none(), py::arg("imu") = py::none(), py::kw_only(), py::arg("model") = name(defaults.model),
      py::arg("order") = defaults.order, py::arg("knot_spacing_ns") = py::none(),
      py::arg("interval_begin_ns") = py::none(), py::arg("interval_end_ns") = py::none(),
      py::arg("out_of_range") = name(defaults.out_of_range), py::arg("duplicates") = name(defaults.duplicates),
      py::arg("position_sigma_m") = defaults.pose_noise.position_sigma_m,
      py::arg("rotation_sigma_rad") = defaults.pose_noise.rotation_sigma_rad,
      py::arg("use_pose_rotation") = defaults.use_pose_rotation,
      py::arg("use_pose_position") = defaults.use_pose_position, py::arg("imu_options") = py::none(),
      py::arg("smoothness") = py::none(), py::arg("jacobians") = name(defaults.jacobians),
      py::arg("residual_blocks") = name(defaults.residual_blocks), py::arg("loss") = name(defaults.loss),
      py::arg("loss_scale") = defaults.loss_scale, py::arg("threads") = defaults.threads,
      py::arg("max_iterations") = defaults.max_iterations,
      py::arg("function_tolerance") = defaults.function_tolerance,
      py::arg("gradient_tolerance") = defaults.gradient_tolerance,
      py::arg("parameter_tolerance") = defaults.parameter_tolerance,
      py::arg("estimate_noise") = defaults.estimate_noise, py::arg("bridge_gaps") = defaults.bridge_gaps,
      py::arg("progress") = py::none(),
      fit_doc().c_str());
}

}  // namespace liespline::python
