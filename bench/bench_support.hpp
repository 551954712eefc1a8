#pragma once
// Shared fixtures for the benchmarks: random splines with fixed seeds and a cycle of random
// evaluation times, so that the branch predictor and caches see realistic access patterns.

#include <cstdint>
#include <random>
#include <vector>

#include "liespline/liespline.hpp"

namespace liespline::bench {

inline constexpr std::size_t kNumControlPoints = 100;
inline constexpr TimeNs kDt = 100'000'000;  // 0.1 s
inline constexpr std::size_t kNumTimes = 1024;

/// A random element: tangent components uniform in [−1, 1] (rotations up to ~1.7 rad apart).
template <LieGroup G>
G random_element(std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  typename G::Tangent x;
  for (int i = 0; i < G::DoF; ++i) x[i] = uniform(rng);
  return G::exp(x);
}

template <LieGroup G>
std::vector<G> random_control_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<G> points;
  for (std::size_t m = 0; m < n; ++m) points.push_back(random_element<G>(rng));
  return points;
}

template <LieGroup G, int K>
UniformSpline<G, K> random_spline(unsigned seed = 42) {
  return UniformSpline<G, K>(0, kDt, random_control_points<G>(kNumControlPoints, seed));
}

template <int K>
SplitSpline<K> random_split_spline(unsigned seed = 42) {
  std::vector<Eigen::Vector3d> positions;
  for (const auto& p : random_control_points<R3d>(kNumControlPoints, seed + 1)) positions.push_back(p.vector());
  return SplitSpline<K>(0, kDt, random_control_points<SO3d>(kNumControlPoints, seed), positions);
}

/// Random times in [t_min, t_max].
inline std::vector<TimeNs> random_times(TimeNs t_min, TimeNs t_max, unsigned seed = 7) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<TimeNs> uniform(t_min, t_max);
  std::vector<TimeNs> times(kNumTimes);
  for (auto& t : times) t = uniform(rng);
  return times;
}

}  // namespace liespline::bench
