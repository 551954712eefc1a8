#pragma once
// Shared fixtures of the residual tests: segment locations, weights, model lists.

#include <random>
#include <type_traits>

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

// LIESPLINE_TEST_FEWER_ORDERS (CMake option of the same name; scripts/test sets it for the
// sanitizer suite): the typed residual tests take each pose model at the one order that also has
// the autodiff twin. The other orders are the same template code with another K; the Release suite
// checks their numbers, while under the sanitizers each costs about a minute of compile time.
#ifdef LIESPLINE_TEST_FEWER_ORDERS
using PoseModels = ::testing::Types<SplitPoseModel<4>, SE3PoseModel<6>>;
#else
using PoseModels = ::testing::Types<SplitPoseModel<4>, SplitPoseModel<5>, SplitPoseModel<6>, SE3PoseModel<4>,
                                    SE3PoseModel<5>, SE3PoseModel<6>>;
#endif

/// Which residuals of the typed tests are also compared with an autodiff twin: every order is
/// checked against central differences on the manifold, the twin at one order per pose model
/// (split K = 4, the fitter's default; SE(3) K = 6, the widest Jets). The twin is the same template
/// for every K, while its Jet instantiations were most of the compile time of test_residuals and
/// test_imu_residuals (208 s and 154 s at -O2, more under the sanitizers, for 80 and 30 of them).
/// With LIESPLINE_TEST_FEWER_ORDERS (the sanitizer suite) there is no twin at all: its Jet
/// arithmetic is what the scalar_types label stands for (scripts/test), and it was still two
/// thirds of these files' compile time there (143 s and 96 s for the two models).
#ifdef LIESPLINE_TEST_FEWER_ORDERS
inline constexpr bool kAutodiffTwins = false;
#else
inline constexpr bool kAutodiffTwins = true;
#endif
template <class Model>
inline constexpr Autodiff autodiff_twin_for =
    kAutodiffTwins && Model::order == (std::is_same_v<Model, SplitPoseModel<Model::order>> ? 4 : 6) ? Autodiff::kDynamic
                                                                                                  : Autodiff::kNone;
static_assert(!kAutodiffTwins || (autodiff_twin_for<SplitPoseModel<4>> == Autodiff::kDynamic &&
                                  autodiff_twin_for<SE3PoseModel<6>> == Autodiff::kDynamic));
static_assert(autodiff_twin_for<SplitPoseModel<6>> == Autodiff::kNone && autodiff_twin_for<SE3PoseModel<4>> == Autodiff::kNone);

inline constexpr ResidualOptions kTimeOffset{.estimate_time_offset = true};

}  // namespace liespline::test
