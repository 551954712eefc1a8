// The Python spline classes: liespline.Spline (abstract base) and one subclass per group,
// SO3Spline, SE3Spline, SplitSpline (R^3 × SO(3)) and RnSpline, each holding an immutable
// AnySpline. Argument parsing, request validation and the numpy buffers live here; the typed loops
// in spline_model.hpp.

#include "spline_classes.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "any_spline.hpp"
#include "arrays.hpp"
#include "errors.hpp"
#include "liespline/io/spline_description.hpp"
#include "liespline/spline/spline_sample.hpp"
#include "quantities.hpp"

namespace liespline::python {

namespace {

using io::GroupKind;

template <GroupKind G>
struct GroupSpline : SplineHandle {};

using SO3Handle = GroupSpline<GroupKind::kSO3>;
using SE3Handle = GroupSpline<GroupKind::kSE3>;
using SplitHandle = GroupSpline<GroupKind::kR3xSO3>;
using RnHandle = GroupSpline<GroupKind::kRn>;

/// M at or above which an evaluation uses two threads by default: below it, starting a thread
/// (~50 µs) costs more than it saves.
constexpr std::size_t kParallelThreshold = 10'000;

const char* class_name(GroupKind group) {
  switch (group) {
    case GroupKind::kSO3: return "SO3Spline";
    case GroupKind::kSE3: return "SE3Spline";
    case GroupKind::kR3xSO3: return "SplitSpline";
    case GroupKind::kRn: return "RnSpline";
  }
  return "Spline";
}

const char* row_layout(GroupKind group) {
  switch (group) {
    case GroupKind::kSO3: return "[qx, qy, qz, qw]";
    case GroupKind::kSE3:
    case GroupKind::kR3xSO3: return "[qx, qy, qz, qw, tx, ty, tz]";
    case GroupKind::kRn: return "[x1, ..., xn]";
  }
  return "";
}

// ----- construction -----

TimeNs time_argument(py::handle ns, py::handle seconds, const std::string& name) {
  const bool has_ns = !ns.is_none(), has_s = !seconds.is_none();
  if (has_ns == has_s) {
    throw InvalidArgument(std::string(has_ns ? "give " : "missing: give ") + name + "_ns (int nanoseconds) or " +
                          name + "_s (float seconds)" + (has_ns ? ", not both" : ""));
  }
  if (has_ns) return as_int64(ns, name + "_ns");
  if (PyBool_Check(seconds.ptr()) || !PyNumber_Check(seconds.ptr())) {
    throw py::type_error(name + "_s must be a number of seconds");
  }
  return seconds_to_ns(seconds.cast<double>());
}

SplinePtr construct(GroupKind group, py::handle control_points, int order, py::handle t0_ns, py::handle dt_ns,
                    py::handle t0_s, py::handle dt_s) {
  const int columns = group == GroupKind::kRn ? -1 : io::parameters_per_control_point(group, 0);
  const DoubleArray P = as_matrix(control_points, "control_points", columns, row_layout(group));
  io::SplineDescription d;
  d.group = group;
  d.dim = group == GroupKind::kRn ? static_cast<int>(P.shape(1)) : 0;
  d.order = order;
  d.t0_ns = time_argument(t0_ns, t0_s, "t0");
  d.dt_ns = time_argument(dt_ns, dt_s, "dt");
  d.source = "control_points";
  const auto rows = static_cast<std::size_t>(P.shape(0));
  const auto cols = static_cast<Eigen::Index>(P.shape(1));
  d.control_points.reserve(rows);
  for (std::size_t m = 0; m < rows; ++m) {
    d.control_points.emplace_back(Eigen::Map<const Eigen::VectorXd>(P.data() + m * cols, cols));
  }
  return make_spline(d, Origin::kArrays);
}

// ----- evaluation -----

/// Names from a str or an iterable of str.
std::vector<std::string> names_of(py::handle obj, const char* argument) {
  if (py::isinstance<py::str>(obj)) return {obj.cast<std::string>()};
  std::vector<std::string> names;
  for (const py::handle item : py::iter(obj)) {
    if (!py::isinstance<py::str>(item)) {
      throw py::type_error(std::string(argument) + " must be a str or an iterable of str");
    }
    names.push_back(item.cast<std::string>());
  }
  return names;
}

void add_unique(std::vector<Quantity>& list, Quantity q) {
  if (std::find(list.begin(), list.end(), q) == list.end()) list.push_back(q);
}

bool contains(const std::vector<Quantity>& list, Quantity q) {
  return std::find(list.begin(), list.end(), q) != list.end();
}

/// Keeps `requested` in the order of the group's table (the order of the result dict).
std::vector<Quantity> in_table_order(std::span<const Quantity> table, const std::vector<Quantity>& requested) {
  std::vector<Quantity> out;
  for (const Quantity q : table) {
    if (contains(requested, q)) out.push_back(q);
  }
  return out;
}

int thread_count(py::handle threads, std::size_t samples) {
  if (threads.is_none()) {
    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    return samples >= kParallelThreshold ? static_cast<int>(std::min(2u, hardware)) : 1;
  }
  const TimeNs n = as_int64(threads, "threads");
  if (n < 1) throw InvalidArgument("threads = " + std::to_string(n) + " is invalid; it must be >= 1 (or None)");
  return static_cast<int>(std::min<TimeNs>(n, 1024));
}

py::object first_sample(const py::array& a, bool scalar) { return scalar ? a[py::int_(0)] : py::object(a); }

py::dict evaluate(const AnySpline& spline, const TimeArray& times, py::handle derivatives, py::handle quantities,
                  py::handle jacobians, py::handle gravity, py::handle threads) {
  const GroupKind group = spline.group();
  const int dim = spline.dim();

  std::vector<Quantity> values;
  if (!derivatives.is_none()) {
    const TimeNs n = as_int64(derivatives, "derivatives");
    if (n < kValue || n > kJerk) {
      throw InvalidArgument("derivatives = " + std::to_string(n) + " is invalid; it must be in [0, 3]");
    }
    values = default_quantities(group, static_cast<int>(n));
  }
  if (!quantities.is_none()) {
    for (const std::string& name : names_of(quantities, "quantities")) {
      add_unique(values, parse_value_quantity(name, group));
    }
  }
  if (derivatives.is_none() && quantities.is_none()) values = default_quantities(group, kValue);
  values = in_table_order(value_quantities(group), values);

  std::vector<Quantity> jacobian_list;
  if (!jacobians.is_none()) {
    for (const std::string& name : names_of(jacobians, "jacobians")) {
      add_unique(jacobian_list, parse_jacobian_quantity(name, group));
    }
  }
  jacobian_list = in_table_order(jacobian_quantities(group), jacobian_list);

  EvaluationPlan plan;
  plan.out.rn_dim = dim;
  for (const Quantity q : values) plan.derivative_level = std::max(plan.derivative_level, derivative_order(q));
  for (const Quantity q : jacobian_list) plan.jacobian_level = std::max(plan.jacobian_level, derivative_order(q));
  if (contains(values, Quantity::kSpecificForce) || contains(jacobian_list, Quantity::kSpecificForce)) {
    if (gravity.is_none()) {
      throw InvalidArgument("specific_force needs the world gravity vector: gravity=(gx, gy, gz) in m/s^2, "
                            "e.g. (0, 0, -9.81) in a z-up world");
    }
  }
  if (!gravity.is_none()) plan.gravity = as_vector3(gravity, "gravity");

  const bool scalar = times.ndim() == 0;
  const auto M = static_cast<py::ssize_t>(times.size());
  const int workers = thread_count(threads, static_cast<std::size_t>(M));

  py::dict result;
  std::vector<std::pair<Quantity, DoubleArray>> value_arrays;
  for (const Quantity q : values) {
    std::vector<py::ssize_t> shape{M};
    for (const std::size_t extent : value_shape(q, group, dim)) shape.push_back(static_cast<py::ssize_t>(extent));
    DoubleArray a(shape);
    plan.out.values[static_cast<int>(q)] = a.mutable_data();
    value_arrays.emplace_back(q, std::move(a));
  }
  std::vector<std::pair<Quantity, DoubleArray>> jacobian_arrays;
  std::optional<TimeArray> first_index;
  if (!jacobian_list.empty()) {
    plan.out.jacobian_dof = tangent_dof(group, dim);
    for (const Quantity q : jacobian_list) {
      const int rows = jacobian_rows(q, group, dim);
      DoubleArray a(std::vector<py::ssize_t>{M, spline.order(), rows, plan.out.jacobian_dof});
      std::fill_n(a.mutable_data(), a.size(), 0.0);  // the split model's cross terms stay zero
      plan.out.jacobians[static_cast<int>(q)] = a.mutable_data();
      plan.out.jacobian_rows[static_cast<int>(q)] = rows;
      jacobian_arrays.emplace_back(q, std::move(a));
    }
    first_index.emplace(std::vector<py::ssize_t>{M});
    plan.out.first_index = first_index->mutable_data();
  }

  const std::span<const TimeNs> t(times.data(), static_cast<std::size_t>(M));
  const TimeNs t_min = spline.t_min_ns(), t_max = spline.t_max_ns();
  std::optional<std::size_t> outside;
  {
    py::gil_scoped_release release;
    const auto bad = std::find_if(t.begin(), t.end(), [&](TimeNs x) { return x < t_min || x > t_max; });
    if (bad != t.end()) {
      outside = static_cast<std::size_t>(bad - t.begin());
    } else {
      spline.evaluate(t, plan, workers);
    }
  }
  if (outside) throw TimeOutOfRange(*outside, t[*outside], t_min, t_max);

  for (const auto& [q, a] : value_arrays) result[py::str(std::string(quantity_name(q)))] = first_sample(a, scalar);
  if (first_index) {
    result["first_index"] = first_sample(*first_index, scalar);
    py::dict blocks;
    for (const auto& [q, a] : jacobian_arrays) blocks[py::str(std::string(quantity_name(q)))] = first_sample(a, scalar);
    result["jacobians"] = blocks;
  }
  return result;
}

// ----- documentation -----

std::string join_names(std::span<const Quantity> names) {
  std::string s;
  for (const Quantity q : names) s += (s.empty() ? "" : ", ") + std::string(quantity_name(q));
  return s;
}

std::string evaluate_doc(GroupKind group, bool seconds) {
  const std::string time_arg = seconds ? "t_s" : "t_ns";
  std::string doc = "evaluate" + std::string(seconds ? "_seconds" : "") + "(" + time_arg +
                    ", *, derivatives=None, quantities=None, jacobians=None, gravity=None, threads=None) -> dict\n\n";
  if (seconds) {
    doc += "Like evaluate(), with times in float seconds, each rounded to the nearest nanosecond first.\n"
           "Precision caveat: a float64 holds whole nanoseconds exactly only up to 2^53 ns (~104 days), so a\n"
           "Unix-epoch time in seconds (~1.7e9 s) is resolved to ~0.2 us; prefer int64 ns with evaluate().\n\n";
  } else {
    doc += "Evaluates the spline at an array of M int64 nanosecond timestamps (or one time) in C++, without the\n"
           "GIL and, for M >= 10^4, on two threads. Each time must lie in the closed interval [t_min_ns, t_max_ns];\n"
           "otherwise OutOfRangeError (with .index of the first offending time) is raised and nothing is returned.\n\n";
  }
  doc += "Returns a dict of float64 arrays of shape (M, ...) (without the M axis for a single time):\n"
         "  derivatives=n  the value and the natural derivatives up to order n (0..3); the default is 0\n"
         "  quantities=    names to add: " +
         join_names(value_quantities(group)) +
         "\n"
         "  jacobians=     names of analytic Jacobians with respect to the K = order control points; the dict then\n"
         "                 holds 'first_index' (M,) int64, the control point of block 0, and 'jacobians', a dict of\n"
         "                 arrays (M, K, rows, dof). Valid: " +
         join_names(jacobian_quantities(group)) +
         "\n"
         "  gravity=       world gravity vector (3,), required for specific_force = R^T (p'' - g)\n"
         "  threads=       worker threads (default: 2 for M >= 10^4, else 1)\n\n"
         "Conventions: quaternions [qx, qy, qz, qw]; angular quantities in the body frame (world_* in the world\n"
         "frame); linear ones world-frame derivatives of the position (body_* in the body frame); per second.\n"
         "Jacobians: right perturbation X_m * Exp(delta); group-valued outputs through their right error\n"
         "Log(X^-1 X'); SE(3) and R3xSO3 control-point tangents ordered (translation, rotation).";
  return doc;
}

std::string class_doc(GroupKind group) {
  switch (group) {
    case GroupKind::kSO3:
      return "A uniform cumulative B-spline on SO(3), orders 2..8.\n\n"
             "SO3Spline(control_points, *, order, t0_ns=None, dt_ns=None, t0_s=None, dt_s=None)\n\n"
             "control_points: (N, 4) unit quaternions [qx, qy, qz, qw] (norm within 1e-6 of 1), N >= order.\n"
             "Knots t_i = t0 + i*dt; valid on [t0, t0 + (N - order + 1)*dt]. Give t0 and dt as int nanoseconds\n"
             "(t0_ns, dt_ns) or as float seconds (t0_s, dt_s, rounded to the nearest ns; a float resolves a\n"
             "Unix-epoch time only to ~0.2 us). Times are keyword-only so that seconds cannot pass for ns.";
    case GroupKind::kSE3:
      return "A uniform cumulative B-spline on SE(3) (the joint pose model), orders 2..8.\n\n"
             "SE3Spline(control_points, *, order, t0_ns=None, dt_ns=None, t0_s=None, dt_s=None)\n\n"
             "control_points: (N, 7) poses [qx, qy, qz, qw, tx, ty, tz] (body -> world), N >= order.\n"
             "Body twist xi = (v, w): translation first. Times as for SO3Spline.";
    case GroupKind::kR3xSO3:
      return "The split R^3 x SO(3) pose spline: an SO(3) cumulative spline for the orientation and an R^3\n"
             "B-spline for the position on the same knots, orders 2..8.\n\n"
             "SplitSpline(control_points, *, order, t0_ns=None, dt_ns=None, t0_s=None, dt_s=None)\n\n"
             "control_points: (N, 7) [qx, qy, qz, qw, tx, ty, tz], N >= order. Times as for SO3Spline.";
    case GroupKind::kRn:
      return "A uniform B-spline on R^n, n = 1..6, orders 2..8.\n\n"
             "RnSpline(control_points, *, order, t0_ns=None, dt_ns=None, t0_s=None, dt_s=None)\n\n"
             "control_points: (N, n) points, N >= order; n is the number of columns. Times as for SO3Spline.";
  }
  return "";
}

py::tuple names_tuple(std::span<const Quantity> names) {
  py::tuple t(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) t[i] = py::str(std::string(quantity_name(names[i])));
  return t;
}

SplinePtr load_group(GroupKind group, const io::SplineDescription& d) {
  if (d.group != group) {
    throw io::FormatError(d.source + ": holds a " + std::string(io::group_name(d.group)) + " spline; " +
                          class_name(group) + " needs " + std::string(io::group_name(group)) +
                          " (liespline.load reads any group)");
  }
  return make_spline(d, Origin::kFile);
}

template <GroupKind G>
void bind_group(py::module_& m) {
  using Handle = GroupSpline<G>;
  py::class_<Handle, SplineHandle> cls(m, class_name(G), class_doc(G).c_str());
  cls.def(py::init([](py::handle control_points, int order, py::handle t0_ns, py::handle dt_ns, py::handle t0_s,
                      py::handle dt_s) {
            return Handle{{construct(G, control_points, order, t0_ns, dt_ns, t0_s, dt_s)}};
          }),
          py::arg("control_points"), py::kw_only(), py::arg("order"), py::arg("t0_ns") = py::none(),
          py::arg("dt_ns") = py::none(), py::arg("t0_s") = py::none(), py::arg("dt_s") = py::none());
  cls.def(
      "evaluate",
      [](const Handle& self, py::handle t_ns, py::handle derivatives, py::handle quantities, py::handle jacobians,
         py::handle gravity, py::handle threads) {
        return evaluate(*self.impl, as_times_ns(t_ns, "t_ns"), derivatives, quantities, jacobians, gravity, threads);
      },
      py::arg("t_ns"), py::kw_only(), py::arg("derivatives") = py::none(), py::arg("quantities") = py::none(),
      py::arg("jacobians") = py::none(), py::arg("gravity") = py::none(), py::arg("threads") = py::none(),
      evaluate_doc(G, false).c_str());
  cls.def(
      "evaluate_seconds",
      [](const Handle& self, py::handle t_s, py::handle derivatives, py::handle quantities, py::handle jacobians,
         py::handle gravity, py::handle threads) {
        return evaluate(*self.impl, seconds_to_times_ns(t_s, "t_s"), derivatives, quantities, jacobians, gravity,
                        threads);
      },
      py::arg("t_s"), py::kw_only(), py::arg("derivatives") = py::none(), py::arg("quantities") = py::none(),
      py::arg("jacobians") = py::none(), py::arg("gravity") = py::none(), py::arg("threads") = py::none(),
      evaluate_doc(G, true).c_str());
  cls.def_static(
      "load",
      [](const std::filesystem::path& path) { return Handle{{load_group(G, io::read_spline_description(path))}}; },
      py::arg("path"),
      "Reads a liespline-spline/1 JSON file holding this class's group; FormatError for another group or "
      "malformed content, FileError if it cannot be read.");
  cls.def_static(
      "from_json",
      [](const std::string& text, const std::string& source) {
        return Handle{{load_group(G, io::parse_spline_description(text, source))}};
      },
      py::arg("text"), py::arg("source") = "<string>", "Parses liespline-spline/1 JSON text (see load).");
  // Pickling (and copy.copy/deepcopy) goes through the JSON text, which round-trips exactly.
  cls.def(py::pickle([](const Handle& self) { return io::format_spline_description(self.impl->describe()); },
                     [](const std::string& text) {
                       return Handle{{load_group(G, io::parse_spline_description(text, "<pickle>"))}};
                     }));
  cls.attr("QUANTITIES") = names_tuple(value_quantities(G));
  cls.attr("JACOBIANS") = names_tuple(jacobian_quantities(G));
  if constexpr (G == GroupKind::kRn) {
    cls.def_property_readonly(
        "dim", [](const Handle& self) { return self.impl->dim(); }, "n, the dimension of the points.");
  }
}

}  // namespace

py::object wrap_spline(SplinePtr spline) {
  switch (spline->group()) {
    case GroupKind::kSO3: return py::cast(SO3Handle{{std::move(spline)}});
    case GroupKind::kSE3: return py::cast(SE3Handle{{std::move(spline)}});
    case GroupKind::kR3xSO3: return py::cast(SplitHandle{{std::move(spline)}});
    case GroupKind::kRn: return py::cast(RnHandle{{std::move(spline)}});
  }
  throw InvalidArgument("unknown spline group");
}

void bind_splines(py::module_& m) {
  py::class_<SplineHandle> base(m, "Spline",
                                "Base class of the spline classes (SO3Spline, SE3Spline, SplitSpline, RnSpline). "
                                "Splines are immutable.");
  base.def_property_readonly(
          "group", [](const SplineHandle& s) { return std::string(io::group_name(s.impl->group())); },
          "The group as spline files name it: 'SO3', 'SE3', 'R3xSO3' or 'Rn'.")
      .def_property_readonly(
          "order", [](const SplineHandle& s) { return s.impl->order(); }, "k: degree + 1, 2..8.")
      .def_property_readonly(
          "t0_ns", [](const SplineHandle& s) { return s.impl->t0_ns(); }, "Time of knot 0 (int ns).")
      .def_property_readonly(
          "dt_ns", [](const SplineHandle& s) { return s.impl->dt_ns(); }, "Knot spacing (int ns, > 0).")
      .def_property_readonly(
          "t_min_ns", [](const SplineHandle& s) { return s.impl->t_min_ns(); }, "Start of the valid interval (= t0_ns).")
      .def_property_readonly(
          "t_max_ns", [](const SplineHandle& s) { return s.impl->t_max_ns(); },
          "End of the valid interval, t0 + (N - order + 1)*dt (included).")
      .def_property_readonly(
          "interval", [](const SplineHandle& s) { return py::make_tuple(s.impl->t_min_ns(), s.impl->t_max_ns()); },
          "(t_min_ns, t_max_ns): the closed interval on which the spline can be evaluated.")
      .def_property_readonly(
          "num_control_points", [](const SplineHandle& s) { return s.impl->num_control_points(); }, "N.")
      .def_property_readonly(
          "control_points",
          [](const SplineHandle& s) {
            const io::SplineDescription d = s.impl->describe();
            const auto rows = static_cast<py::ssize_t>(d.control_points.size());
            const auto cols = static_cast<py::ssize_t>(io::parameters_per_control_point(d.group, d.dim));
            DoubleArray a(std::vector<py::ssize_t>{rows, cols});
            for (py::ssize_t m = 0; m < rows; ++m) {
              std::copy_n(d.control_points[static_cast<std::size_t>(m)].data(), cols, a.mutable_data() + m * cols);
            }
            return a;
          },
          "A new (N, P) float64 array of the control points' parameters (as the constructor takes them).")
      .def(
          "save", [](const SplineHandle& s, const std::filesystem::path& path) {
            io::write_spline_description(s.impl->describe(), path);
          },
          py::arg("path"),
          "Writes the spline as liespline-spline/1 JSON (doubles in shortest round-trip form, so load(save(s)) "
          "reproduces times and control points bit for bit). Goes through a temporary file and a rename: a "
          "failed save leaves no partial file. FileError if it cannot be written.")
      .def(
          "to_json", [](const SplineHandle& s) { return io::format_spline_description(s.impl->describe()); },
          "The liespline-spline/1 JSON text of the spline.")
      .def("__repr__",
           [](const SplineHandle& s) {
             const AnySpline& a = *s.impl;
             return std::string(class_name(a.group())) + "(order=" + std::to_string(a.order()) +
                    (a.group() == GroupKind::kRn ? ", dim=" + std::to_string(a.dim()) : "") +
                    ", num_control_points=" + std::to_string(a.num_control_points()) +
                    ", t0_ns=" + std::to_string(a.t0_ns()) + ", dt_ns=" + std::to_string(a.dt_ns()) +
                    ", interval=[" + std::to_string(a.t_min_ns()) + ", " + std::to_string(a.t_max_ns()) + "] ns)";
           });

  bind_group<GroupKind::kSO3>(m);
  bind_group<GroupKind::kSE3>(m);
  bind_group<GroupKind::kR3xSO3>(m);
  bind_group<GroupKind::kRn>(m);

  m.def(
      "load",
      [](const std::filesystem::path& path) {
        return wrap_spline(make_spline(io::read_spline_description(path), Origin::kFile));
      },
      py::arg("path"),
      "Reads a liespline-spline/1 JSON file of any group and returns the matching spline class (orders 2..8, Rn "
      "dims 1..6). FormatError for malformed content (naming the file, the value and the valid range), FileError "
      "if it cannot be read.");
  m.def(
      "from_json",
      [](const std::string& text, const std::string& source) {
        return wrap_spline(make_spline(io::parse_spline_description(text, source), Origin::kFile));
      },
      py::arg("text"), py::arg("source") = "<string>",
      "Parses liespline-spline/1 JSON text of any group (see load); source names it in error messages.");
}

}  // namespace liespline::python
