// The real file layouts (issue 12, item 6) and the reader-side bad input (item 7): EuRoC/TUM-VI
// mocap0 next to the ground truth, named-column CSV with units for poses and the IMU, the
// non-finite policy, the one quaternion tolerance, sensor.yaml/imu.yaml through yaml-cpp, and
// BOMs, binary bytes, NULs, directories, int64 time spans and spline files that would evaluate
// to inf, each in every reader it concerns.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/io/csv_columns.hpp"
#include "liespline/io/csv_imu.hpp"
#include "liespline/io/csv_poses.hpp"
#include "liespline/io/euroc.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/spline_description.hpp"
#include "liespline/io/spline_io.hpp"
#include "liespline/io/tum.hpp"
#include "test_support/exception_message.hpp"

namespace liespline {
namespace {

namespace fs = std::filesystem;

// Where a TextFormatError pointed, and its message; line 0 if none was thrown.
struct TextErrorAt {
  std::size_t line = 0, column = 0;
  std::string message;
};

TextErrorAt text_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::TextFormatError& e) {
    return {e.line(), e.column(), e.what()};
  }
  ADD_FAILURE() << "no TextFormatError thrown";
  return {};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// True if every byte is printable ASCII (what a terminal and Python's str() take safely).
bool printable_ascii(const std::string& text) {
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte >= 0x7f) return false;
  }
  return true;
}

template <class Read>
auto read_text(const std::string& text, const std::string& source, Read&& read) {
  std::istringstream in(text);
  return read(in, source);
}

io::ReadResult<io::PoseSample> euroc_poses(const std::string& text, const io::ReadOptions& options = {}) {
  return read_text(text, "mocap.csv", [&](std::istream& in, const std::string& s) {
    return io::read_euroc_poses(in, s, options);
  });
}

io::ReadResult<io::PoseSample> csv_poses(const std::string& text, const io::PoseCsvColumns& columns,
                                         const io::ReadOptions& options = {}) {
  return read_text(text, "poses.csv", [&](std::istream& in, const std::string& s) {
    return io::read_csv_poses(in, s, columns, options);
  });
}

io::ReadResult<io::ImuSample> csv_imu(const std::string& text, const io::ImuCsvColumns& columns,
                                      const io::ReadOptions& options = {}) {
  return read_text(text, "imu.csv", [&](std::istream& in, const std::string& s) {
    return io::read_csv_imu(in, s, columns, options);
  });
}

io::ImuNoise imu_noise(const std::string& text) {
  return read_text(text, "imu.yaml", [](std::istream& in, const std::string& s) { return io::read_imu_noise(in, s); });
}

fs::path shared_data() {
  const char* shared = std::getenv("LIESPLINE_SHARED_DIR");
  if (shared == nullptr || !fs::is_directory(fs::path(shared) / "data")) return {};
  return fs::path(shared) / "data";
}

const std::string kMocapHeader = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n";

// ---- EuRoC mocap0 (8 columns) and ground truth (17) ----

