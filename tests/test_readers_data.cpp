// The readers on the real datasets in ../shared/data (LIESPLINE_SHARED_DIR): row counts, time
// ranges and values from each README, and the documented quirks (TUM fr2/desk duplicate
// timestamp, rounded quaternions, BROAD's NaN mocap rows). Skipped when the data is absent.

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "liespline/io/csv_columns.hpp"
#include "liespline/io/euroc.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/tum.hpp"

namespace liespline {
namespace {

namespace fs = std::filesystem;

// The shared data directory, or empty (and the test skips) without it.
fs::path data_dir() {
  const char* shared = std::getenv("LIESPLINE_SHARED_DIR");
  if (!shared) return {};
  const fs::path dir = fs::path(shared) / "data";
  return fs::is_directory(dir) ? dir : fs::path{};
}

#define REQUIRE_SHARED_DATA(dir)                                                                       \
  const fs::path dir = data_dir();                                                                     \
  if (dir.empty()) GTEST_SKIP() << "shared datasets not found (LIESPLINE_SHARED_DIR/data); skipping"

// Times strictly increasing and spacings inside [min_ns, max_ns].
template <class Samples>
void expect_spacing(const Samples& samples, TimeNs min_ns, TimeNs max_ns) {
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const TimeNs dt = samples[i].t_ns - samples[i - 1].t_ns;
    ASSERT_GE(dt, min_ns) << "at sample " << i;
    ASSERT_LE(dt, max_ns) << "at sample " << i;
  }
}

// An EuRoC IMU file: row count and first/last times from its README, 200 Hz spacing bounds.
io::ReadResult<io::ImuSample> expect_euroc_imu(const fs::path& file, std::size_t rows, TimeNs first_ns, TimeNs last_ns,
                                               TimeNs min_dt_ns, TimeNs max_dt_ns) {
  auto imu = io::read_euroc_imu(file);
  EXPECT_EQ(imu.samples.size(), rows);
  if (imu.samples.empty()) return imu;
  EXPECT_EQ(imu.samples.front().t_ns, first_ns);
  EXPECT_EQ(imu.samples.back().t_ns, last_ns);
  expect_spacing(imu.samples, min_dt_ns, max_dt_ns);
  return imu;
}

const io::ReadOptions kRounded{.quaternion_norm_tolerance = io::kRoundedQuaternionTolerance};
// The group's own tolerance, which the readers' default (kRoundedQuaternionTolerance) replaced.
const io::ReadOptions kStrict{.quaternion_norm_tolerance = SO3d::kUnitNormTolerance};

TEST(SharedData, TumFr1XyzParsesWithItsRoundedQuaternions) {
  REQUIRE_SHARED_DATA(dir);
  const fs::path file = dir / "tum-rgbd/fr1_xyz_groundtruth.txt";
  // 4-decimal quaternions are off unit norm by more than the group's 1e-6: named, not bent.
  try {
    io::read_tum_trajectory(file, kStrict);
    ADD_FAILURE() << "the default tolerance accepted 4-decimal quaternions";
  } catch (const io::TextFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("has norm"), std::string::npos) << e.what();
    EXPECT_GE(e.line(), 4u);  // after the 3 header lines
  }
  const auto read = io::read_tum_trajectory(file, kRounded);
  EXPECT_EQ(read.samples.size(), 3000u);
  EXPECT_EQ(read.samples.front().t_ns, 1'305'031'098'665'900'000);
  EXPECT_EQ(read.samples.back().t_ns, 1'305'031'128'755'500'000);
  EXPECT_EQ(read.samples.front().position, Eigen::Vector3d(1.3563, 0.6305, 1.6380));
  EXPECT_LE(read.report.max_quaternion_norm_error, 1e-4);  // README: norms in [0.99991, 1.00008]
  expect_spacing(read.samples, 7'000'000, 111'000'000);   // 7.7–12.4 ms, one 110 ms gap
}

