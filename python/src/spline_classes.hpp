#pragma once
// The Python spline classes (spline_classes.cpp) and the handle they hold.

#include <pybind11/pybind11.h>

#include "any_spline.hpp"

namespace liespline::python {

/// What every Python spline object holds; one C++ subclass per Python class (per group).
struct SplineHandle {
  SplinePtr impl;
};

/// The Python object of the spline's class (SO3Spline, SE3Spline, SplitSpline or RnSpline).
pybind11::object wrap_spline(SplinePtr spline);

/// Defines liespline.Spline, its four subclasses, load and from_json in m.
void bind_splines(pybind11::module_& m);

}  // namespace liespline::python
