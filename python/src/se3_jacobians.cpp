// Jacobian loops of joint SE(3) splines, orders 2 … 8 (jacobian_loops.hpp).
#include "jacobian_loops.hpp"

namespace liespline::python {

template JacobianLoop uniform_jacobian_loop<SE3d>(int);

}  // namespace liespline::python
