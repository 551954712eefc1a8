// Camera-IMU calibration initialisation: planar target pose from bearings, camera-IMU rotation
// from angular rates, camera-IMU time offset by cross-correlation of angular speeds.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "liespline/calibration/camera_imu_rotation.hpp"
#include "liespline/calibration/planar_pose.hpp"
#include "liespline/calibration/time_offset_correlation.hpp"
#include "test_support/exception_message.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
// Half a pixel at a focal length of 190 px (a typical fisheye lens on a 640 × 480 sensor).
constexpr double kBearingNoiseRad = 0.5 / 190.0;

/// A 6 × 6 grid 0.8 m across (AprilGrid-sized), origin at a corner, on z = 0.
std::vector<Eigen::Vector3d> board_points() {
  std::vector<Eigen::Vector3d> points;
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 6; ++col) points.emplace_back(0.16 * col, 0.16 * row, 0.0);
  }
  return points;
}

struct Scene {
  SE3d camera_from_target;
  std::vector<Eigen::Vector3d> bearings;
};

/// A camera at `distance` from the board centre, its line of sight at `view_angle` from the
/// board normal, its optical axis turned `off_axis` away from the board centre (beyond 90° of
/// the optical axis lie the points of a board turned far enough off axis), random roll.
Scene view_board(std::mt19937& rng, double distance, double view_angle, double off_axis) {
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * kPi);
  const Eigen::Vector3d centre(0.4, 0.4, 0.0);
  const double azimuth = uniform(rng);
  const Eigen::Vector3d camera_centre =
      centre + distance * Eigen::Vector3d(std::sin(view_angle) * std::cos(azimuth),
                                          std::sin(view_angle) * std::sin(azimuth), -std::cos(view_angle));
  const Eigen::Vector3d to_centre = (centre - camera_centre).normalized();
  // Turn the line of sight about a random axis perpendicular to it.
  const Eigen::Vector3d perpendicular = to_centre.cross(test::random_unit_vector(rng)).normalized();
  const Eigen::Vector3d z = SO3d::exp(off_axis * perpendicular).act(to_centre);
  const Eigen::Vector3d x0 = z.cross(test::random_unit_vector(rng)).normalized();
  Eigen::Matrix3d target_from_camera_rotation;
  target_from_camera_rotation << x0, z.cross(x0), z;
  const SE3d target_from_camera(SO3d::from_matrix(target_from_camera_rotation), camera_centre);
  Scene scene{target_from_camera.inverse(), {}};
  for (const auto& p : board_points()) scene.bearings.push_back(scene.camera_from_target.act(p).normalized());
  return scene;
}

/// Each bearing moved by isotropic Gaussian noise of σ per axis in its tangent plane.
std::vector<Eigen::Vector3d> noisy(const std::vector<Eigen::Vector3d>& bearings, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<Eigen::Vector3d> out;
  for (const auto& b : bearings) {
    const Eigen::Matrix<double, 3, 2> E = detail::tangent_basis(b);
    out.push_back((b + E * Eigen::Vector2d(normal(rng), normal(rng))).normalized());
  }
  return out;
}

/// Log(T_true⁻¹ T_estimated): the estimate's error in the right-perturbation tangent (ρ, φ).
Eigen::Matrix<double, 6, 1> pose_error(const SE3d& truth, const SE3d& estimate) {
  return (truth.inverse() * estimate).log();
}

