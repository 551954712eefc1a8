// Writes the example splines of examples/data: a deterministic hand-held motion over 10 s
// (a person walking forward while the hand sways and turns), as one spline file per group.
//
//   generate_example_splines OUTPUT_DIR
//
// The control points sample smooth closed-form functions, so the files are reproducible; the
// CMake target `liespline_examples` regenerates examples/data.

#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "liespline/io/spline_io.hpp"

namespace {

using namespace liespline;

constexpr TimeNs kT0 = 1'700'000'000'000'000'000;  // a Unix-epoch time, as recorded by sensors
constexpr TimeNs kDt = 100'000'000;                 // 10 control points per second
constexpr int kSegments = 100;                      // 10 s

double wave(double amplitude, double hz, double phase, double t) {
  return amplitude * std::sin(2.0 * std::numbers::pi * hz * t + phase);
}

// Yaw sweeps slowly while walking; pitch and roll wobble with the hand; a faint 2 Hz tremor.
SO3d orientation(double t) {
  const double yaw = wave(0.6, 0.12, 0.0, t) + wave(0.15, 0.7, 0.3, t);
  const double pitch = wave(0.25, 0.31, 1.0, t) + wave(0.05, 1.9, 0.0, t);
  const double roll = wave(0.2, 0.45, 2.0, t) + wave(0.04, 2.3, 0.5, t);
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return SO3d(q.normalized());
}

// Walking at 0.6 m/s along x on a gently curving path, the hand at 1.4 m bobbing with the steps.
Eigen::Vector3d position(double t) {
  return {0.6 * t + wave(0.05, 0.9, 0.2, t), wave(0.4, 0.08, 0.0, t) + wave(0.03, 0.9, 1.7, t),
          1.4 + wave(0.1, 0.2, 0.4, t) + wave(0.03, 1.8, 0.0, t)};
}

// Control point m sits at the centre of its basis function's support, so the spline follows
// the sampled motion closely.
template <int K>
std::vector<double> control_point_times() {
  std::vector<double> times;
  for (int m = 0; m < kSegments + K - 1; ++m) times.push_back((m - 0.5 * (K - 1)) * ns_to_seconds(kDt));
  return times;
}

template <int K>
UniformSpline<SO3d, K> rotation_spline() {
  std::vector<SO3d> points;
  for (double t : control_point_times<K>()) points.push_back(orientation(t));
  return {kT0, kDt, points};
}

template <int K>
UniformSpline<SE3d, K> pose_spline() {
  std::vector<SE3d> points;
  for (double t : control_point_times<K>()) points.emplace_back(orientation(t), position(t));
  return {kT0, kDt, points};
}

template <int K>
SplitSpline<K> split_spline() {
  std::vector<SO3d> rotations;
  std::vector<Eigen::Vector3d> positions;
  for (double t : control_point_times<K>()) {
    rotations.push_back(orientation(t));
    positions.push_back(position(t));
  }
  return {kT0, kDt, rotations, positions};
}

template <int K>
UniformSpline<R3d, K> position_spline() {
  std::vector<R3d> points;
  for (double t : control_point_times<K>()) points.emplace_back(position(t));
  return {kT0, kDt, points};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: generate_example_splines OUTPUT_DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  try {
    std::filesystem::create_directories(dir);
    io::save_spline(rotation_spline<4>(), dir / "so3_handheld.json");
    io::save_spline(pose_spline<4>(), dir / "se3_handheld.json");
    io::save_spline(split_spline<4>(), dir / "r3xso3_handheld.json");
    io::save_spline(position_spline<6>(), dir / "r3_handheld.json");
  } catch (const std::exception& e) {
    std::cerr << "generate_example_splines: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
