// The README's C++ example ("Using the library from C++"), built against the installed package:
// a cubic SO(3) spline evaluated with body derivatives, saved, loaded back by type and at run
// time. Exits non-zero if anything differs.
//
//   liespline_consumer FILE.json

#include <cstdlib>
#include <iostream>
#include <vector>

#include <liespline/io/spline_io.hpp>
#include <liespline/io/visit_spline.hpp>
#include <liespline/liespline.hpp>

using namespace liespline;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: liespline_consumer FILE.json\n";
    return 2;
  }
  // A cubic SO(3) spline, knots every 0.1 s, evaluated with body derivatives up to jerk.
  std::vector<SO3d> rotations;
  for (int i = 0; i < 6; ++i) rotations.push_back(SO3d::exp(Eigen::Vector3d(0.1 * i, 0.2, -0.1 * i)));
  UniformSpline<SO3d, 4> spline(/*t0_ns=*/0, /*dt_ns=*/100'000'000, rotations);  // valid on [0, 0.3 s]
  const auto s = spline.evaluate<kJerk>(150'000'000);  // s.value, s.body_velocity, s.body_acceleration, s.body_jerk

  io::save_spline(spline, argv[1]);
  auto same = io::load_spline<UniformSpline<SO3d, 4>>(argv[1]);

  // A file whose group and order are known only at run time:
  // loaded is UniformSpline<G, K> or SplitSpline<K> (whose samples hold .rotation and .position).
  std::size_t points = 0;
  io::visit_spline(io::read_spline_description(argv[1]), [&](const auto& loaded) {
    std::cout << loaded.num_control_points() << " control points on [" << loaded.t_min_ns() << ", "
              << loaded.t_max_ns() << "] ns\n";
    points = loaded.num_control_points();
  });

  const auto again = same.evaluate<kJerk>(150'000'000);
  std::cout << "body angular velocity at 0.15 s: " << s.body_velocity.transpose() << " rad/s\n";
  const bool ok = points == 6 && again.value.parameters() == s.value.parameters() &&
                  again.body_velocity == s.body_velocity && again.body_jerk == s.body_jerk;
  std::cout << (ok ? "round trip exact\n" : "round trip differs\n");
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