TEST(PlanarPose, RecoversExactPosesFromPinholeAndFisheyeBearings) {
  std::mt19937 rng(20200614);
  std::uniform_real_distribution<double> distance(0.3, 2.0), view(0.0, 60.0 * kDegree);
  std::uniform_real_distribution<double> fisheye_off_axis(40.0 * kDegree, 65.0 * kDegree);
  double worst_rotation = 0.0, worst_translation = 0.0, widest_bearing = 0.0;
  int beyond_90 = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const bool fisheye = trial % 2 == 1;
    // Steep views at the ends of the range on purpose: 60° at 0.3 m and 2 m.
    const double view_angle = trial < 4 ? 60.0 * kDegree : view(rng);
    const double d = trial < 2 ? 0.3 : trial < 4 ? 2.0 : fisheye ? 0.3 + 0.3 * (trial % 7) / 6.0 : distance(rng);
    const Scene scene = view_board(rng, d, view_angle, fisheye ? fisheye_off_axis(rng) : 0.0);
    for (const auto& b : scene.bearings) {
      widest_bearing = std::max(widest_bearing, std::acos(std::clamp(b.z(), -1.0, 1.0)));
      beyond_90 += b.z() < 0.0 ? 1 : 0;
    }
    const PlanarPoseResult result = estimate_planar_pose(board_points(), scene.bearings);
    ASSERT_TRUE(result.valid) << "trial " << trial << ": " << result.why_not;
    const auto error = pose_error(scene.camera_from_target, result.camera_from_target);
    worst_translation = std::max(worst_translation, error.head<3>().norm());
    worst_rotation = std::max(worst_rotation, error.tail<3>().norm());
    EXPECT_LT(result.rms_angular_residual_rad, 1e-12) << "trial " << trial;
    EXPECT_LE(result.iterations, PlanarPoseOptions{}.max_iterations);
  }
  EXPECT_LT(worst_rotation, 1e-9);
  EXPECT_LT(worst_translation, 1e-9);
  EXPECT_GT(beyond_90, 0) << "the fisheye views must include bearings beyond 90 degrees";
  std::printf("exact: worst rotation error %.3g rad, translation %.3g m; widest bearing %.1f deg, %d bearings beyond 90 deg\n",
              worst_rotation, worst_translation, widest_bearing / kDegree, beyond_90);
}

// With bearing noise of σ per tangent axis, the estimate's error δ is to first order Gaussian with
// covariance σ²(JᵀJ)⁻¹ (J the stacked residual Jacobian at the truth), so δᵀJᵀJδ/σ² is χ²(6):
// mean 6, and over 200 trials its sample mean lies within 6 ± 4·√(12/200) = 6 ± 0.98.
TEST(PlanarPose, NoisyBearingsGiveErrorsAsTheLinearisedCovariancePredicts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> distance(0.3, 2.0), view(0.0, 60.0 * kDegree);
  std::uniform_real_distribution<double> fisheye_off_axis(40.0 * kDegree, 65.0 * kDegree);
  const int trials = 200;
  double chi_square_sum = 0.0, chi_square_max = 0.0, worst_rotation = 0.0, worst_translation = 0.0;
  double linear_chi_square_sum = 0.0;  // the linear estimate alone: not optimal, so larger
  double rms_residual_sum = 0.0;
  int most_iterations = 0, total_iterations = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const bool fisheye = trial % 2 == 1;
    const Scene scene = view_board(rng, fisheye ? 0.3 + 0.2 * (trial % 5) / 4.0 : distance(rng), view(rng),
                                   fisheye ? fisheye_off_axis(rng) : 0.0);
    const auto bearings = noisy(scene.bearings, kBearingNoiseRad, rng);
    const PlanarPoseResult result = estimate_planar_pose(board_points(), bearings);
    ASSERT_TRUE(result.valid) << "trial " << trial << ": " << result.why_not;
    const PlanarPoseResult linear = estimate_planar_pose(board_points(), bearings, {.max_iterations = 0});
    ASSERT_TRUE(linear.valid) << "trial " << trial << ": " << linear.why_not;
    EXPECT_LE(result.rms_angular_residual_rad, linear.rms_angular_residual_rad * (1.0 + 1e-12));
    Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
    const auto points = board_points();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto J = bearing_residual(scene.camera_from_target, points[i], scene.bearings[i]).jacobian;
      information += J.transpose() * J;
    }
    const auto error = pose_error(scene.camera_from_target, result.camera_from_target);
    const double chi_square = error.dot(information * error) / (kBearingNoiseRad * kBearingNoiseRad);
    chi_square_sum += chi_square;
    const auto linear_error = pose_error(scene.camera_from_target, linear.camera_from_target);
    linear_chi_square_sum += linear_error.dot(information * linear_error) / (kBearingNoiseRad * kBearingNoiseRad);
    chi_square_max = std::max(chi_square_max, chi_square);
    worst_rotation = std::max(worst_rotation, error.tail<3>().norm());
    worst_translation = std::max(worst_translation, error.head<3>().norm());
    rms_residual_sum += result.rms_angular_residual_rad;
    most_iterations = std::max(most_iterations, result.iterations);
    total_iterations += result.iterations;
  }
  const double chi_square_mean = chi_square_sum / trials;
  std::printf("noisy: chi2 mean %.3f (expect 6), max %.2f; worst rotation %.3g deg, translation %.3g mm; "
              "mean RMS residual %.3g rad (sigma*sqrt(2*(72-6)/72) = %.3g)\n",
              chi_square_mean, chi_square_max, worst_rotation / kDegree, worst_translation * 1e3,
              rms_residual_sum / trials, kBearingNoiseRad * std::sqrt(2.0 * 66.0 / 72.0));
  std::printf("noisy: Levenberg-Marquardt iterations: mean %.2f, at most %d\n",
              static_cast<double>(total_iterations) / trials, most_iterations);
  EXPECT_LT(most_iterations, PlanarPoseOptions{}.max_iterations) << "the refinement should converge, not run out";
  EXPECT_NEAR(chi_square_mean, 6.0, 0.98);
  std::printf("noisy: the linear estimate alone has chi2 mean %.2f\n", linear_chi_square_sum / trials);
  EXPECT_GT(linear_chi_square_sum / trials, 1.5 * chi_square_mean) << "the refinement should matter";
  EXPECT_LT(chi_square_max, 36.0);  // P(χ²(6) > 36) ≈ 3e-6 per trial
  // The residual RMS estimates the noise: E|r|² = 2σ² (72 − 6)/72 per point, within 10 %.
  EXPECT_NEAR(rms_residual_sum / trials, kBearingNoiseRad * std::sqrt(2.0 * 66.0 / 72.0), 0.1 * kBearingNoiseRad);
}

