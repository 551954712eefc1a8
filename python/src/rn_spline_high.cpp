// R^n splines of dims 4 … 6, orders 2 … 8, as zero-padded R^6 splines.
#include "spline_model.hpp"

namespace liespline::python {

template SplinePtr make_uniform_spline<Rnd<6>>(const io::SplineDescription&, Origin);

}  // namespace liespline::python
