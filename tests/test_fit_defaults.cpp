// fit_trajectory with its defaults on simulated recordings whose truth is known: the knots end at
// the data (no spline beyond the last measurement), too few measurements are an error, gaps are
// bridged, the automatic knot spacing is close to the best of a sweep (the oracle), and the IMU
// clock offset comes back within its posterior σ without ever raising the cost.
//
// The motion: the built-in hand-held walk (reference_trajectories.hpp) with a rotational shake of
// three sinusoids (2.3–3.7 Hz) scaled to a peak body rate of 2, 8 or 25 rad/s (±5 %), as a split spline
// with knots every 5 ms (the truth); motion capture at 1 mm / 1 mrad, an IMU with the ADIS16448's
// noise densities at its rate. "Defaults" means FitOptions{} plus the IMU noise, which a user
// passes as the sensor's yaml file: no knot spacing, no σ scaling, no prior (so the knot spacing
// is chosen from the data and the noise levels estimated, with 10 mm / 10 mrad for the poses as
// start values).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "liespline/io/spline_io.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "liespline/simulation/imu_simulator.hpp"
#include "liespline/simulation/pose_simulator.hpp"
#include "liespline/simulation/reference_trajectories.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "liespline/spline/split_spline.hpp"
#include "test_support/exception_message.hpp"