TEST(PlanarPose, ResidualJacobianMatchesCentralDifferences) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const SE3d T = test::random_se3(rng, 3.0, 1.0);
    const Eigen::Vector3d p(0.8 * (rng() % 1000) / 1000.0, 0.8 * (rng() % 1000) / 1000.0, 0.0);
    // A bearing near, not at, the point's direction: the residual is then not zero.
    const Eigen::Vector3d b = (T.act(p).normalized() + 0.2 * test::random_unit_vector(rng)).normalized();
    const auto numeric = test::manifold_fd([&](const SE3d& X) { return bearing_residual(X, p, b).residual; }, T);
    EXPECT_TRUE(test::matrices_near(bearing_residual(T, p, b).jacobian, numeric, 1e-7, 1e-9)) << "trial " << trial;
  }
}

TEST(PlanarPose, RejectsDegenerateAndMalformedInput) {
  std::mt19937 rng(5);
  const Scene scene = view_board(rng, 1.0, 30.0 * kDegree, 0.0);
  const auto points = board_points();
  using test::message_of;
  const auto first = [](const std::vector<Eigen::Vector3d>& v, std::size_t n) {
    return std::vector<Eigen::Vector3d>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
  };
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_planar_pose(first(points, 3), first(scene.bearings, 3)); })
                .find("3 correspondences; at least 4"),
            std::string::npos);
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_planar_pose(points, first(scene.bearings, 35)); })
                .find("36 target points but 35 bearings"),
            std::string::npos);
  // The first row of the board: six collinear points.
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_planar_pose(first(points, 6), first(scene.bearings, 6)); })
                .find("collinear"),
            std::string::npos);
  // Four correspondences of which two repeat: three distinct points leave the pose open.
  {
    std::vector<Eigen::Vector3d> p{points[0], points[5], points[30], points[30]};
    std::vector<Eigen::Vector3d> b{scene.bearings[0], scene.bearings[5], scene.bearings[30], scene.bearings[30]};
    EXPECT_NE(message_of<InvalidArgument>([&] { estimate_planar_pose(p, b); }).find("do not determine"),
              std::string::npos);
  }
  {
    auto b = scene.bearings;
    b[4].x() = std::nan("");
    EXPECT_NE(message_of<InvalidArgument>([&] { estimate_planar_pose(points, b); }).find("bearing 4 = [nan"),
              std::string::npos);
    b[4] = 2.0 * scene.bearings[4];
    EXPECT_NE(message_of<InvalidArgument>([&] { estimate_planar_pose(points, b); }).find("has norm 2"),
              std::string::npos);
  }
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_planar_pose(points, scene.bearings, {.max_iterations = -1}); })
                .find("max_iterations = -1"),
            std::string::npos);
  {
    auto p = points;
    p[7].y() = std::numeric_limits<double>::infinity();
    EXPECT_NE(message_of<InvalidArgument>([&] { estimate_planar_pose(p, scene.bearings); }).find("target point 7"),
              std::string::npos);
    p = points;
    p[9].z() = 0.01;
    EXPECT_NE(message_of<InvalidArgument>([&] { estimate_planar_pose(p, scene.bearings); }).find("0.01"),
              std::string::npos);
  }
}

