// The C++ side of the Python binding benchmark (bench/bench_python.py runs the Python side; both
// from bench/run_python_benchmark.sh): value + body velocity + acceleration of an SO(3) k = 5
// spline at 10^6 timestamps, written into preallocated row-major buffers — what
// SO3Spline.evaluate(t_ns, derivatives=2) computes, as a C++ user would write the loop.
//
// The spline and the times are those of bench_python.py: control point m = Exp(r_m) with
// r_m = 0.8·sin(0.05·m + (0, 1, 2)), t0 = 0, Δt = 10 ms, 1004 control points (1000 segments), and
// t_i = t_min + ⌊i·(t_max − t_min)/(M − 1)⌋.

#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "liespline/groups/so3.hpp"
#include "liespline/spline/uniform_spline.hpp"

namespace {

using namespace liespline;

constexpr int kOrder = 5;
constexpr std::size_t kControlPoints = 1004;
constexpr std::int64_t kSamples = 1'000'000;

UniformSpline<SO3d, kOrder> make_spline() {
  std::vector<SO3d> points;
  for (std::size_t m = 0; m < kControlPoints; ++m) {
    const double a = 0.05 * static_cast<double>(m);
    points.push_back(SO3d::exp(0.8 * Eigen::Vector3d(std::sin(a), std::sin(a + 1.0), std::sin(a + 2.0))));
  }
  return UniformSpline<SO3d, kOrder>(0, 10'000'000, std::move(points));
}

std::vector<TimeNs> make_times(const UniformSpline<SO3d, kOrder>& spline) {
  std::vector<TimeNs> t(kSamples);
  const TimeNs range = spline.t_max_ns() - spline.t_min_ns();
  for (std::int64_t i = 0; i < kSamples; ++i) t[i] = spline.t_min_ns() + i * range / (kSamples - 1);
  return t;
}

void BM_SO3K5_ValueVelocityAcceleration_1e6(benchmark::State& state) {
  const auto spline = make_spline();
  const std::vector<TimeNs> times = make_times(spline);
  std::vector<double> quaternion(4 * kSamples), velocity(3 * kSamples), acceleration(3 * kSamples);
  for (auto _ : state) {
    for (std::size_t i = 0; i < times.size(); ++i) {
      const auto s = spline.evaluate<kAcceleration>(times[i]);
      const Eigen::Vector4d q = s.value.parameters();
      for (int c = 0; c < 4; ++c) quaternion[4 * i + c] = q[c];
      for (int c = 0; c < 3; ++c) velocity[3 * i + c] = s.body_velocity[c];
      for (int c = 0; c < 3; ++c) acceleration[3 * i + c] = s.body_acceleration[c];
    }
    benchmark::DoNotOptimize(quaternion.data());
    benchmark::DoNotOptimize(velocity.data());
    benchmark::DoNotOptimize(acceleration.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_SO3K5_ValueVelocityAcceleration_1e6)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
