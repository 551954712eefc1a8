#pragma once
// Conversions between numpy inputs and the library's types, with the checks and messages of the
// Python API: shapes and dtypes are checked here (InvalidArgument, or TypeError for a wrong kind of
// number), values by the C++ constructors.

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "liespline/core/time.hpp"

namespace liespline::python {

namespace py = pybind11;

using TimeArray = py::array_t<std::int64_t, py::array::c_style>;
using DoubleArray = py::array_t<double, py::array::c_style>;

/// "(5, 3)": a numpy shape the way numpy prints it.
std::string shape_string(const py::array& a);

/// A 2-D float64 array of `cols` columns (any if cols < 0) from anything numpy reads as real
/// numbers (bool and complex are rejected with TypeError). `what` names the argument and, for the
/// message, its row layout, e.g. "control_points" / "[qx, qy, qz, qw]".
DoubleArray as_matrix(py::handle obj, const std::string& name, int cols, const std::string& row_layout);

/// A 1-D (or, for a single time, 0-d) int64 array of nanoseconds. Integer dtypes only: a float
/// array raises TypeError pointing to the *_seconds variant (a float cannot hold a Unix-epoch
/// time to the nanosecond). uint64 values above the int64 range raise InvalidArgument.
TimeArray as_times_ns(py::handle obj, const std::string& name);

/// Float seconds → int64 ns, each rounded to the nearest nanosecond (seconds_to_ns); NaN, inf
/// and out-of-range values raise InvalidArgument naming the index. 0-d stays 0-d.
TimeArray seconds_to_times_ns(py::handle obj, const std::string& name);

/// One int (Python int or numpy integer; not bool, not float) in the int64 range.
TimeNs as_int64(py::handle obj, const std::string& name);

/// A finite 3-vector.
Eigen::Vector3d as_vector3(py::handle obj, const std::string& name);

}  // namespace liespline::python
