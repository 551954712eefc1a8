// Spline files round-trip exactly: every loadable type (all groups × orders 2..8, Rn dims 1..6)
// is saved, loaded through its concrete type and through the runtime dispatch, and compared bit
// for bit; saving the loaded spline reproduces the text.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <typeindex>
#include <typeinfo>
#include <utility>

#include <gtest/gtest.h>

#include "liespline/io/spline_io.hpp"
#include "liespline/io/visit_spline.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline {
namespace {

using io::SplineDescription;

template <class Spline>
struct RandomSpline;

template <LieGroup G, int K>
struct RandomSpline<UniformSpline<G, K>> {
  static UniformSpline<G, K> make(std::mt19937& rng, TimeNs t0, TimeNs dt) {
    std::vector<G> points;
    for (int m = 0; m < K + 3; ++m) points.push_back(test::random_element<G>(rng, 1.5));
    return {t0, dt, points};
  }
};

template <int K>
struct RandomSpline<SplitSpline<K>> {
  static SplitSpline<K> make(std::mt19937& rng, TimeNs t0, TimeNs dt) {
    std::vector<SO3d> rotations;
    std::vector<Eigen::Vector3d> positions;
    for (int m = 0; m < K + 3; ++m) {
      rotations.push_back(test::random_element<SO3d>(rng, 1.5));
      positions.push_back(test::random_vector<Eigen::Vector3d>(rng, 50.0));
    }
    return {t0, dt, rotations, positions};
  }
};

// Bitwise equality of times and control points (== on doubles; NaN cannot occur here).
void expect_identical(const SplineDescription& a, const SplineDescription& b) {
  EXPECT_EQ(a.group, b.group);
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.t0_ns, b.t0_ns);
  EXPECT_EQ(a.dt_ns, b.dt_ns);
  ASSERT_EQ(a.control_points.size(), b.control_points.size());
  for (std::size_t m = 0; m < a.control_points.size(); ++m) {
    EXPECT_TRUE(a.control_points[m] == b.control_points[m])
        << "control point " << m << ":\n" << a.control_points[m].transpose() << "\nvs\n"
        << b.control_points[m].transpose();
  }
}

template <class Sample>
Eigen::VectorXd jerk(const Sample& s) {
  if constexpr (requires { s.body_jerk; }) {
    return s.body_jerk;
  } else {  // SplitSample
    Eigen::VectorXd j(6);
    j << s.rotation.body_jerk, s.position.body_jerk;
    return j;
  }
}

template <class Spline>
std::string type_label() {
  using Traits = io::SplineFileTraits<Spline>;
  return std::string(io::group_name(Traits::group)) + " dim " + std::to_string(Traits::dim) + " order " +
         std::to_string(Traits::order);
}

template <class... Splines, class F>
void for_each_type(io::SplineTypeList<Splines...>, F&& f) {
  (f(std::type_identity<Splines>{}), ...);
}

