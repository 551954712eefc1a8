#include "errors.hpp"

#include <cstring>
#include <string>

#include "liespline/io/io_errors.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"

namespace py = pybind11;

namespace liespline::python {

namespace {

struct ExceptionTypes {
  py::handle error, invalid_argument, invalid_control_point, out_of_range, format, file;
};

// Created once at import and never freed (the module is never unloaded), like pybind11's own
// registered exceptions.
ExceptionTypes* types = nullptr;

py::handle new_exception(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  const std::string qualified = std::string("liespline.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // steals nothing: add_object increments
  return py::handle(type);
}

/// Raises type(message) with extra attributes.
void raise(py::handle type, const char* message, const py::dict& attributes = {}) {
  // The readers escape what they quote, but a path or a foreign message may still hold bytes that
  // are not UTF-8: show them escaped rather than fail with UnicodeDecodeError instead of this error.
  py::object text = py::reinterpret_steal<py::object>(
      PyUnicode_DecodeUTF8(message, static_cast<Py_ssize_t>(std::strlen(message)), "backslashreplace"));
  if (!text) throw py::error_already_set();
  py::object instance = type(text);
  for (const auto& [key, value] : attributes) instance.attr(key) = value;
  PyErr_SetObject(type.ptr(), instance.ptr());
}

}  // namespace

void register_exceptions(py::module_& m) {
  types = new ExceptionTypes;
  const py::handle value_error(PyExc_ValueError), os_error(PyExc_OSError), exception(PyExc_Exception);
  types->error = new_exception(m, "Error", py::make_tuple(exception), "Base class of every liespline error.");
  types->invalid_argument =
      new_exception(m, "InvalidArgumentError", py::make_tuple(types->error, value_error),
                    "An argument outside what the function accepts: a wrong shape, NaN, dt <= 0, too few control "
                    "points, an unknown quantity name (C++ liespline::InvalidArgument).");
  types->invalid_control_point =
      new_exception(m, "InvalidControlPointError", py::make_tuple(types->invalid_argument),
                    "A control point that is not an element of its group: a non-unit quaternion, NaN "
                    "(C++ liespline::InvalidControlPoint). The message names its index.");
  types->out_of_range = new_exception(
      m, "OutOfRangeError", py::make_tuple(types->error, value_error),
      "An evaluation time outside the spline's valid interval [t_min_ns, t_max_ns] (C++ liespline::OutOfRange).\n\n"
      "Attributes: t_ns, t_min_ns, t_max_ns (int nanoseconds); index, the position of the offending time in "
      "the array passed (None when not from an array); list, 'poses' or 'imu' for a measurement of "
      "fit_trajectory (else None).");
  types->format = new_exception(
      m, "FormatError", py::make_tuple(types->error, value_error),
      "Malformed or invalid file content (C++ liespline::io::FormatError). For line-oriented text files the "
      "attributes source, line and column (1-based) locate the problem; otherwise they are None.");
  types->file = new_exception(m, "FileError", py::make_tuple(types->error, os_error),
                              "A file that cannot be opened, read, written or renamed (C++ liespline::io::FileError).");

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const OutOfRange& e) {
      py::dict attributes;
      attributes["t_ns"] = e.time_ns();
      attributes["t_min_ns"] = e.t_min_ns();
      attributes["t_max_ns"] = e.t_max_ns();
      attributes["index"] = py::none();
      attributes["list"] = py::none();
      if (const auto* indexed = dynamic_cast<const TimeOutOfRange*>(&e)) attributes["index"] = indexed->index();
      if (const auto* measurement = dynamic_cast<const MeasurementOutOfRange*>(&e)) {
        attributes["index"] = measurement->index();
        attributes["list"] = measurement->list();
      }
      raise(types->out_of_range, e.what(), attributes);
    } catch (const InvalidControlPoint& e) {
      raise(types->invalid_control_point, e.what());
    } catch (const InvalidArgument& e) {
      raise(types->invalid_argument, e.what());
    } catch (const io::TextFormatError& e) {
      py::dict attributes;
      attributes["source"] = e.source();
      attributes["line"] = e.line();
      attributes["column"] = e.column();
      raise(types->format, e.what(), attributes);
    } catch (const io::FormatError& e) {
      py::dict attributes;
      attributes["source"] = py::none();
      attributes["line"] = py::none();
      attributes["column"] = py::none();
      raise(types->format, e.what(), attributes);
    } catch (const io::FileError& e) {
      raise(types->file, e.what());
    } catch (const Error& e) {
      raise(types->error, e.what());
    }
  });
}

}  // namespace liespline::python