TEST(EurocPoses, MocapAndGroundTruthAreToldApartByTheirColumnCount) {
  const std::string rows = "1403715273262142976,0.5,-1.25,2,0.6,0,0.8,0\n1403715273272142976,0.75,-1,2.5,1,0,0,0\n";
  const auto mocap = euroc_poses(kMocapHeader + rows);
  ASSERT_EQ(mocap.samples.size(), 2u);
  EXPECT_EQ(mocap.samples[0].t_ns, 1403715273262142976);
  EXPECT_EQ(mocap.samples[0].position, Eigen::Vector3d(0.5, -1.25, 2));
  // The file's w, x, y, z = (0.6, 0, 0.8, 0) is x, y, z, w = (0, 0.8, 0, 0.6) in memory.
  EXPECT_EQ(mocap.samples[0].rotation.parameters(), Eigen::Vector4d(0, 0.8, 0, 0.6));
  // Without a header the first row decides.
  EXPECT_EQ(euroc_poses(rows).samples.size(), 2u);

  // The same poses with velocity and biases appended read as the ground truth, equal poses.
  std::ostringstream truth;
  std::vector<io::EurocGroundTruthSample> samples(2);
  for (std::size_t i = 0; i < 2; ++i) {
    samples[i].t_ns = mocap.samples[i].t_ns;
    samples[i].rotation = mocap.samples[i].rotation;
    samples[i].position = mocap.samples[i].position;
    samples[i].velocity = Eigen::Vector3d(1, 2, 3);
  }
  io::write_euroc_ground_truth(truth, samples);
  const auto from_truth = euroc_poses(truth.str());
  ASSERT_EQ(from_truth.samples.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(from_truth.samples[i].t_ns, mocap.samples[i].t_ns);
    EXPECT_EQ(from_truth.samples[i].position, mocap.samples[i].position);
    EXPECT_EQ(from_truth.samples[i].rotation.parameters(), mocap.samples[i].rotation.parameters());
  }
}

TEST(EurocPoses, OtherColumnCountsNameBothLayouts) {
  const TextErrorAt imu = text_error_of([] { euroc_poses("#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n1,0,0,0,0,0,0\n"); });
  EXPECT_EQ(imu.line, 1u);
  EXPECT_TRUE(contains(imu.message, "has 7 columns")) << imu.message;
  EXPECT_TRUE(contains(imu.message, "mocap0/data.csv") && contains(imu.message, "state_groundtruth_estimate0"))
      << imu.message;
  // A row of the other layout inside a mocap file is an error at that row.
  const TextErrorAt mixed = text_error_of([] { euroc_poses(kMocapHeader + "1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0,0,9\n"); });
  EXPECT_EQ(mixed.line, 3u);
  EXPECT_TRUE(contains(mixed.message, "expected 8")) << mixed.message;
}

TEST(EurocPoses, NanRowsAreSkippedOnRequestAndNamedOtherwise) {
  const std::string text = kMocapHeader + "1,0,0,0,1,0,0,0\n2,nan,nan,nan,nan,nan,nan,nan\n3,1,0,0,1,0,0,0\n";
  const TextErrorAt strict = text_error_of([&] { euroc_poses(text); });
  EXPECT_EQ(strict.line, 3u);
  EXPECT_TRUE(contains(strict.message, "--non-finite skip") && contains(strict.message, "non_finite='skip'"))
      << strict.message;
  EXPECT_FALSE(contains(strict.message, "NonFinitePolicy")) << strict.message;
  const auto skipped = euroc_poses(text, {.non_finite = io::NonFinitePolicy::kSkipRow});
  ASSERT_EQ(skipped.samples.size(), 2u);
  EXPECT_EQ(skipped.samples[1].t_ns, 3);
  EXPECT_EQ(skipped.report.skipped_non_finite_lines, std::vector<std::size_t>{3});
  // The other fixed-layout readers follow the same policy.
  std::istringstream tum("1 0 0 0 0 0 0 1\n2 inf 0 0 0 0 0 1\n3 0 0 0 0 0 0 1\n");
  EXPECT_EQ(io::read_tum_trajectory(tum, "t.txt", {.non_finite = io::NonFinitePolicy::kSkipRow})
                .report.skipped_non_finite_lines,
            std::vector<std::size_t>{2});
  std::istringstream imu("1,0,0,0,0,0,9.8\n2,0,nan,0,0,0,9.8\n");
  EXPECT_EQ(io::read_euroc_imu(imu, "i.csv", {.non_finite = io::NonFinitePolicy::kSkipRow}).samples.size(), 1u);
}

