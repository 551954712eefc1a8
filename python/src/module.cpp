// The extension module liespline._core; the package liespline (python/liespline/__init__.py)
// re-exports it.
#include <pybind11/pybind11.h>

#include "errors.hpp"
#include "readers.hpp"
#include "spline_classes.hpp"
#ifdef LIESPLINE_PYTHON_FIT
#include "fit.hpp"
#endif

PYBIND11_MODULE(_core, m) {
  m.doc() = "liespline: uniform cumulative B-splines on Lie groups (SO(3), SE(3), R^3 x SO(3), R^n) with "
            "vectorised evaluation and analytic Jacobians.";
  m.attr("__version__") = LIESPLINE_VERSION;
  liespline::python::register_exceptions(m);
  liespline::python::bind_splines(m);
  liespline::python::bind_readers(m);
#ifdef LIESPLINE_PYTHON_FIT
  liespline::python::bind_fit(m);
#endif
}
