#pragma once
// Umbrella header of the liespline core (header-only, depends on Eigen alone).
#include "liespline/basis/basis_coefficients.hpp"
#include "liespline/basis/blending_matrix.hpp"
#include "liespline/core/errors.hpp"
#include "liespline/core/time.hpp"
#include "liespline/groups/lie_group.hpp"
#include "liespline/groups/rn.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "liespline/spline/segment_evaluation.hpp"
#include "liespline/spline/split_spline.hpp"
#include "liespline/spline/uniform_spline.hpp"
