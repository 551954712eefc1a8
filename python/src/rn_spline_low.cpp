// R^n splines of dims 1 … 3, orders 2 … 8, as zero-padded R^3 splines (spline_model.hpp).
#include "spline_model.hpp"

namespace liespline::python {

template SplinePtr make_uniform_spline<Rnd<3>>(const io::SplineDescription&, Origin);

}  // namespace liespline::python
