// The simulators of include/liespline/simulation: ideal readings against finite differences of
// the trajectory, noise and bias statistics against their sensor.yaml parameters,
// reproducibility per seed, the built-in motions' realism, and bad options.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/simulation/imu_simulator.hpp"
#include "liespline/simulation/pose_simulator.hpp"
#include "liespline/simulation/reference_trajectories.hpp"

namespace liespline::simulation {
namespace {

ReferenceTrajectoryOptions motion(ReferenceMotion kind, double duration_s, std::uint64_t seed = 1) {
  ReferenceTrajectoryOptions o;
  o.motion = kind;
  o.duration_s = duration_s;
  o.seed = seed;
  return o;
}

// Sample standard deviation of the components of a list of 3-vectors (zero mean assumed known).
double rms(const std::vector<Eigen::Vector3d>& v) {
  double sum = 0.0;
  for (const auto& x : v) sum += x.squaredNorm();
  return std::sqrt(sum / (3.0 * static_cast<double>(v.size())));
}

// For N·3 independent N(0, σ²) deviates the sample RMS has a relative standard deviation of
// 1/√(2·3N); 5 of those is a bound that a correct simulator fails with probability < 1e-6.
double rms_tolerance(std::size_t n) { return 5.0 / std::sqrt(6.0 * static_cast<double>(n)); }

TEST(Simulation, IdealImuIsTheTrajectorysBodyRateAndSpecificForce) {
  const SplitSpline<4> truth = reference_trajectory<4>(motion(ReferenceMotion::kHandheld, 4.0));
  ImuSimulationOptions options;
  options.imu_to_body = SO3d::exp(Eigen::Vector3d(0.1, -0.2, 0.3));
  options.gravity = Eigen::Vector3d(0.1, 0.2, -9.8);
  const SimulatedImu imu = simulate_imu(truth, options);
  ASSERT_EQ(imu.ideal.size(), 801u);  // 4 s at 200 Hz, both ends included
  EXPECT_EQ(imu.ideal.front().t_ns, truth.t_min_ns());
  EXPECT_EQ(imu.ideal.back().t_ns, truth.t_max_ns());
  constexpr TimeNs kH = 10'000;  // 10 µs central differences
  const double h = ns_to_seconds(kH);
  for (std::size_t k = 1; k + 1 < imu.ideal.size(); k += 37) {
    const TimeNs t = imu.ideal[k].t_ns;
    const auto at = [&](TimeNs s) { return pose_kinematics<kValue>(truth, s); };
    const auto a = at(t - kH), c = at(t), b = at(t + kH);
    const Eigen::Vector3d omega = (a.rotation.inverse() * b.rotation).log() / (2.0 * h);
    const Eigen::Vector3d pddot = (b.position - 2.0 * c.position + a.position) / (h * h);
    const SO3d to_imu = options.imu_to_body.inverse();
    EXPECT_LT((imu.ideal[k].gyro - to_imu.act(omega)).norm(), 1e-6) << k;
    EXPECT_LT((imu.ideal[k].accel - to_imu.act(c.rotation.inverse().act(pddot - options.gravity))).norm(), 1e-3) << k;
  }
}

TEST(Simulation, NoiseAndBiasWalkHaveTheirSensorYamlStatistics) {
  const SplitSpline<4> truth = reference_trajectory<4>(motion(ReferenceMotion::kDrone, 60.0));
  ImuSimulationOptions options;  // ADIS16448 at 200 Hz
  options.initial_gyroscope_bias = Eigen::Vector3d(0.01, -0.02, 0.03);
  options.initial_accelerometer_bias = Eigen::Vector3d(0.1, 0.2, -0.3);
  const SimulatedImu imu = simulate_imu(truth, options);
  const std::size_t n = imu.measurements.size();
  std::vector<Eigen::Vector3d> gyro_noise, accel_noise, gyro_steps, accel_steps;
  for (std::size_t k = 0; k < n; ++k) {
    gyro_noise.push_back(imu.measurements[k].gyro - imu.ideal[k].gyro - imu.biases[k].gyroscope);
    accel_noise.push_back(imu.measurements[k].accel - imu.ideal[k].accel - imu.biases[k].accelerometer);
    if (k > 0) {
      gyro_steps.push_back(imu.biases[k].gyroscope - imu.biases[k - 1].gyroscope);
      accel_steps.push_back(imu.biases[k].accelerometer - imu.biases[k - 1].accelerometer);
    }
  }
  EXPECT_EQ(imu.biases.front().gyroscope, options.initial_gyroscope_bias);
  EXPECT_EQ(imu.biases.front().accelerometer, options.initial_accelerometer_bias);
  const double sqrt_rate = std::sqrt(200.0), sqrt_dt = std::sqrt(0.005);
  const auto expect_sigma = [&](const std::vector<Eigen::Vector3d>& v, double sigma, const char* what) {
    EXPECT_NEAR(rms(v) / sigma, 1.0, rms_tolerance(v.size())) << what;
  };
  expect_sigma(gyro_noise, kAdis16448Noise.gyroscope_noise_density * sqrt_rate, "gyro white noise σ_c·√f");
  expect_sigma(accel_noise, kAdis16448Noise.accelerometer_noise_density * sqrt_rate, "accel white noise");
  expect_sigma(gyro_steps, kAdis16448Noise.gyroscope_random_walk * sqrt_dt, "gyro bias step σ_b·√Δt");
  expect_sigma(accel_steps, kAdis16448Noise.accelerometer_random_walk * sqrt_dt, "accel bias step");
}

TEST(Simulation, PoseNoiseIsRightPerturbationWithItsSigma) {
  const SplitSpline<4> truth = reference_trajectory<4>(motion(ReferenceMotion::kHandheld, 30.0));
  PoseSimulationOptions options;
  options.rate_hz = 120.0;
  options.position_sigma_m = 2e-3;
  options.rotation_sigma_rad = 5e-3;
  const std::vector<PoseSample> poses = simulate_poses(truth, options);
  ASSERT_EQ(poses.size(), 30u * 120u + 1u);  // period round(1e9/120) = 8333333 ns: 30 s / P = 3600.0001
  std::vector<Eigen::Vector3d> dp, dr;
  for (const PoseSample& p : poses) {
    const auto k = pose_kinematics<kValue>(truth, p.t_ns);
    dp.push_back(p.position - k.position);
    dr.push_back((k.rotation.inverse() * p.rotation).log());  // R_meas = R·Exp(n)
  }
  EXPECT_NEAR(rms(dp) / options.position_sigma_m, 1.0, rms_tolerance(dp.size()));
  EXPECT_NEAR(rms(dr) / options.rotation_sigma_rad, 1.0, rms_tolerance(dr.size()));
}

TEST(Simulation, SeedReproducesEveryNumberAndStreamsAreIndependent) {
  const SplitSpline<4> truth = reference_trajectory<4>(motion(ReferenceMotion::kDrone, 2.0));
  ImuSimulationOptions a;
  const SimulatedImu first = simulate_imu(truth, a), again = simulate_imu(truth, a);
  a.seed = 2;
  const SimulatedImu other = simulate_imu(truth, a);
  ASSERT_EQ(first.measurements.size(), again.measurements.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < first.measurements.size(); ++k) {
    EXPECT_EQ(first.measurements[k].gyro, again.measurements[k].gyro);
    EXPECT_EQ(first.measurements[k].accel, again.measurements[k].accel);
    differing += first.measurements[k].gyro != other.measurements[k].gyro;
  }
  EXPECT_EQ(differing, first.measurements.size());
  // The pose noise streams are their own: at another rate the n-th pose gets the n-th deviates.
  PoseSimulationOptions p;
  const auto poses_100 = simulate_poses(truth, p);
  p.rate_hz = 50.0;
  const auto poses_50 = simulate_poses(truth, p);
  EXPECT_EQ(poses_50[1].t_ns, poses_100[2].t_ns);
  // Same seed, same streams: the first deviates agree even though the rates differ.
  EXPECT_EQ(poses_50[0].position, poses_100[0].position);
  EXPECT_NE(poses_50[1].position, poses_100[2].position);
  EXPECT_NE(stream_seed(1, 0), stream_seed(1, 1));
  EXPECT_NE(stream_seed(1, 0), stream_seed(2, 0));
}

TEST(Simulation, GaussianNoiseIsStandardNormal) {
  GaussianNoise noise(42);
  constexpr int kN = 200'000;
  double sum = 0, sum_sq = 0, sum_4 = 0;
  int beyond_2_sigma = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = noise.standard_normal();
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
    beyond_2_sigma += std::abs(x) > 2.0;
  }
  // Bounds: 5 standard errors of each estimate for N(0, 1) (var of x² is 2, of x⁴ is 96).
  EXPECT_NEAR(sum / kN, 0.0, 5.0 / std::sqrt(kN));
  EXPECT_NEAR(sum_sq / kN, 1.0, 5.0 * std::sqrt(2.0 / kN));
  EXPECT_NEAR(sum_4 / kN, 3.0, 5.0 * std::sqrt(96.0 / kN));
  const double p2 = 0.0455003;  // P(|x| > 2)
  EXPECT_NEAR(beyond_2_sigma / double(kN), p2, 5.0 * std::sqrt(p2 * (1 - p2) / kN));
}

TEST(Simulation, BuiltInMotionsAreRealisticAndStayInTheRoom) {
  for (const auto kind : {ReferenceMotion::kHandheld, ReferenceMotion::kDrone}) {
    for (const std::uint64_t seed : {1u, 7u}) {
      SCOPED_TRACE(testing::Message() << (kind == ReferenceMotion::kDrone ? "drone" : "handheld") << " seed " << seed);
      const SplitSpline<4> s = reference_trajectory<4>(motion(kind, 60.0, seed));
      EXPECT_EQ(s.t_max_ns() - s.t_min_ns(), 60 * kNanosecondsPerSecond);
      EXPECT_EQ(s.dt_ns(), 50'000'000);
      double max_speed = 0, max_accel = 0, max_rate = 0, max_tilt = 0;
      for (TimeNs t = s.t_min_ns(); t <= s.t_max_ns(); t += 10'000'000) {
        const auto k = pose_kinematics<kAcceleration>(s, t);
        EXPECT_LT(k.position.head<2>().cwiseAbs().maxCoeff(), 2.5);  // inside a 5 m × 5 m room
        EXPECT_GT(k.position.z(), 0.8);
        EXPECT_LT(k.position.z(), 2.5);
        max_speed = std::max(max_speed, k.world_linear_velocity.norm());
        max_accel = std::max(max_accel, k.world_linear_acceleration.norm());
        max_rate = std::max(max_rate, k.body_angular_velocity.norm());
        const Eigen::Vector3d up = k.rotation.act(Eigen::Vector3d::UnitZ());
        max_tilt = std::max(max_tilt, std::acos(std::clamp(up.z(), -1.0, 1.0)));
      }
      EXPECT_GT(max_speed, 0.5);  // it moves like a person or a drone in a room ...
      EXPECT_LT(max_speed, 2.0);
      EXPECT_LT(max_accel, 4.0);
      EXPECT_GT(max_rate, 0.2);
      EXPECT_LT(max_rate, 3.0);
      if (kind == ReferenceMotion::kDrone) EXPECT_LT(max_tilt, 0.3);  // ... a drone stays near level
    }
  }
  // The seed changes the motion.
  const auto a = reference_trajectory<4>(motion(ReferenceMotion::kDrone, 1.0, 1));
  const auto b = reference_trajectory<4>(motion(ReferenceMotion::kDrone, 1.0, 2));
  EXPECT_NE(a.control_point_parameters(0), b.control_point_parameters(0));
}

TEST(Simulation, BadOptionsThrowInvalidArgument) {
  const SplitSpline<4> truth = reference_trajectory<4>(motion(ReferenceMotion::kHandheld, 1.0));
  for (const double rate : {0.0, -1.0, std::nan(""), 2e9}) {
    ImuSimulationOptions imu;
    imu.rate_hz = rate;
    EXPECT_THROW(simulate_imu(truth, imu), InvalidArgument) << rate;
    PoseSimulationOptions pose;
    pose.rate_hz = rate;
    EXPECT_THROW(simulate_poses(truth, pose), InvalidArgument) << rate;
  }
  ImuSimulationOptions imu;
  imu.noise.accelerometer_random_walk = -1e-3;
  EXPECT_THROW(simulate_imu(truth, imu), InvalidArgument);
  imu = {};
  imu.gravity.z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(simulate_imu(truth, imu), InvalidArgument);
  PoseSimulationOptions pose;
  pose.position_sigma_m = std::nan("");
  EXPECT_THROW(simulate_poses(truth, pose), InvalidArgument);
  for (const double duration : {0.0, -1.0, std::nan(""), 1e7}) {
    EXPECT_THROW(reference_trajectory<4>(motion(ReferenceMotion::kDrone, duration)), InvalidArgument) << duration;
  }
  ReferenceTrajectoryOptions bad_knots = motion(ReferenceMotion::kDrone, 1.0);
  bad_knots.knot_spacing_ns = 0;
  EXPECT_THROW(reference_trajectory<4>(bad_knots), InvalidArgument);
  // Zero noise is allowed: measurements equal the ideal readings plus the constant bias.
  imu = {};
  imu.noise = {};
  const SimulatedImu clean = simulate_imu(truth, imu);
  EXPECT_EQ(clean.measurements[5].gyro, clean.ideal[5].gyro + imu.initial_gyroscope_bias);
}

}  // namespace
}  // namespace liespline::simulation
