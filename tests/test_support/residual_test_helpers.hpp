#pragma once
// Shared fixtures of the residual tests: segment locations, weights, model lists.

#include <random>

#include "liespline/optimisation/residuals/pose_models.hpp"
#include "liespline/optimisation/residuals/residual_options.hpp"
#include "liespline/optimisation/residuals/segment_location.hpp"
#include "liespline/optimisation/sqrt_information.hpp"
#include "test_support/cost_function_checks.hpp"

namespace liespline::test {

// A segment location inside the segment, Δt = 0.5 s.
inline SegmentLocation location(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.3, 0.95);  // every basis coefficient ≥ 0.3⁵/120
  return {3, u(rng), 2.0};
}

template <int N>
SqrtInformation<N> random_weight(std::mt19937& rng) {
  // Full (non-diagonal) weights exercise the order of W·J.
  return SqrtInformation<N>::Identity() + 0.3 * test::random_vector<Eigen::Matrix<double, N * N, 1>>(rng).reshaped(N, N);
}

template <class Residual>
void set_time_offset(Blocks& blocks, double tau) {
  blocks.values[Residual::kTimeOffsetBlock] = {tau};
}

using PoseModels = ::testing::Types<SplitPoseModel<4>, SplitPoseModel<5>, SplitPoseModel<6>, SE3PoseModel<4>,
                                    SE3PoseModel<5>, SE3PoseModel<6>>;

inline constexpr ResidualOptions kTimeOffset{.estimate_time_offset = true};

}  // namespace liespline::test
