#pragma once
// The pieces every evaluation loop of the module is made of: the runtime → compile-time
// dispatch, the parallel loop, and the writers of one sample's values into the numpy buffers of
// an EvaluationPlan (row-major, as numpy lays arrays out). Used by spline_model.hpp (value loops)
// and jacobian_loops.hpp (Jacobian loops). Nothing here allocates per sample: samples are
// fixed-size Eigen types on the stack.

#include <algorithm>
#include <array>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "any_spline.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "liespline/spline/split_spline.hpp"
#include "liespline/spline/uniform_spline.hpp"

namespace liespline::python {

// ---------------------------------------------------------------------------------------------
// Runtime → compile-time dispatch

/// f.template operator()<n>() for a runtime n in [N, Last] (the caller has checked the range).
template <int N, int Last, class F>
decltype(auto) dispatch_int(int n, F&& f) {
  if constexpr (N == Last) {
    return f.template operator()<N>();
  } else {
    if (n == N) return f.template operator()<N>();
    return dispatch_int<N + 1, Last>(n, std::forward<F>(f));
  }
}

// ---------------------------------------------------------------------------------------------
// The parallel loop

/// body(i) for i in [begin, end). The one place the (large, fully inlined) loop body is
/// instantiated: kept out of line so that the serial and the threaded paths of parallel_for share
/// it rather than each inlining a copy (twice the compile time for nothing).
template <class Body>
[[gnu::noinline]] void run_range(const Body& body, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) body(i);
}

/// body(i) for i in [0, count), split into `threads` contiguous chunks; the calling thread takes
/// the first. An exception of any chunk is rethrown after every thread has joined.
template <class Body>
void parallel_for(std::size_t count, int threads, const Body& body) {
  const std::size_t workers = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), 1,
                                                      std::max<std::size_t>(count, 1));
  if (workers == 1) {
    run_range(body, 0, count);
    return;
  }
  std::vector<std::exception_ptr> errors(workers);
  const auto chunk = [&](std::size_t w) {
    try {
      run_range(body, count * w / workers, count * (w + 1) / workers);
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  std::size_t started = 1;
  try {
    for (; started < workers; ++started) pool.emplace_back(chunk, started);
  } catch (const std::system_error&) {
    // No more threads to be had: the remaining chunks run here.
  }
  for (std::size_t w = started; w < workers; ++w) chunk(w);
  chunk(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

// ---------------------------------------------------------------------------------------------
// Writing one sample's values

template <class Matrix>
void write_row_major(double* dst, int row_stride, const Matrix& m) {
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) dst[r * row_stride + c] = m(r, c);
  }
}

/// Sample i of a (M, size) value buffer, computed only if the buffer was requested.
template <class Compute>
void put(double* buffer, std::size_t i, const Compute& compute) {
  if (buffer == nullptr) return;
  using Plain = typename std::decay_t<decltype(compute())>::PlainObject;
  const Plain v = compute();
  write_row_major(buffer + i * Plain::SizeAtCompileTime, Plain::ColsAtCompileTime, v);
}

/// The value and its first three derivatives, into four named buffers.
template <class Value, class Tangent>
void put_series(const std::array<Quantity, 4>& names, const OutputBuffers& out, std::size_t i, const Value& x,
                const Tangent& d1, const Tangent& d2, const Tangent& d3) {
  put(out.value(names[0]), i, [&] { return x; });
  put(out.value(names[1]), i, [&] { return d1; });
  put(out.value(names[2]), i, [&] { return d2; });
  put(out.value(names[3]), i, [&] { return d3; });
}

inline void put_rotational(const SO3d& R, const Eigen::Vector3d& w, const Eigen::Vector3d& dw,
                           const Eigen::Vector3d& ddw, const OutputBuffers& out, std::size_t i) {
  put_series({Quantity::kQuaternion, Quantity::kAngularVelocity, Quantity::kAngularAcceleration,
              Quantity::kAngularJerk},
             out, i, R.parameters(), w, dw, ddw);
  put(out.value(Quantity::kRotationMatrix), i, [&] { return R.matrix(); });
  put(out.value(Quantity::kWorldAngularVelocity), i, [&] { return R.act(w); });
}

template <class PoseSample>
void put_pose(const PoseSample& s, const EvaluationPlan& plan, std::size_t i) {
  const PoseKinematics<double> k = pose_kinematics(s);
  put_rotational(k.rotation, k.body_angular_velocity, k.body_angular_acceleration, k.body_angular_jerk,
                 plan.out, i);
  put_series({Quantity::kTranslation, Quantity::kLinearVelocity, Quantity::kLinearAcceleration,
              Quantity::kLinearJerk},
             plan.out, i, k.position, k.world_linear_velocity, k.world_linear_acceleration,
             k.world_linear_jerk);
  put(plan.out.value(Quantity::kBodyLinearVelocity), i, [&] { return k.body_linear_velocity(); });
  put(plan.out.value(Quantity::kSpecificForce), i, [&] { return k.specific_force(plan.gravity); });
}

template <int D>
void write_values(const SplineSample<SO3d, D>& s, const EvaluationPlan& plan, std::size_t i) {
  put_rotational(s.value, s.body_velocity, s.body_acceleration, s.body_jerk, plan.out, i);
}

/// The first n entries of v as sample i of a (M, n) buffer.
template <class Vector>
void put_prefix(double* buffer, std::size_t i, int n, const Vector& v) {
  if (buffer == nullptr) return;
  for (int c = 0; c < n; ++c) buffer[i * static_cast<std::size_t>(n) + c] = v[c];
}

/// R^n, n = out.rn_dim ≤ W: the spline may be a zero-padded R^W one (see SplineTraits below).
template <int D, int W>
void write_values(const SplineSample<Rnd<W>, D>& s, const EvaluationPlan& plan, std::size_t i) {
  const OutputBuffers& out = plan.out;
  put_prefix(out.value(Quantity::kValue), i, out.rn_dim, s.value.vector());
  put_prefix(out.value(Quantity::kVelocity), i, out.rn_dim, s.body_velocity);
  put_prefix(out.value(Quantity::kAcceleration), i, out.rn_dim, s.body_acceleration);
  put_prefix(out.value(Quantity::kJerk), i, out.rn_dim, s.body_jerk);
}

template <int D>
void write_values(const SplineSample<SE3d, D>& s, const EvaluationPlan& plan, std::size_t i) {
  put_pose(s, plan, i);
  const OutputBuffers& out = plan.out;
  put(out.value(Quantity::kBodyTwist), i, [&] { return s.body_velocity; });
  put(out.value(Quantity::kBodyTwistDerivative), i, [&] { return s.body_acceleration; });
  put(out.value(Quantity::kBodyTwistSecondDerivative), i, [&] { return s.body_jerk; });
}

template <int D>
void write_values(const SplitSample<D>& s, const EvaluationPlan& plan, std::size_t i) {
  put_pose(s, plan, i);
}

}  // namespace liespline::python