TEST(SharedData, TumFr2DeskDuplicateIsAnErrorByDefaultAndCountedByThePolicy) {
  REQUIRE_SHARED_DATA(dir);
  const fs::path file = dir / "tum-rgbd/fr2_desk_groundtruth.txt";
  try {
    io::read_tum_trajectory(file, kRounded);
    ADD_FAILURE() << "the duplicated timestamp 1311868229.5760 was accepted";
  } catch (const io::TextFormatError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("1311868229.576000000 s repeats line 10862"), std::string::npos) << message;
    EXPECT_EQ(e.line(), 10863u);
    EXPECT_EQ(e.column(), 1u);
  }
  io::ReadOptions keep_first = kRounded;
  keep_first.duplicates = io::DuplicatePolicy::kKeepFirst;
  const auto read = io::read_tum_trajectory(file, keep_first);
  EXPECT_EQ(read.report.data_rows, 20957u);
  EXPECT_EQ(read.report.skipped_duplicate_lines, std::vector<std::size_t>{10863});
  EXPECT_EQ(read.samples.size(), 20956u);
  // The first of the two rows (tx 1.4054) is the one kept.
  bool found = false;
  for (const auto& s : read.samples) {
    if (s.t_ns == 1'311'868'229'576'000'000) {
      EXPECT_EQ(s.position.x(), 1.4054);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(read.samples.back().t_ns, 1'311'868'263'234'200'000);
}

TEST(SharedData, EurocV101GroundTruthInTumFormat) {
  REQUIRE_SHARED_DATA(dir);
  const auto read = io::read_tum_trajectory(dir / "euroc-v1_01_easy/groundtruth_tum.txt", kRounded);
  EXPECT_EQ(read.samples.size(), 28712u);
  EXPECT_EQ(read.samples.front().t_ns, 1'403'715'274'302'140'000);  // rounded to 10 µs by OpenVINS
  EXPECT_EQ(read.samples.back().t_ns, 1'403'715'417'857'140'000);
  EXPECT_LE(read.report.max_quaternion_norm_error, 2.5e-5);  // README: norms in [0.999999, 1.00002]
  expect_spacing(read.samples, 4'990'000, 5'010'000);        // 200 Hz at 10 µs resolution, no gaps
}

TEST(SharedData, EurocV101ImuAndSensorYaml) {
  REQUIRE_SHARED_DATA(dir);
  // README: 29120 rows, spacing 4.9999–5.0004 ms.
  const auto imu = expect_euroc_imu(dir / "euroc-v1_01_easy/imu0.csv", 29120, 1'403'715'273'262'142'976,
                                    1'403'715'418'857'143'040, 4'999'900, 5'000'400);
  ASSERT_FALSE(imu.samples.empty());
  EXPECT_EQ(imu.samples.front().gyro.x(), -0.0020943951023931952);
  EXPECT_EQ(imu.samples.front().accel.z(), -3.6938381666666662);

  const io::ImuNoise noise = io::read_imu_noise(dir / "euroc-v1_01_easy/imu0_sensor.yaml");  // %YAML:1.0 first
  EXPECT_EQ(noise.rate_hz, 200.0);
  EXPECT_EQ(noise.gyroscope_noise_density, 1.6968e-04);
  EXPECT_EQ(noise.gyroscope_random_walk, 1.9393e-05);
  EXPECT_EQ(noise.accelerometer_noise_density, 2.0e-3);
  EXPECT_EQ(noise.accelerometer_random_walk, 3.0e-3);
  ASSERT_TRUE(noise.T_BS.has_value());
  EXPECT_EQ(*noise.T_BS, Eigen::Matrix4d::Identity());
}

TEST(SharedData, EurocV102StateGroundTruthWithVelocityAndBiases) {
  REQUIRE_SHARED_DATA(dir);
  const fs::path file = dir / "euroc-v1_02_medium/state_groundtruth_estimate0.csv";
  EXPECT_THROW(io::read_euroc_ground_truth(file, kStrict), io::TextFormatError);  // 6-decimal quaternions, 1e-6
  const auto read = io::read_euroc_ground_truth(file, kRounded);
  ASSERT_EQ(read.samples.size(), 16702u);
  const auto& first = read.samples.front();
  EXPECT_EQ(first.t_ns, 1'403'715'524'907'143'168);
  EXPECT_EQ(read.samples.back().t_ns, 1'403'715'608'412'143'104);
  EXPECT_EQ(first.position, Eigen::Vector3d(0.515356, 1.996773, 0.971104));
  // File q_RS_w,x,y,z = 0.161996,0.789985,-0.205376,0.554528 → memory x, y, z, w (normalised).
  const Eigen::Vector4d q(0.789985, -0.205376, 0.554528, 0.161996);
  EXPECT_TRUE(first.rotation.parameters().isApprox(q.normalized(), 1e-15)) << first.rotation.parameters();
  EXPECT_EQ(first.velocity, Eigen::Vector3d(-0.002276, -0.009616, -0.005214));
  EXPECT_EQ(first.gyro_bias, Eigen::Vector3d(-0.002153, 0.020744, 0.075806));
  EXPECT_EQ(first.accel_bias, Eigen::Vector3d(-0.013337, 0.103464, 0.093086));
  EXPECT_LE(read.report.max_quaternion_norm_error, 1.6e-4);  // README: norms up to 1.00015
  expect_spacing(read.samples, 4'999'000, 5'001'000);
}

TEST(SharedData, EurocV102ImuExcerpt) {
  REQUIRE_SHARED_DATA(dir);
  const auto imu = expect_euroc_imu(dir / "euroc-v1_02_medium/imu0_excerpt.csv", 7999, 1'403'715'523'912'140'000,
                                    1'403'715'563'902'140'000, 4'990'000, 5'010'000);
  for (const auto& s : imu.samples) ASSERT_EQ(s.t_ns % 10'000, 0) << "README: rounded to 10 µs";
}

TEST(SharedData, BroadThroughTheNamedColumnReader) {
  REQUIRE_SHARED_DATA(dir);
  const fs::path file = dir / "broad/21_undisturbed_fast_combined_30-100s.csv";
  const io::CsvColumnSelection imu{"t", io::TimeUnit::kSeconds, {"gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z"}};
  const auto series = io::read_csv_columns(file, imu);
  ASSERT_EQ(series.t_ns.size(), 20000u);
  EXPECT_EQ(series.t_ns.front(), 29'998'500'000);
  EXPECT_EQ(series.t_ns.back(), 99'995'000'000);
  // t is exactly i × 0.0035 s: exact parsing keeps every step at 3.5 ms to the nanosecond.
  for (std::size_t i = 1; i < series.t_ns.size(); ++i) ASSERT_EQ(series.t_ns[i] - series.t_ns[i - 1], 3'500'000);
  EXPECT_EQ(series.values(0, 0), 0.004260);
  EXPECT_EQ(series.values(0, 5), 9.83653);
  EXPECT_EQ(series.value_columns[0], "gyr_x [rad s^-1]");

  // The mocap columns are nan for 118 rows (95 from 64.6205 s, 23 from 87.6435 s).
  const io::CsvColumnSelection mocap{
      "t [s]", io::TimeUnit::kSeconds, {"opt_qw", "opt_qx", "opt_qy", "opt_qz", "opt_px", "opt_py", "opt_pz"}};
  try {
    io::read_csv_columns(file, mocap);
    ADD_FAILURE() << "nan mocap rows were accepted by default";
  } catch (const io::TextFormatError& e) {
    EXPECT_EQ(e.line(), 9894u) << e.what();  // the row of t = 64.6205 s
    EXPECT_NE(std::string(e.what()).find("column 'opt_qw []'"), std::string::npos) << e.what();
  }
  const auto skipped = io::read_csv_columns(file, mocap, {.non_finite = io::NonFinitePolicy::kSkipRow});
  EXPECT_EQ(skipped.t_ns.size(), 20000u - 118u);
  ASSERT_EQ(skipped.report.skipped_non_finite_lines.size(), 118u);
  EXPECT_EQ(skipped.report.skipped_non_finite_lines.front(), 9894u);
  const auto kept = io::read_csv_columns(file, mocap, {.non_finite = io::NonFinitePolicy::kKeep});
  EXPECT_EQ(kept.t_ns.size(), 20000u);
  EXPECT_EQ(kept.report.kept_non_finite_lines, skipped.report.skipped_non_finite_lines);
}

}  // namespace
}  // namespace liespline
