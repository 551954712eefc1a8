// SO(3) splines of orders 2 … 8 (one translation unit per group: the builds parallelise).
#include "spline_model.hpp"

namespace liespline::python {

template SplinePtr make_uniform_spline<SO3d>(const io::SplineDescription&, Origin);

}  // namespace liespline::python
