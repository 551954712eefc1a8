// Joint SE(3) splines of orders 2 … 8.
#include "spline_model.hpp"

namespace liespline::python {

template SplinePtr make_uniform_spline<SE3d>(const io::SplineDescription&, Origin);

}  // namespace liespline::python