TEST(PlanarPose, ReportsPointsBehindTheCamera) {
  std::mt19937 rng(9);
  const Scene scene = view_board(rng, 1.0, 20.0 * kDegree, 0.0);
  auto bearings = scene.bearings;
  bearings[3] = -bearings[3];  // parallel to the ray, pointing away: cross(b, y) = 0 still holds
  bearings[17] = -bearings[17];
  const PlanarPoseResult result = estimate_planar_pose(board_points(), bearings);
  EXPECT_FALSE(result.valid);
  EXPECT_NE(result.why_not.find("2 of 36 target points lie behind"), std::string::npos) << result.why_not;
  EXPECT_NE(result.why_not.find("point 3"), std::string::npos) << result.why_not;
}


// ---------------------------------------------------------------------------------------------
// Camera-IMU rotation from angular rates.

/// Body rates: per axis a sum of three sines, amplitudes 0.2-1 rad/s, frequencies 0.1-2 Hz.
std::vector<Eigen::Vector3d> smooth_rates(std::mt19937& rng, int samples, double rate_hz) {
  std::uniform_real_distribution<double> amplitude(0.2, 1.0), frequency(0.1, 2.0), phase(0.0, 2.0 * kPi);
  double a[3][3], f[3][3], p[3][3];
  for (int axis = 0; axis < 3; ++axis) {
    for (int m = 0; m < 3; ++m) a[axis][m] = amplitude(rng), f[axis][m] = frequency(rng), p[axis][m] = phase(rng);
  }
  std::vector<Eigen::Vector3d> rates;
  for (int k = 0; k < samples; ++k) {
    const double t = k / rate_hz;
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (int axis = 0; axis < 3; ++axis) {
      for (int m = 0; m < 3; ++m) w(axis) += a[axis][m] * std::sin(2.0 * kPi * f[axis][m] * t + p[axis][m]);
    }
    rates.push_back(w);
  }
  return rates;
}

TEST(CameraImuRotation, RecoversTheRotationAndBiasExactly) {
  std::mt19937 rng(42);
  for (const bool with_bias : {false, true}) {
    for (int trial = 0; trial < 10; ++trial) {
      const SO3d camera_from_imu = test::random_rotation(rng, 0.3 * (trial + 1));
      const Eigen::Vector3d bias = with_bias ? test::random_vector<Eigen::Vector3d>(rng, 0.05) : Eigen::Vector3d::Zero();
      const auto imu = smooth_rates(rng, 1000, 100.0);
      std::vector<Eigen::Vector3d> camera;
      for (const auto& w : imu) camera.push_back(camera_from_imu.act(w - bias));
      const auto result = estimate_camera_imu_rotation(camera, imu, {.estimate_gyro_bias = with_bias});
      ASSERT_TRUE(result.valid) << result.why_not;
      EXPECT_LT((camera_from_imu.inverse() * result.camera_from_imu).log().norm(), 1e-12) << trial;
      EXPECT_LT((result.gyro_bias - bias).norm(), 1e-12) << trial;
      EXPECT_LT(result.rms_residual_rad_s, 1e-12);
      EXPECT_GT(std::sqrt(result.rate_covariance_singular_values(0)), 0.1);
    }
  }
}