TEST(SplineIoRoundTrip, EveryLoadableTypeIsExactThroughTextAndDispatch) {
  std::mt19937 rng(20200614);
  std::uniform_int_distribution<TimeNs> t0_dist(-4'000'000'000'000'000'000, 4'000'000'000'000'000'000);
  std::uniform_int_distribution<TimeNs> dt_dist(1, 2'000'000'000);
  // One visitor type for every iteration: a visitor per Spline would instantiate the whole
  // dispatch once per type (quadratic compile time).
  const auto describe_visited = [](const auto& visited) {
    return std::pair{std::type_index(typeid(visited)), io::describe_spline(visited)};
  };
  int types = 0;
  for_each_type(io::LoadableSplines{}, [&]<class Spline>(std::type_identity<Spline>) {
    SCOPED_TRACE(type_label<Spline>());
    ++types;
    const Spline original = RandomSpline<Spline>::make(rng, t0_dist(rng), dt_dist(rng));
    const std::string text = io::spline_to_json(original);

    const Spline loaded = io::spline_from_json<Spline>(text);
    expect_identical(io::describe_spline(original), io::describe_spline(loaded));
    EXPECT_EQ(io::spline_to_json(loaded), text);
    // Identical control points give identical evaluations (the cached increments match too).
    const TimeNs t = original.t_min_ns() + (original.t_max_ns() - original.t_min_ns()) / 3;
    EXPECT_TRUE(jerk(original.template evaluate<kJerk>(t)) == jerk(loaded.template evaluate<kJerk>(t)));

    const auto [visited_type, visited] = io::visit_spline(io::parse_spline_description(text), describe_visited);
    EXPECT_EQ(visited_type, std::type_index(typeid(Spline)));
    expect_identical(io::describe_spline(original), visited);
  });
  // 7 orders × (SO3, SE3, R3xSO3 and Rn dims 1..6).
  EXPECT_EQ(types, (io::kMaxLoadableOrder - io::kMinLoadableOrder + 1) *
                       (3 + io::kMaxLoadableRnDim - io::kMinLoadableRnDim + 1));
}

TEST(SplineIoRoundTrip, ExtremeDoublesAndTimesAreExact) {
  // Subnormals, signed zero, the largest double, values without a short decimal form.
  const std::vector<R3d> points = {
      R3d(Eigen::Vector3d(std::numeric_limits<double>::denorm_min(), -0.0, 0.1)),
      R3d(Eigen::Vector3d(std::numeric_limits<double>::max(), -std::numeric_limits<double>::min(), 1.0 / 3.0)),
      R3d(Eigen::Vector3d(-1e-300, 123456789.123456789, std::nextafter(1.0, 2.0))),
      R3d(Eigen::Vector3d(0.0, 2.5e15, -7.0))};
  const TimeNs t0 = std::numeric_limits<TimeNs>::min() + 1;  // no double holds this exactly
  const TimeNs dt = 4'611'686'018'427'387'903;               // t_max = t0 + 2·dt stays in int64
  const UniformSpline<R3d, 3> original(t0, dt, points);
  const auto loaded = io::spline_from_json<UniformSpline<R3d, 3>>(io::spline_to_json(original));
  expect_identical(io::describe_spline(original), io::describe_spline(loaded));
  EXPECT_TRUE(std::signbit(loaded.control_point(0).vector().y()));
  EXPECT_EQ(loaded.t_max_ns(), original.t_max_ns());
}

TEST(SplineIoRoundTrip, FilesRoundTripAndLeaveNoTemporary) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "liespline_io_roundtrip";
  std::filesystem::create_directories(dir);
  std::mt19937 rng(7);
  const auto se3 = RandomSpline<UniformSpline<SE3d, 4>>::make(rng, 1'700'000'000'000'000'000, 50'000'000);
  const auto split = RandomSpline<SplitSpline<6>>::make(rng, -5, 3);
  io::save_spline(se3, dir / "se3.json");
  io::save_spline(split, dir / "split.json");
  expect_identical(io::describe_spline(se3),
                   io::describe_spline(io::load_spline<UniformSpline<SE3d, 4>>(dir / "se3.json")));
  expect_identical(io::describe_spline(split), io::describe_spline(io::load_spline<SplitSpline<6>>(dir / "split.json")));
  EXPECT_FALSE(std::filesystem::exists(dir / "se3.json.tmp"));
  // The description read from a file names it in messages.
  EXPECT_EQ(io::read_spline_description(dir / "se3.json").source, (dir / "se3.json").string());
  std::filesystem::remove_all(dir);
}

TEST(SplineIoRoundTrip, OrdersBeyondTheDispatchLoadThroughTheConcreteType) {
  std::mt19937 rng(3);
  const auto original = RandomSpline<UniformSpline<SO3d, 10>>::make(rng, 0, 1000);
  const auto loaded = io::spline_from_json<UniformSpline<SO3d, 10>>(io::spline_to_json(original));
  expect_identical(io::describe_spline(original), io::describe_spline(loaded));
}

}  // namespace
}  // namespace liespline
