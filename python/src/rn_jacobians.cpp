// Jacobian loops of the (zero-padded) R^3 and R^6 splines, orders 2 … 8 (jacobian_loops.hpp).
#include "jacobian_loops.hpp"

namespace liespline::python {

template JacobianLoop uniform_jacobian_loop<Rnd<3>>(int);
template JacobianLoop uniform_jacobian_loop<Rnd<6>>(int);

}  // namespace liespline::python
