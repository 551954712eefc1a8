#include "arrays.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "liespline/core/errors.hpp"

namespace liespline::python {

namespace {

py::array numpy_asarray(py::handle obj) {
  return py::module_::import("numpy").attr("asarray")(obj);
}

char dtype_kind(const py::array& a) { return a.dtype().kind(); }

/// A C-contiguous copy (or view) of dtype T; the callers have checked that the cast is exact.
template <class T>
py::array_t<T, py::array::c_style> contiguous(const py::array& a) {
  auto out = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!out) throw py::type_error("cannot convert an array of dtype " + py::str(a.dtype()).cast<std::string>());
  return py::reinterpret_borrow<py::array_t<T, py::array::c_style>>(out);
}

}  // namespace

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    s += (d > 0 ? ", " : "") + std::to_string(a.shape(d));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

DoubleArray as_matrix(py::handle obj, const std::string& name, int cols, const std::string& row_layout) {
  const py::array a = numpy_asarray(obj);
  const char kind = dtype_kind(a);
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(name + " must be an array of real numbers, got dtype " +
                         py::str(a.dtype()).cast<std::string>());
  }
  const bool columns_ok = a.ndim() == 2 && (cols < 0 || a.shape(1) == cols);
  if (!columns_ok) {
    const std::string expected = cols < 0 ? "(N, n)" : "(N, " + std::to_string(cols) + ")";
    throw InvalidArgument(name + " must have shape " + expected + " (one " + row_layout + " per row), got " +
                          shape_string(a));
  }
  return contiguous<double>(a);
}

TimeArray as_times_ns(py::handle obj, const std::string& name) {
  const py::array a = numpy_asarray(obj);
  const char kind = dtype_kind(a);
  if (kind != 'i' && kind != 'u') {
    throw py::type_error(name + " must hold integer nanoseconds (int64), got dtype " +
                         py::str(a.dtype()).cast<std::string>() +
                         "; for float seconds use the *_seconds method (rounds to the nearest ns)");
  }
  if (a.ndim() > 1) {
    throw InvalidArgument(name + " must be a 1-D array of times (or a single time), got shape " + shape_string(a));
  }
  if (kind == 'u' && a.itemsize() == 8) {
    const auto u = contiguous<std::uint64_t>(a);
    const std::uint64_t* p = u.data();
    for (py::ssize_t i = 0; i < u.size(); ++i) {
      if (p[i] > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        throw InvalidArgument(name + "[" + std::to_string(i) + "] = " + std::to_string(p[i]) +
                              " ns is outside the int64 range");
      }
    }
  }
  return contiguous<std::int64_t>(a);
}

TimeArray seconds_to_times_ns(py::handle obj, const std::string& name) {
  const py::array a = numpy_asarray(obj);
  const char kind = dtype_kind(a);
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(name + " must hold real seconds, got dtype " + py::str(a.dtype()).cast<std::string>());
  }
  if (a.ndim() > 1) {
    throw InvalidArgument(name + " must be a 1-D array of times (or a single time), got shape " + shape_string(a));
  }
  const auto seconds = contiguous<double>(a);
  std::vector<py::ssize_t> shape(seconds.shape(), seconds.shape() + seconds.ndim());
  TimeArray ns(shape);
  const double* in = seconds.data();
  std::int64_t* out = ns.mutable_data();
  for (py::ssize_t i = 0; i < seconds.size(); ++i) {
    try {
      out[i] = seconds_to_ns(in[i]);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(name + "[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return ns;
}

TimeNs as_int64(py::handle obj, const std::string& name) {
  if (PyBool_Check(obj.ptr()) || !PyIndex_Check(obj.ptr())) {
    throw py::type_error(name + " must be an int (nanoseconds), got " +
                         py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
  }
  const py::int_ value = py::reinterpret_steal<py::int_>(PyNumber_Index(obj.ptr()));
  if (!value) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0) {
    throw InvalidArgument(name + " = " + py::repr(value).cast<std::string>() + " ns is outside the int64 range");
  }
  return static_cast<TimeNs>(v);
}

Eigen::Vector3d as_vector3(py::handle obj, const std::string& name) {
  const py::array a = numpy_asarray(obj);
  const char kind = dtype_kind(a);
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(name + " must be 3 real numbers, got dtype " + py::str(a.dtype()).cast<std::string>());
  }
  if (a.ndim() != 1 || a.shape(0) != 3) {
    throw InvalidArgument(name + " must have shape (3,), got " + shape_string(a));
  }
  const auto v = contiguous<double>(a);
  const Eigen::Vector3d out(v.data()[0], v.data()[1], v.data()[2]);
  if (!out.allFinite()) {
    throw InvalidArgument(name + " = [" + std::to_string(out.x()) + ", " + std::to_string(out.y()) + ", " +
                          std::to_string(out.z()) + "] must be finite");
  }
  return out;
}

}  // namespace liespline::python