// Gyro noise n (σ per axis) on ω_i: to first order the error δ of R_c_i = R·Exp(δ) is Gaussian
// with information Σ ω̃∧ᵀω̃∧/σ² (ω̃ the rates, centred when the bias is estimated, which decouples
// it from δ), so δᵀ(Σ ω̃∧ᵀω̃∧)δ/σ² is χ²(3): over 100 trials its mean is 3 ± 4·√(6/100).
TEST(CameraImuRotation, GyroNoiseGivesErrorsAsTheLinearisedCovariancePredicts) {
  std::mt19937 rng(43);
  const double sigma = 0.01;  // rad/s per axis and sample
  std::normal_distribution<double> noise(0.0, sigma);
  for (const bool with_bias : {false, true}) {
    const int trials = 100;
    double chi_square_sum = 0.0, worst_angle = 0.0, rms_sum = 0.0, bias_chi_square_sum = 0.0;
    for (int trial = 0; trial < trials; ++trial) {
      const SO3d camera_from_imu = test::random_rotation(rng, 2.0);
      const Eigen::Vector3d bias = with_bias ? test::random_vector<Eigen::Vector3d>(rng, 0.05) : Eigen::Vector3d::Zero();
      const auto truth = smooth_rates(rng, 1000, 100.0);
      std::vector<Eigen::Vector3d> camera, imu;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& w : truth) {
        camera.push_back(camera_from_imu.act(w));
        imu.push_back(w + bias + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
        mean += w / static_cast<double>(truth.size());
      }
      const auto result = estimate_camera_imu_rotation(camera, imu, {.estimate_gyro_bias = with_bias});
      ASSERT_TRUE(result.valid) << result.why_not;
      Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
      for (const auto& w : truth) {
        const Eigen::Matrix3d W = SO3d::hat(with_bias ? Eigen::Vector3d(w - mean) : w);
        information += W.transpose() * W;
      }
      const Eigen::Vector3d error = (camera_from_imu.inverse() * result.camera_from_imu).log();
      chi_square_sum += error.dot(information * error) / (sigma * sigma);
      worst_angle = std::max(worst_angle, error.norm());
      rms_sum += result.rms_residual_rad_s;
      // The bias is a mean of the noise to first order: σ²/N per axis.
      bias_chi_square_sum += (result.gyro_bias - bias).squaredNorm() * truth.size() / (sigma * sigma);
    }
    // E|r|² = σ²(3N − p)/N with p = 3 or 6 parameters fitted to N = 1000 rate triples.
    const double dof_left = with_bias ? 6.0 : 3.0;
    std::printf("rotation (bias %s): chi2 mean %.3f (expect 3), worst error %.3g deg, mean RMS residual %.4g rad/s "
                "(sigma*sqrt(3) = %.4g)\n",
                with_bias ? "estimated" : "none", chi_square_sum / trials, worst_angle / kDegree, rms_sum / trials,
                sigma * std::sqrt(3.0));
    EXPECT_NEAR(chi_square_sum / trials, 3.0, 4.0 * std::sqrt(6.0 / trials));
    EXPECT_NEAR(rms_sum / trials, sigma * std::sqrt((3000.0 - dof_left) / 1000.0), 0.02 * sigma);
    if (with_bias) {
      std::printf("  bias chi2 mean %.3f (expect 3)\n", bias_chi_square_sum / trials);
      EXPECT_NEAR(bias_chi_square_sum / trials, 3.0, 4.0 * std::sqrt(6.0 / trials));
    }
  }
}

