// Jacobian loops of split R^3 × SO(3) splines, orders 2 … 8 (jacobian_loops.hpp).
#include "jacobian_loops.hpp"

namespace liespline::python {

JacobianLoop split_jacobian_loop(int order) { return jacobian_loop_of_order<SplitSpline>(order); }

}  // namespace liespline::python
