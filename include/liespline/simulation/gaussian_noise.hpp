#pragma once
// Seeded, reproducible Gaussian noise for simulations. The engine is std::mt19937_64, whose
// output sequence the C++ standard fixes; the normal deviates come from our own Box–Muller
// transform (std::normal_distribution is implementation-defined), so a seed gives the same
// numbers with every standard library (up to the last-bit accuracy of std::log/sin/cos).
//
// Each noise source of a simulation draws from its own stream, seeded by stream_seed(seed, tag),
// so that changing one source (e.g. the pose rate) leaves the others' numbers unchanged.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include <Eigen/Core>

namespace liespline::simulation {

/// SplitMix64 of seed + tag·golden ratio: well-mixed, distinct seeds for the streams of one run.
constexpr std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t tag) {
  std::uint64_t z = seed + (tag + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}

  /// Uniform on the open interval (0, 1): 53 random bits, offset by half a step.
  double uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }

  /// N(0, 1) by Box–Muller; the second deviate of each pair is kept for the next call.
  double standard_normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double radius = std::sqrt(-2.0 * std::log(uniform()));
    const double angle = 2.0 * std::numbers::pi * uniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

  /// Three independent N(0, σ²) deviates.
  Eigen::Vector3d vector3(double sigma) {
    const double x = standard_normal(), y = standard_normal(), z = standard_normal();
    return sigma * Eigen::Vector3d(x, y, z);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace liespline::simulation