TEST(CameraImuRotation, RefusesRotationAboutOneAxisOnly) {
  std::mt19937 rng(44);
  std::normal_distribution<double> noise(0.0, 0.003);
  const SO3d camera_from_imu = test::random_rotation(rng, 1.0);
  std::vector<Eigen::Vector3d> camera, imu;
  for (const auto& w : smooth_rates(rng, 1000, 100.0)) {
    const Eigen::Vector3d about_z(0.0, 0.0, w.z());  // yaw only: a turntable
    camera.push_back(camera_from_imu.act(about_z));
    imu.push_back(about_z + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  for (const bool with_bias : {false, true}) {
    const auto result = estimate_camera_imu_rotation(camera, imu, {.estimate_gyro_bias = with_bias});
    EXPECT_FALSE(result.valid);
    EXPECT_NE(result.why_not.find("is not excited: rates RMS 0.00"), std::string::npos) << result.why_not;
    EXPECT_NE(result.why_not.find("need at least 0.05 rad/s"), std::string::npos) << result.why_not;
    // The unexcited axis lies in the x-y plane of the IMU.
    EXPECT_LT(std::abs(result.rate_axes.col(0).z()), 0.1) << result.rate_axes;
    EXPECT_LT(std::sqrt(result.rate_covariance_singular_values(1)), 0.01);
    std::printf("refused: %s\n", result.why_not.c_str());
  }
}

TEST(CameraImuRotation, RejectsMalformedInput) {
  const std::vector<Eigen::Vector3d> three(3, Eigen::Vector3d(1.0, 2.0, 3.0));
  using test::message_of;
  EXPECT_NE(message_of<InvalidArgument>([&] {
              estimate_camera_imu_rotation(three, std::vector<Eigen::Vector3d>(2, Eigen::Vector3d::Zero()));
            }).find("3 camera rates but 2 IMU rates"),
            std::string::npos);
  EXPECT_NE(message_of<InvalidArgument>([&] {
              estimate_camera_imu_rotation(std::vector<Eigen::Vector3d>(2), std::vector<Eigen::Vector3d>(2));
            }).find("at least 3"),
            std::string::npos);
  auto bad = three;
  bad[1].y() = std::nan("");
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_camera_imu_rotation(three, bad); }).find("rate pair 1"),
            std::string::npos);
  EXPECT_NE(message_of<InvalidArgument>([&] {
              estimate_camera_imu_rotation(three, three, {.min_excitation_rad_s = -1.0});
            }).find("min_excitation_rad_s"),
            std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Time offset by cross-correlation of angular speeds.

/// A smooth motion: per axis a sum of three sines (0.2-1 rad/s, 0.1-2 Hz), its speed |ω|(t).
struct SmoothMotion {
  double amplitude[3][3], frequency[3][3], phase[3][3];
  explicit SmoothMotion(std::mt19937& rng) {
    std::uniform_real_distribution<double> a(0.2, 1.0), f(0.1, 2.0), p(0.0, 2.0 * kPi);
    for (int axis = 0; axis < 3; ++axis) {
      for (int m = 0; m < 3; ++m) amplitude[axis][m] = a(rng), frequency[axis][m] = f(rng), phase[axis][m] = p(rng);
    }
  }
  double speed(double t_s) const {
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (int axis = 0; axis < 3; ++axis) {
      for (int m = 0; m < 3; ++m) w(axis) += amplitude[axis][m] * std::sin(2.0 * kPi * frequency[axis][m] * t_s + phase[axis][m]);
    }
    return w.norm();
  }
};

constexpr TimeNs kEpoch = 1'700'000'000'000'000'000;  // Unix-epoch-sized stamps: int64 throughout

/// A signal stamped by a clock reading true time + clock_offset_ns, sampled every period_ns
/// from its first stamp first_ns, for duration_s; optional white noise.
std::vector<ScalarSample> sample_speed(const SmoothMotion& motion, TimeNs first_ns, TimeNs period_ns, double duration_s,
                                       TimeNs clock_offset_ns, double noise_sigma, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, noise_sigma > 0.0 ? noise_sigma : 1.0);
  std::vector<ScalarSample> samples;
  for (TimeNs t = first_ns; t <= first_ns + seconds_to_ns(duration_s); t += period_ns) {
    const double true_time_s = ns_to_seconds(t - clock_offset_ns - kEpoch);
    samples.push_back({t, motion.speed(true_time_s) + (noise_sigma > 0.0 ? noise(rng) : 0.0)});
  }
  return samples;
}