namespace liespline {
namespace {

using ::testing::HasSubstr;
using test::message_of;

#ifdef LIESPLINE_SHORT_FITS
// Sanitizer and unoptimised builds: the same checks on less data, and the oracle's sweep over the
// spacings around the ones chosen.
constexpr double kDurationS = 3.0;
const std::vector<TimeNs> kSweptSpacings{50'000'000, 25'000'000, 12'500'000};
#else
constexpr double kDurationS = 8.0;
const std::vector<TimeNs> kSweptSpacings{200'000'000, 100'000'000, 50'000'000, 25'000'000, 12'500'000};
#endif
constexpr TimeNs kTruthKnots = 5'000'000;

double peak_body_rate(const SplitSpline<4>& truth) {
  double peak = 0.0;
  for (TimeNs t = truth.t_min_ns(); t <= truth.t_max_ns(); t += 1'000'000) {
    peak = std::max(peak, pose_kinematics<kVelocity>(truth, t).body_angular_velocity.norm());
  }
  return peak;
}

/// The hand-held walk with a rotational shake of amplitude `amplitude` [rad] per axis.
SplitSpline<4> shaken_walk(double amplitude, double duration_s) {
  simulation::ReferenceTrajectoryOptions o;
  o.duration_s = duration_s;
  o.knot_spacing_ns = kTruthKnots;
  const SplitSpline<4> walk = simulation::reference_trajectory<4>(o);
  constexpr double kHz[3] = {2.3, 3.1, 3.7};
  std::vector<SO3d> rotations = walk.rotation_spline().control_points();
  std::vector<Eigen::Vector3d> positions;
  for (const R3d& p : walk.position_spline().control_points()) positions.push_back(p.vector());
  const double dt = ns_to_seconds(kTruthKnots);
  for (std::size_t m = 0; m < rotations.size(); ++m) {
    const double t = (static_cast<double>(m) - 1.0) * dt;  // the support centre, as the reference samples it
    Eigen::Vector3d shake;
    for (int a = 0; a < 3; ++a) shake[a] = amplitude * std::sin(2.0 * std::numbers::pi * kHz[a] * t + a);
    rotations[m] = rotations[m] * SO3d::exp(shake);
  }
  return SplitSpline<4>(walk.t0_ns(), walk.dt_ns(), std::move(rotations), positions);
}

/// The shaken walk whose peak body rate is peak_rate [rad/s] (to 5 %): the amplitude rescaled by
/// target/measured peak until it is.
SplitSpline<4> shaken_handheld(double peak_rate, double duration_s = kDurationS) {
  double amplitude = peak_rate / (2.0 * std::numbers::pi * 5.3);  // 5.3 Hz: the three rates' root sum of squares
  SplitSpline<4> truth = shaken_walk(amplitude, duration_s);
  for (int round = 0; round < 6; ++round) {
    const double peak = peak_body_rate(truth);
    if (std::abs(peak / peak_rate - 1.0) < 0.05) break;
    amplitude *= peak_rate / peak;
    truth = shaken_walk(amplitude, duration_s);
  }
  return truth;
}

struct Recording {
  FitInput input;
  io::ImuNoise noise;
};

Recording record(const SplitSpline<4>& truth, double pose_hz, double imu_hz, std::uint64_t seed) {
  simulation::PoseSimulationOptions poses;
  poses.rate_hz = pose_hz;
  poses.seed = seed;
  simulation::ImuSimulationOptions imu;
  imu.rate_hz = imu_hz;
  imu.seed = seed;
  imu.initial_gyroscope_bias = Eigen::Vector3d(0.01, -0.02, 0.015);
  imu.initial_accelerometer_bias = Eigen::Vector3d(0.1, -0.05, 0.08);
  imu.noise.gyroscope_random_walk = imu.noise.accelerometer_random_walk = 0.0;  // the fit's default: constant biases
  Recording r;
  r.input.poses = simulation::simulate_poses(truth, poses);
  r.input.imu = simulate_imu(truth, imu).measurements;
  const auto& n = imu.noise;
  r.noise = io::ImuNoise{n.gyroscope_noise_density, n.gyroscope_random_walk, n.accelerometer_noise_density,
                         n.accelerometer_random_walk, imu_hz, std::nullopt};
  return r;
}

FitOptions defaults_with(const io::ImuNoise& noise) {
  FitOptions options;
  options.imu = ImuFitOptions{.noise = noise};
  return options;
}

/// RMS position [m] and rotation [rad] error of the fit against the truth, every millisecond.
struct TruthError {
  double position = 0.0, rotation = 0.0;
};

TruthError error_against(const SplitSpline<4>& truth, const FitResult& fit) {
  const auto spline = io::spline_from_description<SplitSpline<4>>(fit.spline);
  double p = 0.0, r = 0.0;
  std::size_t n = 0;
  for (TimeNs t = spline.t_min_ns(); t <= spline.t_max_ns(); t += 1'000'000, ++n) {
    const auto a = pose_kinematics<kValue>(spline, t);
    const auto b = pose_kinematics<kValue>(truth, t);
    p += (a.position - b.position).squaredNorm();
    r += (b.rotation.inverse() * a.rotation).log().squaredNorm();
  }
  return {std::sqrt(p / static_cast<double>(n)), std::sqrt(r / static_cast<double>(n))};
}

const SensorResidualRms& residual(const FitReport& report, const std::string& sensor) {
  for (const SensorResidualRms& s : report.residual_rms) {
    if (s.sensor == sensor) return s;
  }
  throw std::runtime_error("no residuals of " + sensor);
}

// ---------------------------------------------------------------- interval ends
// The last knot is the last measurement (to 1 ns per segment), whatever the knot spacing: the
// spline has no stretch that no measurement constrains.
TEST(IntervalEnds, LastKnotIsTheLastMeasurement) {
  const SplitSpline<4> truth = shaken_handheld(2.0, 3.0);
  Recording r = record(truth, 100.0, 200.0, 3);
  // 1.234 s of poses: not a multiple of any of the spacings below.
  const TimeNs end = r.input.poses.front().t_ns + 1'234'000'000;
  std::erase_if(r.input.poses, [&](const PoseSample& p) { return p.t_ns > end; });
  for (const TimeNs spacing : {TimeNs{300'000'000}, TimeNs{100'000'000}, TimeNs{70'000'000}}) {
    FitOptions options;
    options.knot_spacing_ns = spacing;
    const FitResult fit = fit_trajectory({r.input.poses, {}}, options);
    const FitReport& report = fit.report;
    const auto segments = static_cast<TimeNs>(report.num_control_points) - 3;
    EXPECT_EQ(report.t_min_ns, r.input.poses.front().t_ns);
    EXPECT_GE(report.t_max_ns, r.input.poses.back().t_ns);
    EXPECT_LT(report.t_max_ns - r.input.poses.back().t_ns, segments) << "spacing " << spacing;
    EXPECT_LE(report.dt_ns, spacing);
    EXPECT_GT(report.dt_ns, spacing * (segments - 1) / segments);  // the fewest segments of at most `spacing`
    // No end flies off: the fitted speed at the end is that of the walk.
    const auto spline = io::spline_from_description<SplitSpline<4>>(fit.spline);
    const double speed = pose_kinematics<kVelocity>(spline, report.t_max_ns).world_linear_velocity.norm();
    EXPECT_LT(speed, 2.0) << "spacing " << spacing;
  }
}

TEST(IntervalEnds, TwoPosesAreTooFewForACubic) {
  const std::vector<PoseSample> poses{{0, SO3d(), Eigen::Vector3d::Zero()},
                                      {50'000'000, SO3d(), Eigen::Vector3d(0.1, 0.0, 0.0)}};
  const std::string message = message_of<InvalidArgument>([&] { fit_trajectory({poses, {}}, FitOptions{}); });
  EXPECT_THAT(message, HasSubstr("too few measurements"));
  EXPECT_THAT(message, HasSubstr("4 distinct times"));
  EXPECT_THAT(message, HasSubstr("there are 2"));
  // What the message suggests works: a smoothness prior determines the rest (here a straight line
  // at the poses' speed, 2 m/s).
  FitOptions options;
  options.smoothness = SmoothnessPrior{.derivative = 2};
  const FitResult fit = fit_trajectory({poses, {}}, options);
  const auto spline = io::spline_from_description<SplitSpline<4>>(fit.spline);
  EXPECT_NEAR(pose_kinematics<kVelocity>(spline, 25'000'000).world_linear_velocity.x(), 2.0, 0.05);
}

// ---------------------------------------------------------------- gaps
// Poses with a 0.5 s gap: refused without bridging (naming the gap), bridged by default, and the
// bridged fit stays near the truth inside the gap (a weak acceleration prior: at most the error of
// a straight-line-in-acceleration bridge of the walk over 0.5 s, a few cm).
TEST(Gaps, BridgedByDefaultWithADataDensity) {
  const SplitSpline<4> truth = shaken_handheld(2.0, 4.0);
  Recording r = record(truth, 100.0, 200.0, 4);
  const TimeNs gap_begin = r.input.poses.front().t_ns + 1'500'000'000, gap_end = gap_begin + 500'000'000;
  std::erase_if(r.input.poses, [&](const PoseSample& p) { return p.t_ns > gap_begin && p.t_ns < gap_end; });
  FitOptions options;
  options.knot_spacing_ns = 50'000'000;
  options.bridge_gaps = false;
  const std::string message = message_of<InvalidArgument>([&] { fit_trajectory({r.input.poses, {}}, options); });
  EXPECT_THAT(message, HasSubstr("has no measurement of its own"));
  EXPECT_THAT(message, HasSubstr("1 gap(s)"));
  EXPECT_THAT(message, HasSubstr("--smoothness acceleration"));

  options.bridge_gaps = true;
  const FitResult fit = fit_trajectory({r.input.poses, {}}, options);
  std::cout << format_report(fit.report);
  ASSERT_TRUE(fit.report.bridging_prior);
  EXPECT_EQ(fit.report.bridging_prior->derivative, 2);
  EXPECT_GT(fit.report.bridging_prior->position_density, 0.0);
  ASSERT_EQ(fit.report.gaps.size(), 1u);
  const auto spline = io::spline_from_description<SplitSpline<4>>(fit.spline);
  double worst = 0.0;
  for (TimeNs t = gap_begin; t <= gap_end; t += 10'000'000) {
    worst = std::max(worst, (pose_kinematics<kValue>(spline, t).position - pose_kinematics<kValue>(truth, t).position).norm());
  }
  std::cout << "largest position error inside the 0.5 s gap: " << worst << " m\n";
  EXPECT_LT(worst, 0.05);
  // Outside the gap the prior is too weak to matter: the poses' residuals are at their noise.
  EXPECT_LT(residual(fit.report, "position").rms.maxCoeff(), 1.5e-3);
}

// ---------------------------------------------------------------- knot spacing from the data
struct Intensity {
  double peak_rate, pose_hz, imu_hz;
};

class DefaultKnots : public ::testing::TestWithParam<Intensity> {};

// Defaults only, against the best of a sweep over knot spacings and σ scales: the position and
// rotation errors against the truth within 1.5× of the sweep's best, the gyroscope residual RMS
// within 1.5× of the simulated noise.
TEST_P(DefaultKnots, WithinOneAndAHalfOfTheOracle) {
  const Intensity c = GetParam();
  const SplitSpline<4> truth = shaken_handheld(c.peak_rate);
  const double peak = peak_body_rate(truth);
  ASSERT_NEAR(peak, c.peak_rate, 0.05 * c.peak_rate);
  const Recording r = record(truth, c.pose_hz, c.imu_hz, 7);

  const FitResult chosen = fit_trajectory(r.input, defaults_with(r.noise));
  const TruthError ours = error_against(truth, chosen);
  std::cout << format_report(chosen.report);

  TruthError best{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (const TimeNs spacing : kSweptSpacings) {
    for (const double pose_sigma : {0.01, 0.001}) {  // the default, and the simulated noise
      FitOptions options = defaults_with(r.noise);
      options.knot_spacing_ns = spacing;
      options.pose_noise = {pose_sigma, pose_sigma};
      options.estimate_noise = false;  // the sweep's σ are the noise model
      const TruthError e = error_against(truth, fit_trajectory(r.input, options));
      std::cout << "oracle sweep: dt " << ns_to_seconds(spacing) << " s, pose sigma " << pose_sigma << ": position "
                << e.position << " m, rotation " << e.rotation << " rad\n";
      best.position = std::min(best.position, e.position);
      best.rotation = std::min(best.rotation, e.rotation);
    }
  }
  // Against the simulated noise (σ = density·√rate), not the σ the fit estimated.
  const double gyroscope = residual(chosen.report, "gyroscope").rms.maxCoeff() /
                           (r.noise.gyroscope_noise_density * std::sqrt(r.noise.rate_hz));
  std::cout << "peak rate " << peak << " rad/s, chosen dt " << ns_to_seconds(chosen.report.dt_ns) << " s: position "
            << ours.position << " m (oracle " << best.position << "), rotation " << ours.rotation << " rad (oracle "
            << best.rotation << "), gyroscope rms/sigma " << gyroscope << "\n";
  EXPECT_LE(ours.position, 1.5 * best.position);
  EXPECT_LE(ours.rotation, 1.5 * best.rotation);
  EXPECT_LE(gyroscope, 1.5);
  EXPECT_FALSE(chosen.report.knot_spacing_trials.empty());
  EXPECT_FALSE(chosen.report.knot_spacing_choice.empty());
}

#ifdef LIESPLINE_SHORT_FITS
// Under the sanitizers the 25 rad/s case (1000 Hz IMU) alone took 300 s, the 8 rad/s one 101 s and
// the −10 ms offset 94 s; the code is the same for every case, whose numbers the Release suite checks.
const auto kIntensities = ::testing::Values(Intensity{2.0, 100.0, 200.0});
const auto kOffsets = ::testing::Values(0.003);
#else
const auto kIntensities = ::testing::Values(Intensity{2.0, 100.0, 200.0}, Intensity{8.0, 200.0, 400.0},
                                            Intensity{25.0, 300.0, 1000.0});
const auto kOffsets = ::testing::Values(-0.010, -0.003, -0.001, 0.001, 0.003, 0.010);
#endif

INSTANTIATE_TEST_SUITE_P(HandheldShake, DefaultKnots, kIntensities,
                         [](const auto& info) { return "peak_" + std::to_string(static_cast<int>(info.param.peak_rate)); });

// ---------------------------------------------------------------- time offset
class TimeOffset : public ::testing::TestWithParam<double> {};

// The IMU clock runs τ behind (trajectory time = IMU stamp + τ): recovered within 3σ of the
// reported posterior σ, and the final cost is never above the fit that holds τ at zero.
TEST_P(TimeOffset, RecoveredWithinThreeSigmaAndNeverWorse) {
  const double tau = GetParam();
  const SplitSpline<4> truth = shaken_handheld(8.0, 4.0);
  Recording r = record(truth, 100.0, 200.0, 11);
  for (ImuSample& s : r.input.imu) s.t_ns -= seconds_to_ns(tau);
  FitOptions options = defaults_with(r.noise);
  options.estimate_noise = false;  // the simulated noise: σ of τ under the true noise model
  options.knot_spacing_ns = 25'000'000;
  // The poses' span, as the CLI fits it: the IMU stamps beyond it are left out before the solve.
  options.interval_begin_ns = r.input.poses.front().t_ns;
  options.interval_end_ns = r.input.poses.back().t_ns;
  options.out_of_range = OutOfRangePolicy::kDrop;
  options.imu->estimate_time_offset = true;
  const FitResult fit = fit_trajectory(r.input, options);
  const FitReport& report = fit.report;
  std::cout << format_report(report);
  ASSERT_TRUE(report.imu_time_offset_s && report.imu_time_offset_sigma_s && report.final_cost_without_time_offset);
  std::cout << "tau " << tau << " s: estimated " << *report.imu_time_offset_s << " +- " << *report.imu_time_offset_sigma_s
            << " s; final cost " << report.final_cost << " (without the offset " << *report.final_cost_without_time_offset
            << ")\n";
  EXPECT_LT(std::abs(*report.imu_time_offset_s - tau), 3.0 * *report.imu_time_offset_sigma_s);
  EXPECT_LT(*report.imu_time_offset_sigma_s, 1e-3);
  // Re-locating samples across knots changes the cost by O(1e-4) of the samples moved at most.
  EXPECT_LE(report.final_cost, *report.final_cost_without_time_offset * (1.0 + 1e-6));
}

INSTANTIATE_TEST_SUITE_P(Simulated, TimeOffset, kOffsets,
                         [](const auto& info) {
                           const int ms = static_cast<int>(std::lround(1000.0 * info.param));
                           return (ms < 0 ? "minus_" : "plus_") + std::to_string(std::abs(ms)) + "_ms";
                         });

// With no offset in the data, estimating one costs nothing: the same residuals, a cost no higher.
TEST(TimeOffsetAbsent, EstimatingItIsNeverWorse) {
  const SplitSpline<4> truth = shaken_handheld(2.0, 4.0);
  const Recording r = record(truth, 100.0, 200.0, 12);
  FitOptions options = defaults_with(r.noise);
  options.estimate_noise = false;
  options.knot_spacing_ns = 50'000'000;
  const FitResult without = fit_trajectory(r.input, options);
  options.imu->estimate_time_offset = true;
  const FitResult with = fit_trajectory(r.input, options);
  EXPECT_NEAR(*with.report.final_cost_without_time_offset, without.report.final_cost, 1e-9 * without.report.final_cost);
  EXPECT_LE(with.report.final_cost, without.report.final_cost * (1.0 + 1e-6));
  EXPECT_LT(std::abs(*with.report.imu_time_offset_s), 3.0 * *with.report.imu_time_offset_sigma_s);
}

}  // namespace
}  // namespace liespline
