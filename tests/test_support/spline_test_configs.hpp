#pragma once
// The spline evaluation tests' configurations and trajectories (test_spline*.cpp,
// test_pose_splines.cpp): (group, order) pairs as typed-test parameters, and random control
// points of two kinds, large relative motion (increment angles in [1.5, 3] rad, translations up
// to 3 m) and near-identity motion (1e-6), with fixed seeds.

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/liespline.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline::test {

// ---------------------------------------------------------------------------------------------
// Configurations: a group and an order, as typed-test parameters.

template <class G, int K>
struct Config {
  using Group = G;
  static constexpr int order = K;
};

template <class G, int First, class Offsets>
struct OrderRangeImpl;
template <class G, int First, int... Offset>
struct OrderRangeImpl<G, First, std::integer_sequence<int, Offset...>> {
  using type = std::tuple<Config<G, First + Offset>...>;
};
/// std::tuple<Config<G, First>, …, Config<G, Last>>.
template <class G, int First, int Last>
using OrderRange =
    typename OrderRangeImpl<G, First, std::make_integer_sequence<int, Last - First + 1>>::type;

template <class Tuple>
struct AsTestTypes;
template <class... T>
struct AsTestTypes<std::tuple<T...>> {
  using type = ::testing::Types<T...>;
};
template <class... Tuples>
using TestTypesOf =
    typename AsTestTypes<decltype(std::tuple_cat(std::declval<Tuples>()...))>::type;

using R2d = Rnd<2>;
#ifdef LIESPLINE_TEST_FEWER_ORDERS  // the lowest and highest order per group (tests/CMakeLists.txt)
template <class G, int First, int Last>
using OrderEnds = std::tuple<Config<G, First>, Config<G, Last>>;
using LieConfigs = TestTypesOf<OrderEnds<SO3d, 2, 8>, OrderEnds<SE3d, 3, 6>>;
using AllConfigs =
    TestTypesOf<OrderEnds<SO3d, 2, 8>, OrderEnds<SE3d, 3, 6>, OrderEnds<R3d, 3, 6>, std::tuple<Config<R2d, 4>>>;
using VectorConfigs = TestTypesOf<OrderEnds<R3d, 2, 6>, std::tuple<Config<R2d, 4>>>;
#else
using LieConfigs = TestTypesOf<OrderRange<SO3d, 2, 8>, OrderRange<SE3d, 3, 6>>;
using AllConfigs = TestTypesOf<OrderRange<SO3d, 2, 8>, OrderRange<SE3d, 3, 6>,
                               OrderRange<R3d, 3, 6>, OrderRange<R2d, 3, 6>>;
using VectorConfigs = TestTypesOf<OrderRange<R3d, 2, 6>, OrderRange<R2d, 3, 6>>;
#endif

// ---------------------------------------------------------------------------------------------
// Random trajectories.

enum class Motion { kLarge, kNearIdentity };
inline constexpr std::array<Motion, 2> kMotions = {Motion::kLarge, Motion::kNearIdentity};
inline constexpr double increment_size(Motion m) { return m == Motion::kLarge ? 3.0 : 1e-6; }

inline constexpr TimeNs kT0 = 1'000'000'007;  // deliberately not a multiple of Δt
inline constexpr TimeNs kDt = 200'000'000;    // 0.2 s: derivatives carry visible factors 1/Δtⁿ = 5ⁿ
inline constexpr double kDtSeconds = 0.2;

/// A relative motion of the given size: rotation angle uniform in [size/2, size], translation
/// (or R^n vector) entries uniform in [−size, size].
template <LieGroup G>
G random_increment(std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> angle(0.5 * size, size);
  if constexpr (std::is_same_v<G, SO3d>) {
    return test::random_rotation(rng, angle(rng));
  } else if constexpr (std::is_same_v<G, SE3d>) {
    const SO3d R = test::random_rotation(rng, angle(rng));
    return SE3d(R, test::random_vector<Eigen::Vector3d>(rng, size));
  } else {
    return G(test::random_vector<typename G::Tangent>(rng, size));
  }
}

/// N control points: a random start, then random increments X_{m+1} = X_m·Δ_m.
template <LieGroup G>
std::vector<G> random_control_points(std::uint32_t seed, Motion motion, int n) {
  std::mt19937 rng(seed);
  std::vector<G> points{test::random_element<G>(rng, 1.0)};
  for (int m = 1; m < n; ++m)
    points.push_back(points.back() * random_increment<G>(rng, increment_size(motion)));
  return points;
}

template <LieGroup G, int K>
UniformSpline<G, K> random_spline(std::uint32_t seed, Motion motion, int extra_points = 3) {
  return UniformSpline<G, K>(kT0, kDt, random_control_points<G>(seed, motion, K + extra_points));
}

template <int K>
SplitSpline<K> random_split_spline(std::uint32_t seed, Motion motion) {
  std::vector<Eigen::Vector3d> positions;
  for (const R3d& p : random_control_points<R3d>(seed + 1, motion, K + 3)) positions.push_back(p.vector());
  return SplitSpline<K>(kT0, kDt, random_control_points<SO3d>(seed, motion, K + 3), positions);
}

/// Two times strictly inside every segment (u in [0.05, 0.95]), so that a finite difference of
/// half-width h ≪ 0.05 Δt never straddles a knot, where the derivative of order K−1 jumps.
inline std::vector<TimeNs> interior_times(std::size_t num_segments, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::vector<TimeNs> times;
  for (std::size_t i = 0; i < num_segments; ++i)
    for (int r = 0; r < 2; ++r)
      times.push_back(kT0 + static_cast<TimeNs>(i) * kDt + static_cast<TimeNs>(std::llround(u(rng) * kDt)));
  return times;
}

}  // namespace liespline::test