TEST(TimeOffsetCorrelation, RecoversOffsetsBetweenA20HzCameraAndA200HzGyro) {
  std::mt19937 rng(2020);
  const SmoothMotion motion(rng);
  double worst_clean = 0.0, worst_noisy = 0.0;
  for (const double tau_ms : {-30.0, -3.7, 0.0, 12.25}) {
    const TimeNs tau_ns = seconds_to_ns(tau_ms * 1e-3);
    for (const double noise : {0.0, 0.01}) {
      // Camera frames every 50 ms from the epoch; the IMU stamps t_imu = t_cam + τ, every 5 ms
      // from a start 1.3 ms off the camera's grid, and begins earlier and ends later.
      const auto camera = sample_speed(motion, kEpoch, 50'000'000, 30.0, 0, noise, rng);
      const auto imu = sample_speed(motion, kEpoch - 1'000'000'000 + 1'300'000, 5'000'000, 32.0, tau_ns, noise, rng);
      const TimeOffsetResult result = estimate_time_offset(camera, imu);
      ASSERT_TRUE(result.valid) << result.why_not;
      const double error_ms = (result.offset_s - tau_ms * 1e-3) * 1e3;
      std::printf("tau %7.2f ms, noise %.2f rad/s: estimated %8.4f ms (error %+.4f ms), peak %.4f, grid %lld ns\n",
                  tau_ms, noise, result.offset_s * 1e3, error_ms, result.peak_correlation,
                  static_cast<long long>(result.grid_step_ns));
      EXPECT_LT(std::abs(error_ms), 0.5);
      EXPECT_EQ(result.offset_ns, std::llround(result.offset_s * 1e9));
      EXPECT_EQ(result.grid_step_ns, 5'000'000);
      EXPECT_GT(result.peak_correlation, 0.9);
      (noise > 0.0 ? worst_noisy : worst_clean) = std::max(noise > 0.0 ? worst_noisy : worst_clean, std::abs(error_ms));
    }
  }
  std::printf("worst error: %.4f ms clean, %.4f ms with noise\n", worst_clean, worst_noisy);
}

TEST(TimeOffsetCorrelation, RecoversTheOffsetFromJitteredStamps) {
  std::mt19937 rng(77);
  const SmoothMotion motion(rng);
  const TimeNs tau_ns = 7'500'000;
  auto camera = sample_speed(motion, kEpoch, 50'000'000, 30.0, 0, 0.0, rng);
  auto imu = sample_speed(motion, kEpoch - 500'000'000, 5'000'000, 31.0, tau_ns, 0.0, rng);
  // Stamps moved by up to ±5 ms (camera) and ±0.5 ms (IMU), each value taken at its new stamp.
  std::uniform_int_distribution<TimeNs> camera_jitter(-5'000'000, 5'000'000), imu_jitter(-500'000, 500'000);
  for (auto& s : camera) s.t_ns += camera_jitter(rng), s.value = motion.speed(ns_to_seconds(s.t_ns - kEpoch));
  for (auto& s : imu) s.t_ns += imu_jitter(rng), s.value = motion.speed(ns_to_seconds(s.t_ns - tau_ns - kEpoch));
  const TimeOffsetResult result = estimate_time_offset(camera, imu);
  ASSERT_TRUE(result.valid) << result.why_not;
  std::printf("jittered stamps: tau 7.5 ms estimated %.4f ms, grid %lld ns\n", result.offset_s * 1e3,
              static_cast<long long>(result.grid_step_ns));
  EXPECT_NEAR(result.offset_s, 7.5e-3, 0.5e-3);
}

TEST(TimeOffsetCorrelation, RefusesConstantPeriodicAndUnrelatedSignals) {
  std::mt19937 rng(1);
  const SmoothMotion motion(rng);
  const auto imu = sample_speed(motion, kEpoch, 5'000'000, 20.0, 0, 0.0, rng);
  std::vector<ScalarSample> still;
  for (TimeNs t = kEpoch; t <= kEpoch + 20 * kNanosecondsPerSecond; t += 50'000'000) still.push_back({t, 0.7});
  const TimeOffsetResult constant = estimate_time_offset(still, imu);
  EXPECT_FALSE(constant.valid);
  EXPECT_NE(constant.why_not.find("camera signal is constant"), std::string::npos) << constant.why_not;

  // A pure 10 Hz oscillation repeats every 100 ms: within ±200 ms the peaks are alike.
  std::vector<ScalarSample> camera_periodic, imu_periodic;
  for (TimeNs t = kEpoch; t <= kEpoch + 20 * kNanosecondsPerSecond; t += 5'000'000) {
    const double value = 1.0 + std::sin(2.0 * kPi * 10.0 * ns_to_seconds(t - kEpoch));
    imu_periodic.push_back({t, value});
    if ((t - kEpoch) % 25'000'000 == 0) camera_periodic.push_back({t, value});
  }
  const TimeOffsetResult periodic = estimate_time_offset(camera_periodic, imu_periodic);
  EXPECT_FALSE(periodic.valid);
  EXPECT_NE(periodic.why_not.find("is not distinct"), std::string::npos) << periodic.why_not;
  std::printf("refused: %s\nrefused: %s\n", constant.why_not.c_str(), periodic.why_not.c_str());

  // Unrelated motions: the peak stays far below 0.5.
  std::mt19937 other_rng(99);
  const SmoothMotion other(other_rng);
  const TimeOffsetResult unrelated = estimate_time_offset(sample_speed(other, kEpoch, 50'000'000, 20.0, 0, 0.0, rng), imu);
  EXPECT_FALSE(unrelated.valid);
  EXPECT_NE(unrelated.why_not.find("below min_peak_correlation = 0.5"), std::string::npos) << unrelated.why_not;
  std::printf("refused: %s\n", unrelated.why_not.c_str());
}

TEST(TimeOffsetCorrelation, RejectsMalformedInput) {
  std::mt19937 rng(2);
  const SmoothMotion motion(rng);
  const auto imu = sample_speed(motion, kEpoch, 5'000'000, 5.0, 0, 0.0, rng);
  auto camera = sample_speed(motion, kEpoch, 50'000'000, 5.0, 0, 0.0, rng);
  using test::message_of;
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_time_offset({camera[0], camera[1]}, imu); }).find("at least 3"),
            std::string::npos);
  auto swapped = camera;
  std::swap(swapped[4], swapped[5]);
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_time_offset(swapped, imu); }).find("camera sample 5"),
            std::string::npos);
  camera[2].value = std::nan("");
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_time_offset(camera, imu); }).find("has value nan"),
            std::string::npos);
  camera[2].value = 0.0;
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_time_offset(camera, imu, {.max_offset_ns = 0}); })
                .find("max_offset_ns = 0"),
            std::string::npos);
  EXPECT_NE(message_of<InvalidArgument>([&] { estimate_time_offset(camera, imu, {.max_offset_ns = 6'000'000}); })
                .find("spans 1 grid steps of 5000000 ns; it must span from 2"),
            std::string::npos);
  EXPECT_NE(message_of<InvalidArgument>([&] {
              estimate_time_offset(camera, imu, {.max_offset_ns = std::numeric_limits<TimeNs>::max(), .grid_step_ns = 1});
            }).find("it must span from 2 to 100000000"),
            std::string::npos);
}

}  // namespace
}  // namespace liespline::calibration
