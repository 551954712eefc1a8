#pragma once
// liespline.fit_trajectory (fit.cpp), built when the Ceres layer (liespline::fit) is.

#include <pybind11/pybind11.h>

namespace liespline::python {

void bind_fit(pybind11::module_& m);

}  // namespace liespline::python