TEST(EurocPoses, SharedGroundTruthReadsAsPoses) {
  const fs::path data = shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data (LIESPLINE_SHARED_DIR) is absent";
  // No mocap0/data.csv is shared; the 17-column ground truth must give the same poses as before.
  const fs::path file = data / "euroc-v1_02_medium/state_groundtruth_estimate0.csv";
  const auto truth = io::read_euroc_ground_truth(file);
  const auto poses = io::read_euroc_poses(file);
  ASSERT_EQ(poses.samples.size(), truth.samples.size());
  for (std::size_t i = 0; i < poses.samples.size(); i += 97) {
    EXPECT_EQ(poses.samples[i].t_ns, truth.samples[i].t_ns);
    EXPECT_EQ(poses.samples[i].position, truth.samples[i].position);
    EXPECT_EQ(poses.samples[i].rotation.parameters(), truth.samples[i].rotation.parameters());
  }
}

// ---- named-column CSV with units ----

TEST(CsvPoses, UnitsInTheHeaderAndAnyColumnOrder) {
  const std::string text =
      "time [s],qw,qx,qy,qz,x [mm],y [mm],z [mm],extra\n"
      "12.000000001,0.6,0,0.8,0,1500,-250,3,whatever\n"
      "12.5,1,0,0,0,1,2,3,x\n";
  const io::PoseCsvColumns columns{"time", io::TimeUnit::kNanoseconds, {"x", "y", "z", "qx", "qy", "qz", "qw"}};
  const auto read = csv_poses(text, columns);
  ASSERT_EQ(read.samples.size(), 2u);
  EXPECT_EQ(read.samples[0].t_ns, 12'000'000'001);  // the header's [s] overrides time_unit, exactly
  EXPECT_EQ(read.samples[1].t_ns, 12'500'000'000);
  EXPECT_EQ(read.samples[0].position, Eigen::Vector3d(1500 * 1e-3, -250 * 1e-3, 3 * 1e-3));
  EXPECT_EQ(read.samples[0].rotation.parameters(), Eigen::Vector4d(0, 0.8, 0, 0.6));

  // Metres (bracketed or not) are kept bit for bit.
  const auto metres = csv_poses("t [ns],tx [m],ty,tz,qx,qy,qz,qw []\n5,0.1,0.2,0.3,0,0,0,1\n", {"t"});
  EXPECT_EQ(metres.samples[0].position, Eigen::Vector3d(0.1, 0.2, 0.3));
}

TEST(CsvPoses, UnknownUnitsAreNamedAtTheHeader) {
  const std::string header = "t [ns],tx [ft],ty,tz,qx,qy,qz,qw\n";
  const TextErrorAt feet = text_error_of([&] { csv_poses(header + "1,0,0,0,0,0,0,1\n", {"t"}); });
  EXPECT_EQ(feet.line, 1u);
  EXPECT_EQ(feet.column, header.find("tx") + 1);
  EXPECT_TRUE(contains(feet.message, "[ft]") && contains(feet.message, "[m], [mm]")) << feet.message;
  const TextErrorAt millis = text_error_of([] { csv_poses("t [ms],tx,ty,tz,qx,qy,qz,qw\n1,0,0,0,0,0,0,1\n", {"t"}); });
  EXPECT_EQ(millis.column, 1u);
  EXPECT_TRUE(contains(millis.message, "[ns], [s]")) << millis.message;
}

TEST(CsvImu, UnitsAreConvertedToSi) {
  const std::string text = "#t [s],ax [g],ay [g],az [g],gx [deg/s],gy [deg s^-1],gz [rad/s]\n"
                           "1.5,0,0,1,90,-180,0.25\n1.505,0.5,0,1,0,0,0\n";
  const io::ImuCsvColumns columns{"t", io::TimeUnit::kNanoseconds, {"gx", "gy", "gz", "ax", "ay", "az"}};
  const auto read = csv_imu(text, columns);
  ASSERT_EQ(read.samples.size(), 2u);
  EXPECT_EQ(read.samples[0].t_ns, 1'500'000'000);
  EXPECT_EQ(read.samples[0].gyro, Eigen::Vector3d(90 * (std::numbers::pi / 180), -180 * (std::numbers::pi / 180), 0.25));
  EXPECT_EQ(read.samples[0].accel, Eigen::Vector3d(0, 0, 9.80665));
  EXPECT_EQ(read.samples[1].accel.x(), 0.5 * 9.80665);
  const TextErrorAt wrong = text_error_of([] {
    csv_imu("t,gx [m/s^2],gy,gz,ax,ay,az\n1,0,0,0,0,0,0\n", {"t", io::TimeUnit::kNanoseconds, {"gx", "gy", "gz", "ax", "ay", "az"}});
  });
  EXPECT_EQ(wrong.column, 3u);
  EXPECT_TRUE(contains(wrong.message, "[rad/s]") && contains(wrong.message, "[deg/s]")) << wrong.message;
  EXPECT_THROW(csv_imu(text, {"t", io::TimeUnit::kNanoseconds, {"gx", "gy", "gz"}}), InvalidArgument);
}

TEST(CsvImu, SharedBroadRecordingMatchesItsRawColumns) {
  const fs::path data = shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data (LIESPLINE_SHARED_DIR) is absent";
  const fs::path file = data / "broad/21_undisturbed_fast_combined_30-100s.csv";
  const std::vector<std::string> names = {"gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z"};
  const auto imu = io::read_csv_imu(file, {"t", io::TimeUnit::kSeconds, names});
  const auto raw = io::read_csv_columns(file, {"t", io::TimeUnit::kSeconds, names});
  ASSERT_EQ(imu.samples.size(), raw.t_ns.size());
  for (std::size_t i = 0; i < imu.samples.size(); i += 101) {
    EXPECT_EQ(imu.samples[i].t_ns, raw.t_ns[i]);
    EXPECT_EQ(imu.samples[i].gyro, raw.values.row(Eigen::Index(i)).head<3>().transpose());  // [rad s^-1]: SI
    EXPECT_EQ(imu.samples[i].accel, raw.values.row(Eigen::Index(i)).tail<3>().transpose());
  }
}

// ---- one quaternion tolerance ----

TEST(QuaternionTolerance, OneConstantIsTheDefaultAndMessagesNameNoCppIdentifier) {
  EXPECT_EQ(io::ReadOptions{}.quaternion_norm_tolerance, io::kRoundedQuaternionTolerance);
  // TUM's 4 decimals: accepted by default.
  std::istringstream rounded("1 0 0 0 0.7071 0 0 0.7071\n");
  EXPECT_NO_THROW(io::read_tum_trajectory(rounded, "r.txt"));
  const TextErrorAt far = text_error_of([] {
    std::istringstream in("1 0 0 0 0.6 0 0 0.81\n");
    io::read_tum_trajectory(in, "f.txt");
  });
  EXPECT_TRUE(contains(far.message, "<= 0.001")) << far.message;
  EXPECT_FALSE(contains(far.message, "ReadOptions")) << far.message;
}

// ---- IMU noise through yaml-cpp ----

TEST(ImuNoiseYaml, KalibrImuYamlAndOpenCvDirective) {
  const io::ImuNoise kalibr = imu_noise(
      "#Accelerometers\naccelerometer_noise_density: 1.86e-03\naccelerometer_random_walk: 4.33e-04\n"
      "#Gyroscopes\ngyroscope_noise_density: 1.87e-04\ngyroscope_random_walk: 2.66e-05\n"
      "rostopic: /imu0\nupdate_rate: 200.0\n");
  EXPECT_EQ(kalibr.accelerometer_noise_density, 1.86e-03);
  EXPECT_EQ(kalibr.gyroscope_random_walk, 2.66e-05);
  EXPECT_EQ(kalibr.rate_hz, 200.0);
  EXPECT_FALSE(kalibr.T_BS.has_value());
  // OpenCV's first line, a block-style list and a nested mapping are all YAML yaml-cpp reads.
  const io::ImuNoise euroc = imu_noise(
      "%YAML:1.0\nT_BS:\n  cols: 4\n  rows: 4\n  data:\n    - 1\n    - 0\n    - 0\n    - 0.5\n"
      "    - 0\n    - 1\n    - 0\n    - 0\n    - 0\n    - 0\n    - 1\n    - 0\n    - 0\n    - 0\n    - 0\n    - 1\n"
      "rate_hz: 200\ngyroscope_noise_density: 1.6968e-04\ngyroscope_random_walk: 1.9393e-05\n"
      "accelerometer_noise_density: 2.0e-3\naccelerometer_random_walk: 3.0e-3\n");
  ASSERT_TRUE(euroc.T_BS.has_value());
  EXPECT_EQ((*euroc.T_BS)(0, 3), 0.5);
  EXPECT_EQ(euroc.rate_hz, 200.0);
}

TEST(ImuNoiseYaml, DuplicateKeysInvalidYamlAndMissingKeysAreNamed) {
  const std::string keys = "gyroscope_noise_density: 1\ngyroscope_random_walk: 1\naccelerometer_noise_density: 1\n"
                           "accelerometer_random_walk: 1\n";
  const TextErrorAt duplicate = text_error_of([&] { imu_noise("update_rate: 200\n" + keys + "update_rate: 100\n"); });
  EXPECT_EQ(duplicate.line, 6u);
  EXPECT_TRUE(contains(duplicate.message, "duplicate key 'update_rate'") && contains(duplicate.message, "line 1"))
      << duplicate.message;
  const TextErrorAt nested = text_error_of([&] { imu_noise(keys + "rate_hz: 1\nT_BS:\n  rows: 4\n  rows: 4\n"); });
  EXPECT_EQ(nested.line, 8u);
  const TextErrorAt invalid = text_error_of([&] { imu_noise(keys + "rate_hz: [1,\n"); });
  EXPECT_GE(invalid.line, 5u);
  EXPECT_TRUE(contains(invalid.message, "not valid YAML")) << invalid.message;
  const TextErrorAt missing = text_error_of([&] { imu_noise(keys); });
  EXPECT_EQ(missing.line, 5u);
  EXPECT_TRUE(contains(missing.message, "rate_hz") && contains(missing.message, "update_rate")) << missing.message;
  const TextErrorAt negative = text_error_of([&] { imu_noise(keys + "rate_hz: -5\n"); });
  EXPECT_EQ(negative.line, 5u);
  EXPECT_EQ(negative.column, 10u);
}

TEST(ImuNoiseYaml, SharedEurocSensorYaml) {
  const fs::path data = shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data (LIESPLINE_SHARED_DIR) is absent";
  const io::ImuNoise noise = io::read_imu_noise(data / "euroc-v1_01_easy/imu0_sensor.yaml");
  EXPECT_EQ(noise.rate_hz, 200.0);
  EXPECT_EQ(noise.gyroscope_noise_density, 1.6968e-04);  // the values of EuRoC's ADIS16448 sensor.yaml
  EXPECT_EQ(noise.accelerometer_random_walk, 3.0e-3);
  EXPECT_TRUE(noise.T_BS.has_value());
}

// ---- bad input in every reader ----

class ReaderFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("liespline_layouts_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

const std::string kBom = "\xEF\xBB\xBF";
const std::string kNoiseYaml = "rate_hz: 200\ngyroscope_noise_density: 1\ngyroscope_random_walk: 1\n"
                               "accelerometer_noise_density: 1\naccelerometer_random_walk: 1\n";
const std::string kSplineJson =
    "{\"format\": \"liespline-spline/1\", \"group\": \"Rn\", \"dim\": 1, \"order\": 2, \"t0_ns\": 0, "
    "\"dt_ns\": 1000000,\n \"control_points\": [[0], [1], [2]]}\n";

TEST_F(ReaderFiles, AByteOrderMarkIsDroppedByEveryReader) {
  EXPECT_EQ(io::read_tum_trajectory(write("t.txt", kBom + "1 0 0 0 0 0 0 1\n")).samples.size(), 1u);
  EXPECT_EQ(io::read_euroc_poses(write("m.csv", kBom + kMocapHeader + "1,0,0,0,1,0,0,0\n")).samples.size(), 1u);
  EXPECT_EQ(io::read_euroc_imu(write("i.csv", kBom + "#timestamp [ns],a,b,c,d,e,f\n1,0,0,0,0,0,1\n")).samples.size(), 1u);
  EXPECT_EQ(io::read_csv_poses(write("p.csv", kBom + "t_ns,tx,ty,tz,qx,qy,qz,qw\n1,0,0,0,0,0,0,1\n")).samples.size(), 1u);
  EXPECT_EQ(io::read_csv_imu(write("c.csv", kBom + "t_ns,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n1,0,0,0,0,0,1\n"))
                .samples.size(),
            1u);
  EXPECT_EQ(io::read_imu_noise(write("n.yaml", kBom + kNoiseYaml)).rate_hz, 200.0);
  EXPECT_EQ(io::read_spline_description(write("s.json", kBom + kSplineJson)).control_points.size(), 3u);
}

TEST_F(ReaderFiles, BinaryBytesAndNulsAreShownEscaped) {
  const std::string garbage = std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xfe", 17) + "tail";
  const std::vector<std::function<void()>> readers = {
      [&] { io::read_tum_trajectory(write("g.txt", garbage)); },
      [&] { io::read_euroc_poses(write("g.csv", garbage)); },
      [&] { io::read_euroc_imu(write("g.csv", garbage)); },
      [&] { io::read_csv_poses(write("g.csv", garbage)); },
      [&] { io::read_csv_imu(write("g.csv", garbage)); },
      [&] { io::read_imu_noise(write("g.yaml", garbage)); },
      [&] { io::read_spline_description(write("g.json", garbage)); },
  };
  for (std::size_t r = 0; r < readers.size(); ++r) {
    const std::string message = test::message_of<io::FormatError>(readers[r]);
    EXPECT_FALSE(message.empty()) << r;
    EXPECT_TRUE(printable_ascii(message)) << r << ": " << message;
  }
  // A NUL inside a quoted field does not end the message: what follows it is still there.
  const std::string nul = test::message_of<io::FormatError>(
      [&] { io::read_tum_trajectory(write("nul.txt", std::string("1 0 0 0 0 0 0 ab\0cd\n", 21))); });
  EXPECT_TRUE(contains(nul, "ab\\x00cd")) << nul;
}

TEST_F(ReaderFiles, ADirectoryIsNamedAsOne) {
  const fs::path dir = dir_ / "folder.csv";
  fs::create_directories(dir);
  const std::vector<std::function<void()>> readers = {
      [&] { io::read_tum_trajectory(dir); }, [&] { io::read_euroc_poses(dir); }, [&] { io::read_euroc_imu(dir); },
      [&] { io::read_csv_poses(dir); },      [&] { io::read_csv_imu(dir); },     [&] { io::read_imu_noise(dir); },
      [&] { io::read_spline_description(dir); }};
  for (const auto& read : readers) {
    const std::string message = test::message_of<io::FileError>(read);
    EXPECT_TRUE(contains(message, "is a directory") && contains(message, dir.string())) << message;
  }
}

TEST(TimeSpan, TimesWhoseSpanOverflowsInt64AreRefusedWithTheValidRange) {
  const TextErrorAt tum = text_error_of([] {
    std::istringstream in("-9223372036.854775808 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n");
    io::read_tum_trajectory(in, "span.txt");
  });
  EXPECT_EQ(tum.line, 2u);
  EXPECT_EQ(tum.column, 1u);
  EXPECT_TRUE(contains(tum.message, "on line 1") &&
              contains(tum.message, "[-9223372036.854775808, -0.000000001] s"))
      << tum.message;
  // The largest span that fits is accepted.
  std::istringstream widest("-9223372036.854775808 0 0 0 0 0 0 1\n-0.000000001 0 0 0 0 0 0 1\n");
  EXPECT_EQ(io::read_tum_trajectory(widest, "w.txt").samples.size(), 2u);
  std::istringstream ns("#t,a\n-9223372036854775807,1\n9223372036854775807,2\n");
  EXPECT_THROW(io::read_csv_columns(ns, "ns.csv", {"t", io::TimeUnit::kNanoseconds, {"a"}}), io::TextFormatError);
}

// ---- spline JSON ----

TEST(SplineJson, DuplicateFieldsAreRefusedWithTheirLine) {
  const std::string text = "{\"format\": \"liespline-spline/1\", \"group\": \"Rn\", \"dim\": 1, \"order\": 2,\n"
                           " \"t0_ns\": 0, \"dt_ns\": 5,\n \"control_points\": [[0], [1]],\n \"t0_ns\": 7}\n";
  const std::string message = test::message_of<io::FormatError>([&] { io::parse_spline_description(text, "dup.json"); });
  EXPECT_TRUE(contains(message, "dup.json:4:") && contains(message, "duplicate field \"t0_ns\"")) << message;
  // A key inside a string value is not a field.
  EXPECT_NO_THROW(io::parse_spline_description(
      "{\"format\": \"liespline-spline/1\", \"group\": \"Rn\", \"dim\": 1, \"order\": 2, \"t0_ns\": 0, \"dt_ns\": 5, "
      "\"control_points\": [[0], [1]]}"));
}

TEST(SplineJson, ControlPointsThatWouldEvaluateToInfAreRefusedOnLoad) {
  const auto rn = [](const std::string& points, const std::string& dt = "1000000") {
    return "{\"format\": \"liespline-spline/1\", \"group\": \"Rn\", \"dim\": 1, \"order\": 4, \"t0_ns\": 0, "
           "\"dt_ns\": " + dt + ", \"control_points\": " + points + "}";
  };
  const std::string swing = test::message_of<io::FormatError>(
      [&] { io::parse_spline_description(rn("[[1e308], [-1e308], [1e308], [-1e308]]"), "swing.json"); });
  EXPECT_TRUE(contains(swing, "control points 0 and 1") && contains(swing, "would not be finite")) << swing;
  // Finite increments whose jerk overflows at a 1 ns knot spacing are refused too ...
  const std::string jerk = test::message_of<io::FormatError>(
      [&] { io::parse_spline_description(rn("[[0], [1e290], [0], [0]]", "1"), "jerk.json"); });
  EXPECT_TRUE(contains(jerk, "jerk")) << jerk;
  // ... while large values that evaluate finitely load, and do evaluate finitely.
  const auto spline = io::spline_from_description<UniformSpline<Rnd<1>, 4>>(
      io::parse_spline_description(rn("[[1e300], [1e300], [-1e300], [0]]", "1000000000")));
  for (const TimeNs t : {spline.t_min_ns(), (spline.t_min_ns() + spline.t_max_ns()) / 2, spline.t_max_ns()}) {
    const auto sample = spline.evaluate<kJerk>(t);
    EXPECT_TRUE(sample.value.vector().allFinite() && sample.body_jerk.allFinite()) << t;
  }
  // SE3 positions are checked the same way.
  EXPECT_THROW(io::parse_spline_description(
                   "{\"format\": \"liespline-spline/1\", \"group\": \"SE3\", \"order\": 2, \"t0_ns\": 0, \"dt_ns\": 1, "
                   "\"control_points\": [[0,0,0,1, 1e308,0,0], [0,0,0,1, -1e308,0,0]]}"),
               io::FormatError);
}

}  // namespace
}  // namespace liespline
