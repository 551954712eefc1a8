// Split R^3 × SO(3) splines of orders 2 … 8.
#include "spline_model.hpp"

namespace liespline::python {

SplinePtr make_split_spline(const io::SplineDescription& d, Origin origin) {
  return make_model_of_order<SplitSpline>(d, origin);
}

}  // namespace liespline::python
