// Jacobian loops of SO(3) splines, orders 2 … 8 (jacobian_loops.hpp).
#include "jacobian_loops.hpp"

namespace liespline::python {

template JacobianLoop uniform_jacobian_loop<SO3d>(int);

}  // namespace liespline::python
