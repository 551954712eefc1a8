// The spline API: bad input raises the typed exception with a message that names the offending
// value and the valid range; sliding windows keep t0 and the values consistent; set_control_point
// keeps the cached increments consistent; the Seconds convenience overloads agree with int64 ns.

#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/liespline.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline {
namespace {

constexpr TimeNs kT0 = -300'000'011;  // negative and not a multiple of Δt
constexpr TimeNs kDt = 50'000'000;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Runs `f`, expects exception E, and that its message contains every fragment.
template <class E>
void expect_throw_naming(const std::function<void()>& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no exception thrown";
  } catch (const E& e) {
    const std::string message = e.what();
    for (const std::string& fragment : fragments)
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message \"" << message << "\" does not mention \"" << fragment << "\"";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

/// A number as the messages print it (17 significant digits).
std::string format_like_message(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

template <LieGroup G>
std::vector<G> random_points(std::uint32_t seed, int n) {
  std::mt19937 rng(seed);
  std::vector<G> points;
  for (int m = 0; m < n; ++m) points.push_back(test::random_element<G>(rng, 1.0));
  return points;
}

/// Every derivative up to jerk, bit for bit: the same code on the same inputs.
template <LieGroup G>
void expect_same_sample(const SplineSample<G, kJerk>& a, const SplineSample<G, kJerk>& b, TimeNs t) {
  EXPECT_EQ(a.value.parameters(), b.value.parameters()) << "at t = " << t;
  EXPECT_EQ(a.body_velocity, b.body_velocity) << "at t = " << t;
  EXPECT_EQ(a.body_acceleration, b.body_acceleration) << "at t = " << t;
  EXPECT_EQ(a.body_jerk, b.body_jerk) << "at t = " << t;
}

/// Times in [from, to]: both ends, every knot-adjacent nanosecond and a few interior ones.
std::vector<TimeNs> times_between(TimeNs from, TimeNs to) {
  std::vector<TimeNs> times{from, to};
  for (TimeNs t = from; t < to; t += kDt / 3) times.push_back(t);
  for (TimeNs knot = from + kDt; knot < to; knot += kDt) {
    times.push_back(knot - 1);
    times.push_back(knot);
  }
  return times;
}

/// a and b agree on [from, to]. A time that is the right end of one spline only is evaluated
/// there as the limit from the left but in the other as the start of the next segment, where
/// derivatives of order ≥ K−1 jump: that end is compared only if it is both splines' t_max.
template <class Spline>
void expect_same_on(const Spline& a, const Spline& b, TimeNs from, TimeNs to) {
  const bool shared_end = a.t_max_ns() == to && b.t_max_ns() == to;
  for (TimeNs t : times_between(from, shared_end ? to : to - 1))
    expect_same_sample(a.template evaluate<kJerk>(t), b.template evaluate<kJerk>(t), t);
}

template <class G, int K>
struct Config {
  using Group = G;
  static constexpr int order = K;
};
using Configs = ::testing::Types<Config<SO3d, 2>, Config<SO3d, 4>, Config<SE3d, 5>, Config<R3d, 3>,
                                 Config<Rnd<2>, 6>>;

template <class C>
class SplineApi : public ::testing::Test {
 protected:
  using G = typename C::Group;
  static constexpr int K = C::order;
  using Spline = UniformSpline<G, K>;
  static constexpr int kPoints = K + 4;
  std::vector<G> points_ = random_points<G>(42 + K, kPoints);
  Spline spline_{kT0, kDt, points_};
};
TYPED_TEST_SUITE(SplineApi, Configs);

TYPED_TEST(SplineApi, TimeOutsideTheIntervalThrowsOutOfRange) {
  const auto& s = this->spline_;
  EXPECT_EQ(s.t_min_ns(), kT0);
  EXPECT_EQ(s.t_max_ns(), kT0 + static_cast<TimeNs>(this->kPoints - this->K + 1) * kDt);
  for (TimeNs t : {s.t_min_ns() - 1, s.t_max_ns() + 1, std::numeric_limits<TimeNs>::min(),
                   std::numeric_limits<TimeNs>::max()}) {
    try {
      s.template evaluate<kJerk>(t);
      ADD_FAILURE() << "no exception at t = " << t;
    } catch (const OutOfRange& e) {
      EXPECT_EQ(e.time_ns(), t);
      EXPECT_EQ(e.t_min_ns(), s.t_min_ns());
      EXPECT_EQ(e.t_max_ns(), s.t_max_ns());
      const std::string message = e.what();
      for (TimeNs named : {t, s.t_min_ns(), s.t_max_ns()})
        EXPECT_NE(message.find(std::to_string(named)), std::string::npos) << message;
    }
    expect_throw_naming<OutOfRange>([&] { s.segment(t); }, {std::to_string(t)});
  }
  EXPECT_NO_THROW(s.value(s.t_min_ns()));
  EXPECT_NO_THROW(s.value(s.t_max_ns()));
}

TYPED_TEST(SplineApi, ConstructionRejectsBadKnotsAndTooFewPoints) {
  using Spline = typename TestFixture::Spline;
  constexpr int K = TestFixture::K;
  const auto points = this->points_;
  for (TimeNs dt : {TimeNs{0}, TimeNs{-5}}) {
    expect_throw_naming<InvalidArgument>([&] { Spline(kT0, dt, points); },
                                         {"dt = " + std::to_string(dt) + " ns", "> 0"});
  }
  const std::vector<typename TestFixture::G> too_few(points.begin(), points.begin() + (K - 1));
  expect_throw_naming<InvalidArgument>(
      [&] { Spline(kT0, kDt, too_few); },
      {"order " + std::to_string(K), "at least " + std::to_string(K), "got " + std::to_string(K - 1)});
  expect_throw_naming<InvalidArgument>([&] { Spline(kT0, kDt, {}); }, {"got 0"});
  // The interval end t0 + (N − K + 1)·Δt must fit in int64.
  expect_throw_naming<InvalidArgument>(
      [&] { Spline(std::numeric_limits<TimeNs>::max() - kDt, kDt, points); }, {"overflows int64"});
}

TYPED_TEST(SplineApi, SetControlPointRejectsIndexOutOfRange) {
  const std::size_t n = this->spline_.num_control_points();
  for (std::size_t m : {n, n + 7}) {
    expect_throw_naming<InvalidArgument>(
        [&] { this->spline_.set_control_point(m, this->points_[0]); },
        {"index " + std::to_string(m), "[0, " + std::to_string(n - 1) + "]"});
  }
}

TYPED_TEST(SplineApi, SetControlPointKeepsCachedIncrementsConsistent) {
  using Spline = typename TestFixture::Spline;
  using G = typename TestFixture::G;
  std::mt19937 rng(3);
  auto points = this->points_;
  for (std::size_t m : {std::size_t{0}, points.size() / 2, points.size() - 1}) {
    const G replacement = test::random_element<G>(rng, 1.0);
    this->spline_.set_control_point(m, replacement);
    points[m] = replacement;
    const Spline fresh(kT0, kDt, points);
    EXPECT_EQ(this->spline_.control_point(m).parameters(), replacement.parameters());
    expect_same_on(this->spline_, fresh, fresh.t_min_ns(), fresh.t_max_ns());
  }
}

TYPED_TEST(SplineApi, SlidingWindowKeepsKnotTimes) {
  using G = typename TestFixture::G;
  constexpr int K = TestFixture::K;
  const auto& original = this->spline_;
  std::mt19937 rng(4);
  const G extra = test::random_element<G>(rng, 1.0);

  auto front = original;
  front.push_front(extra);
  EXPECT_EQ(front.t0_ns(), original.t0_ns() - kDt);
  EXPECT_EQ(front.t_max_ns(), original.t_max_ns());
  EXPECT_EQ(front.num_control_points(), original.num_control_points() + 1);
  // Every old time keeps its K control points, so the whole old interval is unchanged.
  expect_same_on(front, original, original.t_min_ns(), original.t_max_ns());
  EXPECT_NO_THROW(front.value(front.t_min_ns()));

  auto back = original;
  back.push_back(extra);
  EXPECT_EQ(back.t0_ns(), original.t0_ns());
  EXPECT_EQ(back.t_max_ns(), original.t_max_ns() + kDt);
  expect_same_on(back, original, original.t_min_ns(), original.t_max_ns());

  auto popped_front = original;
  popped_front.pop_front();
  EXPECT_EQ(popped_front.t0_ns(), original.t0_ns() + kDt);
  EXPECT_EQ(popped_front.t_max_ns(), original.t_max_ns());
  expect_same_on(popped_front, original, popped_front.t_min_ns(), popped_front.t_max_ns());
  EXPECT_THROW(popped_front.value(original.t_min_ns()), OutOfRange);

  auto popped_back = original;
  popped_back.pop_back();
  EXPECT_EQ(popped_back.t0_ns(), original.t0_ns());
  EXPECT_EQ(popped_back.t_max_ns(), original.t_max_ns() - kDt);
  expect_same_on(popped_back, original, popped_back.t_min_ns(), popped_back.t_max_ns());

  // push_front then pop_front is the identity.
  front.pop_front();
  EXPECT_EQ(front.t0_ns(), original.t0_ns());
  expect_same_on(front, original, original.t_min_ns(), original.t_max_ns());

  // Down to K points, then no further.
  auto shrinking = original;
  while (shrinking.num_control_points() > static_cast<std::size_t>(K)) shrinking.pop_back();
  const std::string needs = "at least " + std::to_string(K);
  expect_throw_naming<InvalidArgument>([&] { shrinking.pop_back(); },
                                       {"pop_back", std::to_string(K - 1) + " control points", needs});
  expect_throw_naming<InvalidArgument>([&] { shrinking.pop_front(); },
                                       {"pop_front", std::to_string(K - 1) + " control points", needs});
  EXPECT_EQ(shrinking.num_control_points(), static_cast<std::size_t>(K));  // unchanged by the throws
}

TYPED_TEST(SplineApi, SecondsOverloadsAgreeWithNanoseconds) {
  using Spline = typename TestFixture::Spline;
  const Spline in_seconds(Seconds{ns_to_seconds(kT0)}, Seconds{ns_to_seconds(kDt)}, this->points_);
  EXPECT_EQ(in_seconds.t0_ns(), kT0);
  EXPECT_EQ(in_seconds.dt_ns(), kDt);
  for (double t : {ns_to_seconds(kT0), ns_to_seconds(kT0) + 0.0123456789, ns_to_seconds(this->spline_.t_max_ns())}) {
    expect_same_sample(in_seconds.template evaluate<kJerk>(Seconds{t}),
                       this->spline_.template evaluate<kJerk>(seconds_to_ns(t)), seconds_to_ns(t));
  }
  expect_throw_naming<InvalidArgument>([&] { this->spline_.template evaluate<kValue>(Seconds{kNaN}); }, {"nan"});
  expect_throw_naming<OutOfRange>([&] { this->spline_.template evaluate<kValue>(Seconds{1e6}); },
                                  {std::to_string(seconds_to_ns(1e6))});
}

// ----- control points that are not group elements -----

TEST(SplineControlPoints, NonUnitQuaternionIsRejected) {
  // Off by more than 1e-6 in norm: rejected, and the message shows the norm and the range.
  // The message prints the tolerance as written (1e-06), the norm with 17 digits.
  const std::string range = "norm in [1 - 1e-06, 1 + 1e-06]";
  for (double scale : {1.0 + 2e-6, 1.0 - 2e-6, 0.5, 0.0}) {
    const Eigen::Vector4d q = scale * Eigen::Vector4d(0.5, -0.5, 0.5, 0.5);
    const std::string norm = "has norm " + format_like_message(q.norm());
    expect_throw_naming<InvalidControlPoint>([&] { SO3d::from_parameters(q); }, {norm, range});
    Eigen::Matrix<double, 7, 1> p;
    p << q, 1.0, 2.0, 3.0;
    expect_throw_naming<InvalidControlPoint>([&] { SE3d::from_parameters(p); }, {norm, range});
  }
  // Within the tolerance it is accepted and normalised.
  const SO3d R = SO3d::from_parameters((1.0 + 5e-7) * Eigen::Vector4d(0.5, -0.5, 0.5, 0.5));
  EXPECT_NEAR(R.parameters().norm(), 1.0, 1e-15);
}

TEST(SplineControlPoints, NaNIsRejected) {
  expect_throw_naming<InvalidControlPoint>(
      [] { SO3d::from_parameters(Eigen::Vector4d(kNaN, 0.0, 0.0, 1.0)); }, {"nan"});
  Eigen::Matrix<double, 7, 1> p;
  p << 0.0, 0.0, 0.0, 1.0, 1.0, kNaN, 3.0;
  expect_throw_naming<InvalidControlPoint>([&] { SE3d::from_parameters(p); }, {"nan"});
  expect_throw_naming<InvalidControlPoint>([] { R3d(Eigen::Vector3d(1.0, kNaN, 0.0)); }, {"nan"});

  // Exp does not check its argument, so a NaN element can still be built; the spline rejects it
  // and names the control point and its value.
  std::vector<SO3d> rotations = random_points<SO3d>(9, 5);
  const SO3d nan_rotation = SO3d::exp(Eigen::Vector3d(kNaN, 0.0, 0.0));
  rotations[2] = nan_rotation;
  expect_throw_naming<InvalidControlPoint>([&] { UniformSpline<SO3d, 4>(kT0, kDt, rotations); },
                                           {"control point 2", "nan"});
  UniformSpline<SO3d, 4> spline(kT0, kDt, random_points<SO3d>(9, 5));
  expect_throw_naming<InvalidControlPoint>([&] { spline.set_control_point(1, nan_rotation); },
                                           {"control point 1", "nan"});
  expect_throw_naming<InvalidControlPoint>([&] { spline.push_back(nan_rotation); },
                                           {"control point 5", "nan"});
  expect_throw_naming<InvalidControlPoint>([&] { spline.push_front(nan_rotation); },
                                           {"control point 0", "nan"});
  EXPECT_EQ(spline.num_control_points(), 5u);  // the failed calls changed nothing

  std::vector<Eigen::Vector3d> positions(5, Eigen::Vector3d::Zero());
  positions[3].y() = kNaN;
  expect_throw_naming<InvalidControlPoint>(
      [&] { SplitSpline<4>(kT0, kDt, random_points<SO3d>(9, 5), positions); },
      {"control point 3", "nan"});
}

// ----- the split spline's window and its checks -----

TEST(SplitSplineApi, SlidingWindowAndMismatchedCounts) {
  const std::vector<SO3d> rotations = random_points<SO3d>(21, 7);
  std::vector<Eigen::Vector3d> positions;
  for (const R3d& p : random_points<R3d>(22, 7)) positions.push_back(p.vector());
  const SplitSpline<4> original(kT0, kDt, rotations, positions);

  auto front = original;
  front.push_front(rotations[3], positions[5]);
  EXPECT_EQ(front.t0_ns(), original.t0_ns() - kDt);
  auto back = original;
  back.push_back(rotations[1], positions[2]);
  EXPECT_EQ(back.t_max_ns(), original.t_max_ns() + kDt);
  // Up to 1 ns before the old t_max, which `back` evaluates as the start of its new segment.
  for (TimeNs t : times_between(original.t_min_ns(), original.t_max_ns() - 1)) {
    for (const SplitSpline<4>* changed : {&front, &back}) {
      const auto a = changed->evaluate<kJerk>(t);
      const auto b = original.evaluate<kJerk>(t);
      expect_same_sample(a.rotation, b.rotation, t);
      expect_same_sample(a.position, b.position, t);
    }
  }
  auto shrinking = original;
  for (int i = 0; i < 3; ++i) shrinking.pop_front();
  expect_throw_naming<InvalidArgument>([&] { shrinking.pop_back(); }, {"at least 4"});

  expect_throw_naming<InvalidArgument>(
      [&] {
        SplitSpline<4>(kT0, kDt, rotations, std::vector<Eigen::Vector3d>(positions.begin(), positions.end() - 1));
      },
      {"7 rotations", "6 positions"});
}

}  // namespace
}  // namespace liespline
