// Readers and writers of TUM, EuRoC (ground truth, IMU), named-column CSV (values and poses) and sensor.yaml:
// exact round trips, and every rejected input raising TextFormatError at file:line:column with
// the offending text and what was expected. The shared real datasets are in test_readers_data.cpp.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "liespline/io/csv_columns.hpp"
#include "liespline/io/csv_poses.hpp"
#include "liespline/io/euroc.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/text_parsing.hpp"
#include "liespline/io/tum.hpp"
#include "test_support/text_error_checks.hpp"

namespace liespline {
namespace {

using io::TextFormatError;

using test::column_of;
using test::expect_text_error;

io::ReadResult<io::PoseSample> tum(const std::string& text, const io::ReadOptions& options = {}) {
  std::istringstream in(text);
  return io::read_tum_trajectory(in, "poses.txt", options);
}
io::ReadResult<io::ImuSample> euroc_imu(const std::string& text, const io::ReadOptions& options = {}) {
  std::istringstream in(text);
  return io::read_euroc_imu(in, "imu.csv", options);
}
io::ReadResult<io::EurocGroundTruthSample> euroc_ground_truth(const std::string& text) {
  std::istringstream in(text);
  return io::read_euroc_ground_truth(in, "gt.csv");
}
io::ImuNoise imu_noise(const std::string& text) {
  std::istringstream in(text);
  return io::read_imu_noise(in, "sensor.yaml");
}

// ---- random samples (fixed seeds) ----

// Doubles over many magnitudes, so 17-digit printing is exercised far from "nice" values.
double random_double(std::mt19937& rng) {
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  return std::ldexp(mantissa(rng), exponent(rng));
}
Eigen::Vector3d random_vector3(std::mt19937& rng) { return {random_double(rng), random_double(rng), random_double(rng)}; }
SO3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return SO3d::exp(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
}
// Strictly increasing Unix-epoch-like times with arbitrary nanoseconds.
std::vector<TimeNs> random_times(std::mt19937& rng, std::size_t count) {
  std::uniform_int_distribution<TimeNs> gap(1, 20'000'000);
  std::vector<TimeNs> times{1'403'636'579'758'555'508};
  while (times.size() < count) times.push_back(times.back() + gap(rng));
  return times;
}

// A file in the temporary directory, unique to this process.
std::filesystem::path scratch_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("liespline_" + std::to_string(::getpid()) + "_" + name);
}

std::vector<io::PoseSample> random_poses(std::mt19937& rng, std::size_t count) {
  std::vector<io::PoseSample> poses;
  for (const TimeNs t : random_times(rng, count)) poses.push_back({t, random_rotation(rng), random_vector3(rng)});
  return poses;
}

void expect_same(const SO3d& a, const SO3d& b) {
  EXPECT_EQ(a.parameters(), b.parameters()) << a.parameters().transpose() << " vs " << b.parameters().transpose();
}

// Same times, positions and quaternions, bit for bit.
void expect_same_poses(const std::vector<io::PoseSample>& read, const std::vector<io::PoseSample>& expected) {
  ASSERT_EQ(read.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(read[i].t_ns, expected[i].t_ns);
    EXPECT_EQ(read[i].position, expected[i].position);
    expect_same(read[i].rotation, expected[i].rotation);
  }
}

// ---- exact time and number text ----

TEST(TimeText, SecondsWithNineDecimalsAreExactNanoseconds) {
  const auto t = io::parse_time_text("1403636579.758555508", io::TimeUnit::kSeconds);
  ASSERT_TRUE(t.ok()) << t.error;
  EXPECT_EQ(t.value, 1'403'636'579'758'555'508);
  EXPECT_EQ(io::format_time(t.value, io::TimeUnit::kSeconds), "1403636579.758555508");
  // Fewer decimals are scaled, not rounded through a double.
  EXPECT_EQ(io::parse_time_text("1403715274.30214", io::TimeUnit::kSeconds).value, 1'403'715'274'302'140'000);
  EXPECT_EQ(io::parse_time_text("29.9985", io::TimeUnit::kSeconds).value, 29'998'500'000);
  EXPECT_EQ(io::parse_time_text("-0.000000001", io::TimeUnit::kSeconds).value, -1);
  EXPECT_EQ(io::parse_time_text("+5.", io::TimeUnit::kSeconds).value, 5'000'000'000);
  EXPECT_EQ(io::parse_time_text(".5", io::TimeUnit::kSeconds).value, 500'000'000);
}

TEST(TimeText, Int64LimitsAreReachableAndExceededRangeIsAnError) {
  constexpr TimeNs kMax = std::numeric_limits<TimeNs>::max();
  constexpr TimeNs kMin = std::numeric_limits<TimeNs>::min();
  for (const io::TimeUnit unit : {io::TimeUnit::kNanoseconds, io::TimeUnit::kSeconds}) {
    for (const TimeNs t : {kMax, kMin, TimeNs{0}, TimeNs{-1}, TimeNs{1}}) {
      const auto parsed = io::parse_time_text(io::format_time(t, unit), unit);
      ASSERT_TRUE(parsed.ok()) << parsed.error;
      EXPECT_EQ(parsed.value, t) << io::format_time(t, unit);
    }
  }
  EXPECT_EQ(io::format_time(kMin, io::TimeUnit::kSeconds), "-9223372036.854775808");
  for (const char* text : {"9223372036.854775808", "-9223372036.854775809", "9223372037"}) {
    const auto t = io::parse_time_text(text, io::TimeUnit::kSeconds);
    EXPECT_FALSE(t.ok()) << text;
    EXPECT_NE(t.error.find("does not fit in int64"), std::string::npos) << t.error;
  }
  EXPECT_FALSE(io::parse_time_text("9223372036854775808", io::TimeUnit::kNanoseconds).ok());
  EXPECT_TRUE(io::parse_time_text("-9223372036854775808", io::TimeUnit::kNanoseconds).ok());
}

TEST(TimeText, RandomTimesRoundTripInBothUnits) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<TimeNs> any(std::numeric_limits<TimeNs>::min(), std::numeric_limits<TimeNs>::max());
  for (int i = 0; i < 2000; ++i) {
    const TimeNs t = any(rng);
    for (const io::TimeUnit unit : {io::TimeUnit::kNanoseconds, io::TimeUnit::kSeconds}) {
      const std::string text = io::format_time(t, unit);
      const auto parsed = io::parse_time_text(text, unit);
      ASSERT_TRUE(parsed.ok()) << parsed.error;
      ASSERT_EQ(parsed.value, t) << text;
    }
  }
}

TEST(TimeText, MalformedTimesSayWhatIsExpected) {
  const struct {
    const char* text;
    io::TimeUnit unit;
    const char* why;
  } cases[] = {
      {"1.0000000001", io::TimeUnit::kSeconds, "more than 9 decimals"},
      {"1.5e9", io::TimeUnit::kSeconds, "unexpected character 'e'"},
      {"12.5", io::TimeUnit::kNanoseconds, "unexpected character '.'"},
      {"", io::TimeUnit::kSeconds, "no digits"},
      {"-", io::TimeUnit::kNanoseconds, "no digits"},
      {"1 2", io::TimeUnit::kNanoseconds, "unexpected character ' '"},
      {"nan", io::TimeUnit::kSeconds, "unexpected character 'n'"},
  };
  for (const auto& c : cases) {
    const auto t = io::parse_time_text(c.text, c.unit);
    EXPECT_FALSE(t.ok()) << c.text;
    EXPECT_NE(t.error.find(c.why), std::string::npos) << t.error;
    EXPECT_NE(t.error.find(c.unit == io::TimeUnit::kSeconds ? "at most 9 decimals" : "integer number of nano"),
              std::string::npos)
        << t.error;
  }
}

TEST(NumberText, SeventeenDigitsRoundTripAndMalformedNumbersAreErrors) {
  std::mt19937 rng(12);
  for (int i = 0; i < 5000; ++i) {
    const double x = random_double(rng);
    const auto parsed = io::parse_number_text(io::format_double(x));
    ASSERT_TRUE(parsed.ok()) << parsed.error;
    ASSERT_EQ(parsed.value, x) << io::format_double(x);
  }
  EXPECT_EQ(io::parse_number_text("+2.5").value, 2.5);
  EXPECT_TRUE(std::isnan(io::parse_number_text("nan").value));
  for (const char* text : {"", "1.2.3", "0x10", "+-1", "1e", "--1", "1,5"}) {
    EXPECT_FALSE(io::parse_number_text(text).ok()) << text;
  }
  EXPECT_NE(io::parse_number_text("1e400").error.find("outside the range of double"), std::string::npos);
}

// ---- TUM ----

TEST(Tum, WriterReaderRoundTripIsExact) {
  std::mt19937 rng(1);
  const std::vector<io::PoseSample> poses = random_poses(rng, 300);
  std::ostringstream out;
  io::write_tum_trajectory(out, poses);
  EXPECT_NE(out.str().find("1403636579.758555508 "), std::string::npos);  // 9 decimals
  const auto read = tum(out.str());
  expect_same_poses(read.samples, poses);
  EXPECT_EQ(read.report.data_rows, poses.size());
  EXPECT_TRUE(read.report.skipped_duplicate_lines.empty());
}

TEST(Tum, FileRoundTripAndMissingFile) {
  std::mt19937 rng(2);
  const std::vector<io::PoseSample> poses = random_poses(rng, 5);
  const auto path = scratch_file("poses.txt");
  io::write_tum_trajectory(path, poses);
  const auto read = io::read_tum_trajectory(path);
  std::filesystem::remove(path);
  ASSERT_EQ(read.samples.size(), poses.size());
  EXPECT_EQ(read.samples.back().t_ns, poses.back().t_ns);
  EXPECT_EQ(read.samples.back().position, poses.back().position);
  EXPECT_THROW(io::read_tum_trajectory(path), io::FileError);
  EXPECT_THROW(io::write_tum_trajectory(path / "no_such_dir" / "x.txt", poses), io::FileError);
}

TEST(Tum, CommentsBlankLinesTabsAndCrlfAreAccepted) {
  const auto read = tum("# ground truth\n\n1.5\t1 2 3  0 0 0 1\r\n  # indented comment\n2.25 4 5 6 0 0 1 0\n");
  ASSERT_EQ(read.samples.size(), 2u);
  EXPECT_EQ(read.samples[0].t_ns, 1'500'000'000);
  EXPECT_EQ(read.samples[1].position, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(read.samples[1].rotation.parameters(), Eigen::Vector4d(0, 0, 1, 0));  // x y z w order
}

TEST(Tum, BadNumbersAndColumnCountsNameLineAndColumn) {
  const std::string good = "1.0 0 0 0 0 0 0 1\n";
  const std::string malformed = "2.0 0 0 0.5x 0 0 0 1";
  expect_text_error([&] { tum(good + malformed); }, 2, column_of(malformed, "0.5x"), {"tz", "'0.5x'", "malformed"});
  const std::string nan_row = "2.0 0 nan 0 0 0 0 1";
  expect_text_error([&] { tum(good + nan_row); }, 2, column_of(nan_row, "nan"), {"ty", "'nan'", "not finite"});
  const std::string inf_row = "2.0 0 0 0 0 0 0 inf";
  expect_text_error([&] { tum(good + inf_row); }, 2, column_of(inf_row, "inf"), {"qw", "not finite"});
  const std::string short_row = "2.0 0 0 0 0 0 1";
  expect_text_error([&] { tum(good + short_row); }, 2, short_row.size() + 1, {"has 7 columns; expected 8", "qw"});
  const std::string long_row = "2.0 0 0 0 0 0 0 1 9";
  expect_text_error([&] { tum(good + long_row); }, 2, column_of(long_row, "9"), {"has 9 columns; expected 8"});
  const std::string bad_time = "2.0000000001 0 0 0 0 0 0 1";
  expect_text_error([&] { tum(good + bad_time); }, 2, 1, {"'2.0000000001'", "more than 9 decimals"});
}

TEST(Tum, TimesMustIncreaseAndDuplicatesFollowThePolicy) {
  const std::string text = "# c\n1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n2.0 2 0 0 0 0 0 1\n3.0 3 0 0 0 0 0 1\n";
  expect_text_error([&] { tum(text); }, 4, 1, {"repeats line 3", "2.000000000 s", "duplicates policy keep-first"});
  const auto kept = tum(text, {.duplicates = io::DuplicatePolicy::kKeepFirst});
  ASSERT_EQ(kept.samples.size(), 3u);
  EXPECT_EQ(kept.samples[1].position.x(), 1.0);  // the first of the two is kept
  EXPECT_EQ(kept.report.skipped_duplicate_lines, std::vector<std::size_t>{4});
  EXPECT_EQ(kept.report.data_rows, 4u);
  const std::string decreasing = "1.0 0 0 0 0 0 0 1\n3.0 0 0 0 0 0 0 1\n2.5 0 0 0 0 0 0 1\n";
  for (const auto policy : {io::DuplicatePolicy::kError, io::DuplicatePolicy::kKeepFirst}) {
    expect_text_error([&] { tum(decreasing, {.duplicates = policy}); }, 3, 1,
                      {"2.500000000 s is before 3.000000000 on line 2", "strictly increasing"});
  }
}

TEST(Tum, QuaternionsWithinToleranceAreNormalisedOthersNamed) {
  const double off = 5e-7;  // inside the group's 1e-6: kept bit for bit
  const auto read = tum("1.0 0 0 0 0 0 0 " + io::format_double(1.0 + off) + "\n");
  EXPECT_EQ(read.samples[0].rotation.parameters(), Eigen::Vector4d(0, 0, 0, 1));
  EXPECT_NEAR(read.report.max_quaternion_norm_error, off, 1e-15);
  const std::string far = "1.0 0 0 0 0.6 0 0 0.8001";
  const io::ReadOptions strict{.quaternion_norm_tolerance = SO3d::kUnitNormTolerance};
  expect_text_error([&] { tum(far, strict); }, 1, column_of(far, "0.6"),
                    {"has norm 1.00008", "expected |norm - 1| <= 9.9999999999999995e-07",
                     "Python keyword quaternion_norm_tolerance"});
  // The looser (default) tolerance accepts it and normalises.
  const auto loose = tum(far, {.quaternion_norm_tolerance = io::kRoundedQuaternionTolerance});
  EXPECT_NEAR(loose.samples[0].rotation.parameters().norm(), 1.0, 1e-15);
  EXPECT_NEAR(loose.samples[0].rotation.parameters()(0), 0.6 / std::hypot(0.6, 0.8001), 1e-15);
  EXPECT_NEAR(loose.report.max_quaternion_norm_error, std::hypot(0.6, 0.8001) - 1.0, 1e-15);
}

TEST(Tum, EmptyInputsAreErrors) {
  expect_text_error([&] { tum(""); }, 1, 1, {"no data rows", "timestamp tx ty tz qx qy qz qw"});
  expect_text_error([&] { tum("# a\n# b\n\n"); }, 4, 1, {"no data rows"});
}

TEST(Tum, WriterRefusesWhatTheReaderWouldReject) {
  std::vector<io::PoseSample> poses{{5, SO3d(), Eigen::Vector3d::Zero()}, {5, SO3d(), Eigen::Vector3d::Zero()}};
  std::ostringstream out;
  EXPECT_THROW(io::write_tum_trajectory(out, poses), InvalidArgument);
  poses[1].t_ns = 6;
  poses[1].position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(io::write_tum_trajectory(out, poses), InvalidArgument);
}

// ---- EuRoC ----

TEST(Euroc, GroundTruthRoundTripIsExactAndQuaternionIsWFirstInTheFile) {
  std::mt19937 rng(3);
  std::vector<io::EurocGroundTruthSample> states;
  for (const TimeNs t : random_times(rng, 200)) {
    states.push_back({t, random_rotation(rng), random_vector3(rng), random_vector3(rng), random_vector3(rng),
                      random_vector3(rng)});
  }
  std::ostringstream out;
  io::write_euroc_ground_truth(out, states);
  // The first row's fifth field is q_w.
  std::istringstream lines(out.str());
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  EXPECT_EQ(header.rfind("#timestamp [ns],p_RS_R_x [m]", 0), 0u);
  std::vector<std::string> fields;
  for (std::stringstream row(first); fields.size() < 17 && std::getline(row, fields.emplace_back(), ',');) {
  }
  EXPECT_EQ(fields[0], "1403636579758555508");
  EXPECT_EQ(io::parse_number_text(fields[4]).value, states[0].rotation.parameters()(3));

  const auto read = euroc_ground_truth(out.str());
  ASSERT_EQ(read.samples.size(), states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto& a = read.samples[i];
    const auto& b = states[i];
    EXPECT_EQ(a.t_ns, b.t_ns);
    expect_same(a.rotation, b.rotation);
    EXPECT_EQ(a.position, b.position);
    EXPECT_EQ(a.velocity, b.velocity);
    EXPECT_EQ(a.gyro_bias, b.gyro_bias);
    EXPECT_EQ(a.accel_bias, b.accel_bias);
  }
}

TEST(Euroc, ImuRoundTripIsExactThroughAFile) {
  std::mt19937 rng(4);
  std::vector<io::ImuSample> imu;
  for (const TimeNs t : random_times(rng, 500)) imu.push_back({t, random_vector3(rng), random_vector3(rng)});
  const auto path = scratch_file("imu.csv");
  io::write_euroc_imu(path, imu);
  const auto read = io::read_euroc_imu(path);
  std::filesystem::remove(path);
  ASSERT_EQ(read.samples.size(), imu.size());
  for (std::size_t i = 0; i < imu.size(); ++i) {
    EXPECT_EQ(read.samples[i].t_ns, imu[i].t_ns);
    EXPECT_EQ(read.samples[i].gyro, imu[i].gyro);
    EXPECT_EQ(read.samples[i].accel, imu[i].accel);
  }
}

TEST(Euroc, ErrorsNameLineAndColumn) {
  const std::string header = "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n";
  const std::string row1 = "1000,0,0,0,0,0,9.81\n";
  const std::string bad = "2000, 0,0,0,0,abc,9.81";
  expect_text_error([&] { euroc_imu(header + row1 + bad); }, 3, column_of(bad, "abc"), {"a_RS_S_y", "'abc'"});
  const std::string seconds_time = "2000.5,0,0,0,0,0,9.81";
  expect_text_error([&] { euroc_imu(header + row1 + seconds_time); }, 3, 1,
                    {"'2000.5'", "integer number of nanoseconds"});
  expect_text_error([&] { euroc_imu(header + row1 + "1000,0,0,0,0,0,9.81\n"); }, 3, 1, {"repeats line 2"});
  const auto kept = euroc_imu(header + row1 + "1000,0,0,0,0,0,9.81\n",
                              {.duplicates = io::DuplicatePolicy::kKeepFirst});
  EXPECT_EQ(kept.samples.size(), 1u);
  EXPECT_EQ(kept.report.skipped_duplicate_lines, std::vector<std::size_t>{3});
  expect_text_error([&] { euroc_imu(header + row1 + "3000,0,0,0,0,0\n"); }, 3, 15, {"has 6 columns; expected 7"});
  // An IMU file given to the ground-truth reader is caught at its header.
  expect_text_error([&] { euroc_ground_truth(header + row1); }, 1, 1,
                    {"header", "has 7 columns", "EuRoC ground-truth CSV has 17"});
  expect_text_error([&] { euroc_imu(""); }, 1, 1, {"empty file"});
  expect_text_error([&] { euroc_imu(header); }, 2, 1, {"no data rows"});
  // Ground-truth quaternion (w first) far from unit norm: the error points at q_w.
  const std::string gt = "5,1,2,3,0.9,0,0,0,0,0,0,0,0,0,0,0,0";
  expect_text_error([&] { euroc_ground_truth(gt); }, 1, column_of(gt, "0.9"), {"has norm 0.90000000000000002"});
  // Headerless input is accepted; a header with spaces after the commas too.
  EXPECT_EQ(euroc_imu(row1).samples.size(), 1u);
}

// ---- named-column CSV ----

TEST(CsvColumns, SelectsColumnsByNameWithOrWithoutUnit) {
  const std::string text =
      "#t [s], gyr_x [rad s^-1],gyr_y [rad s^-1],label,acc_z\n"
      "0.0035,1,2,x,3\n"
      "0.0070,4,5,y,6.5\n";
  std::istringstream in(text);
  const auto series = io::read_csv_columns(in, "broad.csv", {"t", io::TimeUnit::kSeconds, {"acc_z", "gyr_x [rad s^-1]", "gyr_y"}});
  EXPECT_EQ(series.t_ns, (std::vector<TimeNs>{3'500'000, 7'000'000}));
  EXPECT_EQ(series.value_columns, (std::vector<std::string>{"acc_z", "gyr_x [rad s^-1]", "gyr_y [rad s^-1]"}));
  ASSERT_EQ(series.values.rows(), 2);
  ASSERT_EQ(series.values.cols(), 3);
  EXPECT_EQ(series.values.row(1), Eigen::RowVector3d(6.5, 4, 5));
}

TEST(CsvColumns, ByteOrderMarkAndHeaderWithoutHash) {
  std::istringstream in("\xEF\xBB\xBFtime [ns],x\r\n5,1.5\r\n");
  const auto series = io::read_csv_columns(in, "bom.csv", {"time", io::TimeUnit::kNanoseconds, {"x"}});
  EXPECT_EQ(series.t_ns, std::vector<TimeNs>{5});
  EXPECT_EQ(series.values(0, 0), 1.5);
}

TEST(CsvColumns, ErrorsNameLineColumnAndTheHeader) {
  const std::string header = "time_ns,a,b [m],b [s]\n";
  const auto read = [&](const std::string& body, io::CsvColumnSelection selection, io::ReadOptions options = {}) {
    std::istringstream in(header + body);
    return io::read_csv_columns(in, "data.csv", selection, options);
  };
  const io::CsvColumnSelection ab{"time_ns", io::TimeUnit::kNanoseconds, {"a"}};
  expect_text_error([&] { read("1,2,3,4\n", {"time", io::TimeUnit::kNanoseconds, {"a"}}); }, 1, 1,
                    {"no column named 'time'", "'time_ns', 'a', 'b [m]', 'b [s]'"});
  expect_text_error([&] { read("1,2,3,4\n", {"time_ns", io::TimeUnit::kNanoseconds, {"b"}}); }, 1, 17,
                    {"'b' matches both column 3 'b [m]' and column 4 'b [s]'"});
  expect_text_error([&] { read("1,2,3\n", ab); }, 2, 6, {"has 3 columns; expected 4: the columns named in the header on line 1"});
  expect_text_error([&] { read("1,2x,3,4\n", ab); }, 2, 3, {"column 'a'", "'2x'", "malformed"});
  // Unselected columns are not parsed.
  EXPECT_EQ(read("1,2,junk,4\n", ab).values(0, 0), 2.0);
  expect_text_error([&] { read("1,2,3,4\n1,2,3,4\n", ab); }, 3, 1, {"repeats line 2"});
  expect_text_error([&] { read("", ab); }, 2, 1, {"no data rows"});
  std::istringstream empty("");
  expect_text_error([&] { io::read_csv_columns(empty, "e.csv", ab); }, 1, 1, {"empty file", "header line"});
}

TEST(CsvColumns, NonFiniteValuesFollowThePolicy) {
  const std::string text = "t,a,b\n1,1,2\n2,nan,3\n3,4,inf\n4,5,6\n";
  const io::CsvColumnSelection selection{"t", io::TimeUnit::kNanoseconds, {"a", "b"}};
  const auto read = [&](io::NonFinitePolicy policy) {
    std::istringstream in(text);
    return io::read_csv_columns(in, "nan.csv", selection, {.non_finite = policy});
  };
  expect_text_error([&] { read(io::NonFinitePolicy::kError); }, 3, 3, {"column 'a'", "'nan' is not finite", "--non-finite skip"});
  const auto skipped = read(io::NonFinitePolicy::kSkipRow);
  EXPECT_EQ(skipped.t_ns, (std::vector<TimeNs>{1, 4}));
  EXPECT_EQ(skipped.report.skipped_non_finite_lines, (std::vector<std::size_t>{3, 4}));
  EXPECT_EQ(skipped.values.rows(), 2);
  const auto kept = read(io::NonFinitePolicy::kKeep);
  EXPECT_EQ(kept.t_ns.size(), 4u);
  EXPECT_EQ(kept.report.kept_non_finite_lines, (std::vector<std::size_t>{3, 4}));
  EXPECT_TRUE(std::isnan(kept.values(1, 0)));
  EXPECT_TRUE(std::isinf(kept.values(2, 1)));
}

io::ReadResult<io::PoseSample> csv_poses(const std::string& text, const io::PoseCsvColumns& columns = {},
                                         const io::ReadOptions& options = {}) {
  std::istringstream in(text);
  return io::read_csv_poses(in, "poses.csv", columns, options);
}

TEST(CsvPoses, NamedColumnsInAnyOrderGiveTheSamePosesAsTumBitForBit) {
  std::mt19937 rng(5);
  std::vector<io::PoseSample> poses = random_poses(rng, 50);
  // Quaternions a little off unit, as printed files have them: both readers keep them as written.
  for (io::PoseSample& p : poses) p.rotation = SO3d::from_parameters(p.rotation.parameters() * (1.0 + 4e-7));
  std::ostringstream tum_text;
  io::write_tum_trajectory(tum_text, poses);
  // Columns permuted, with units, an unselected label and the time in seconds.
  std::string csv = "#w,t [s],label,px [m],py [m],pz [m],x,y,z\n";
  for (const io::PoseSample& p : poses) {
    const Eigen::Vector4d q = p.rotation.parameters();
    csv += io::format_double(q(3)) + "," + io::format_time(p.t_ns, io::TimeUnit::kSeconds) + ",any," +
           io::format_double(p.position.x()) + "," + io::format_double(p.position.y()) + "," +
           io::format_double(p.position.z()) + "," + io::format_double(q(0)) + "," + io::format_double(q(1)) + "," +
           io::format_double(q(2)) + "\n";
  }
  const io::PoseCsvColumns columns{"t", io::TimeUnit::kSeconds, {"px", "py", "pz", "x", "y", "z", "w"}};
  const auto from_csv = csv_poses(csv, columns);
  const auto from_tum = tum(tum_text.str());
  expect_same_poses(from_csv.samples, poses);
  expect_same_poses(from_csv.samples, from_tum.samples);
  EXPECT_EQ(from_csv.report.max_quaternion_norm_error, from_tum.report.max_quaternion_norm_error);
  EXPECT_GT(from_csv.report.max_quaternion_norm_error, 0.0);
  // The defaults are the columns `liespline eval` writes.
  const auto defaults = csv_poses("t_ns,tx,ty,tz,qx,qy,qz,qw\n7,1,2,3,0,0,1,0\n");
  ASSERT_EQ(defaults.samples.size(), 1u);
  EXPECT_EQ(defaults.samples[0].t_ns, 7);
  EXPECT_EQ(defaults.samples[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(defaults.samples[0].rotation.parameters(), Eigen::Vector4d(0, 0, 1, 0));
}

TEST(CsvPoses, BadQuaternionsNonFiniteValuesAndColumnListsAreNamed) {
  const std::string header = "t_ns,tx,ty,tz,qx,qy,qz,qw\n";
  const std::string good = "1000,0,0,0,0,0,0,1\n";
  const std::string far = "2000,0,0,0,0.6,0,0,0.8001";
  const io::ReadOptions strict{.quaternion_norm_tolerance = SO3d::kUnitNormTolerance};
  expect_text_error([&] { csv_poses(header + good + far + "\n", {}, strict); }, 3, column_of(far, "0.6"),
                    {"has norm 1.00008", "expected |norm - 1| <= 9.9999999999999995e-07"});
  const auto loose = csv_poses(header + good + far + "\n", {}, {.quaternion_norm_tolerance = io::kRoundedQuaternionTolerance});
  EXPECT_NEAR(loose.samples[1].rotation.parameters().norm(), 1.0, 1e-15);
  const std::string nan_row = "3000,0,nan,0,0,0,0,1\n";
  expect_text_error([&] { csv_poses(header + good + nan_row); }, 3, 8, {"column 'ty'", "'nan' is not finite"});
  const auto skipped = csv_poses(header + good + nan_row, {}, {.non_finite = io::NonFinitePolicy::kSkipRow});
  EXPECT_EQ(skipped.samples.size(), 1u);
  EXPECT_EQ(skipped.report.skipped_non_finite_lines, std::vector<std::size_t>{3});
  EXPECT_THROW(csv_poses(header + good, {}, {.non_finite = io::NonFinitePolicy::kKeep}), InvalidArgument);
  EXPECT_THROW(csv_poses(header + good, {"t_ns", io::TimeUnit::kNanoseconds, {"tx", "ty", "tz", "qx", "qy", "qz"}}),
               InvalidArgument);
  expect_text_error([&] { csv_poses("t_ns,tx,ty,tz,qx,qy,qz\n" + good); }, 1, 1, {"no column named 'qw'"});
  expect_text_error([&] { csv_poses(header + "2000,0,0,0,0,0,0,1\n" + good); }, 3, 1, {"is before", "line 2"});
}

// ---- sensor.yaml ----

const char* const kSensorYaml = R"(%YAML:1.0
# comment
sensor_type: imu
comment: "VI-Sensor # not a comment"
T_BS:
  cols: 4
  rows: 4
  data: [0.0, -1.0, 0.0, 0.5,   # a comment inside the list
         1.0, 0.0, 0.0, -0.25,
         0.0, 0.0, 1.0, 2.0,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 200
gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]
gyroscope_random_walk: 1.9393e-05
accelerometer_noise_density: 2.0000e-3
accelerometer_random_walk: 3.0000e-3
)";

TEST(ImuNoise, ReadsTheEurocSubsetWithOpenCvDirective) {
  const io::ImuNoise noise = imu_noise(kSensorYaml);
  EXPECT_EQ(noise.gyroscope_noise_density, 1.6968e-04);
  EXPECT_EQ(noise.gyroscope_random_walk, 1.9393e-05);
  EXPECT_EQ(noise.accelerometer_noise_density, 2.0e-3);
  EXPECT_EQ(noise.accelerometer_random_walk, 3.0e-3);
  EXPECT_EQ(noise.rate_hz, 200.0);
  ASSERT_TRUE(noise.T_BS.has_value());
  Eigen::Matrix4d expected;
  expected << 0, -1, 0, 0.5, 1, 0, 0, -0.25, 0, 0, 1, 2, 0, 0, 0, 1;
  EXPECT_EQ(*noise.T_BS, expected);
}


// Every value a noise file carries, bit for bit (T_BS apart).
void expect_same_densities_and_rate(const io::ImuNoise& read, const io::ImuNoise& written) {
  EXPECT_EQ(read.gyroscope_noise_density, written.gyroscope_noise_density);
  EXPECT_EQ(read.gyroscope_random_walk, written.gyroscope_random_walk);
  EXPECT_EQ(read.accelerometer_noise_density, written.accelerometer_noise_density);
  EXPECT_EQ(read.accelerometer_random_walk, written.accelerometer_random_walk);
  EXPECT_EQ(read.rate_hz, written.rate_hz);
}

TEST(ImuNoise, WriterReaderRoundTripIsExact) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> positive(1e-7, 1e3);
  for (int trial = 0; trial < 20; ++trial) {
    io::ImuNoise noise{positive(rng), positive(rng), positive(rng), positive(rng), positive(rng), std::nullopt};
    if (trial % 2 == 0) {
      Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
      T.topLeftCorner<3, 3>() = random_rotation(rng).matrix();
      T.topRightCorner<3, 1>() = random_vector3(rng);
      noise.T_BS = T;
    }
    std::ostringstream out;
    io::write_imu_noise(out, noise);
    ASSERT_EQ(out.str().rfind("%YAML:1.0\n", 0), 0u);
    const io::ImuNoise read = imu_noise(out.str());
    expect_same_densities_and_rate(read, noise);
    ASSERT_EQ(read.T_BS.has_value(), noise.T_BS.has_value());
    if (noise.T_BS) EXPECT_EQ(*read.T_BS, *noise.T_BS);
  }
  std::ostringstream out;
  EXPECT_THROW(io::write_imu_noise(out, io::ImuNoise{}), InvalidArgument);  // zero densities
  io::ImuNoise skewed{1, 1, 1, 1, 200, Eigen::Matrix4d::Identity()};
  (*skewed.T_BS)(0, 1) = 0.5;
  EXPECT_THROW(io::write_imu_noise(out, skewed), InvalidArgument);
}

// Kalibr's imu.yaml layout (update_rate, no T_BS) reads back bit for bit; it refuses what the
// reader would reject.
TEST(ImuNoise, KalibrLayoutRoundTripsExactly) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> positive(1e-7, 1e3);
  for (int trial = 0; trial < 20; ++trial) {
    const io::ImuNoise noise{positive(rng), positive(rng), positive(rng), positive(rng), positive(rng), std::nullopt};
    std::ostringstream out;
    io::write_kalibr_imu_noise(out, noise);
    EXPECT_NE(out.str().find("update_rate: "), std::string::npos);
    const io::ImuNoise read = imu_noise(out.str());
    expect_same_densities_and_rate(read, noise);
    EXPECT_FALSE(read.T_BS.has_value());
  }
  std::ostringstream out;
  EXPECT_THROW(io::write_kalibr_imu_noise(out, io::ImuNoise{}), InvalidArgument);  // zero densities
}

TEST(ImuNoise, KalibrStyleWithoutTransformAndWithTagAndDocumentMarkers) {
  const io::ImuNoise kalibr = imu_noise(
      "---\nrostopic: /imu0\nupdate_rate: 200.0\naccelerometer_noise_density: 0.01\n"
      "accelerometer_random_walk: 0.0002\ngyroscope_noise_density: 0.005\ngyroscope_random_walk: 4.0e-06\n...\n");
  EXPECT_EQ(kalibr.rate_hz, 200.0);
  EXPECT_EQ(kalibr.gyroscope_random_walk, 4.0e-6);
  EXPECT_FALSE(kalibr.T_BS.has_value());
  std::string tagged = kSensorYaml;
  tagged.replace(tagged.find("T_BS:"), 5, "T_BS: !!opencv-matrix");
  EXPECT_TRUE(imu_noise(tagged).T_BS.has_value());
}

TEST(ImuNoise, InvalidYamlOrValuesAreNamed) {
  const std::string base = kSensorYaml;
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  // yaml-cpp reads all of YAML: flow maps and anchors in keys we ignore are fine.
  EXPECT_EQ(imu_noise(with("sensor_type: imu", "sensor_type: {a: 1}")).rate_hz, 200.0);
  EXPECT_EQ(imu_noise(with("sensor_type: imu", "sensor_type: &a imu")).rate_hz, 200.0);
  expect_text_error([&] { imu_noise(with("rate_hz: 200", "rate_hz: -200")); }, 12, 10, {"rate_hz = -200 must be > 0"});
  expect_text_error([&] { imu_noise(with("rate_hz: 200", "rate_hz: fast")); }, 12, 10, {"rate_hz", "'fast'"});
  expect_text_error([&] { imu_noise(with("rate_hz: 200", "rate_hz: [200]")); }, 12, 10, {"must be a single value"});
  expect_text_error([&] { imu_noise(with("rate_hz: 200\n", "")); }, 16, 1, {"missing key 'rate_hz'", "update_rate"});
  expect_text_error([&] { imu_noise(with("comment:", "rate_hz: 1\ncomment:")); }, 13, 1,
                    {"duplicate key 'rate_hz'", "already set on line 4"});
  expect_text_error([&] { imu_noise(with("0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 1.0]")); }, 8, 9, {"has 15 values; expected 16"});
  expect_text_error([&] { imu_noise(with("0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 0.0, 2.0]")); }, 11, 10, {"bottom row"});
  expect_text_error([&] { imu_noise(with("data: [0.0, -1.0", "data: [0.0, -2.0")); }, 8, 10, {"not a rotation"});
  expect_text_error([&] { imu_noise(base + "---\nrate_hz: 1\n"); }, 18, 1, {"second document"});
  expect_text_error([&] { imu_noise("# nothing\n"); }, 2, 1, {"no keys"});
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"  cols: 4", "\tcols: 4"}, {"sensor_type: imu", "- imu"}, {"  rows: 4", "    rows: 4"},
           {"0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 0.0, 1.0"}}) {
    try {
      imu_noise(with(from, to));
      ADD_FAILURE() << "accepted: " << to;
    } catch (const io::TextFormatError& e) {
      EXPECT_GE(e.line(), 3u) << e.what();  // at or after the edited line (3 or later)
    }
  }
}

// ---- robustness: corrupted inputs give a FormatError or a result, nothing else ----

TEST(Readers, RandomlyCorruptedInputsOnlyRaiseFormatErrors) {
  std::mt19937 rng(99);
  std::vector<io::PoseSample> poses = random_poses(rng, 4);
  std::ostringstream tum_text, imu_text;
  io::write_tum_trajectory(tum_text, poses);
  io::write_euroc_imu(imu_text, std::vector<io::ImuSample>{{1, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)},
                                                           {2, Eigen::Vector3d(7, 8, 9), Eigen::Vector3d(0, 1, 2)}});
  const std::string alphabet = "0123456789.,-+eE# \t\r\n[]:%nai!{'\"";
  const std::vector<std::function<void(const std::string&)>> readers = {
      [](const std::string& text) { tum(text); },
      [](const std::string& text) { euroc_imu(text); },
      [](const std::string& text) { euroc_ground_truth(text); },
      [](const std::string& text) { imu_noise(text); },
      [](const std::string& text) {
        std::istringstream in(text);
        io::read_csv_columns(in, "x.csv", {"timestamp [ns]", io::TimeUnit::kNanoseconds, {"w_RS_S_x", "a_RS_S_z"}});
      },
      [](const std::string& text) { csv_poses(text); },
  };
  std::ostringstream pose_csv;
  pose_csv << "t_ns,tx,ty,tz,qx,qy,qz,qw\n";
  for (const io::PoseSample& p : poses) {
    pose_csv << p.t_ns << ',' << io::format_double(p.position.x()) << ",0,0," << io::format_double(p.rotation.parameters()(0))
             << ',' << io::format_double(p.rotation.parameters()(1)) << ',' << io::format_double(p.rotation.parameters()(2))
             << ',' << io::format_double(p.rotation.parameters()(3)) << '\n';
  }
  const std::vector<std::string> inputs = {tum_text.str(), imu_text.str(), imu_text.str(), kSensorYaml, imu_text.str(),
                                           pose_csv.str()};
  std::size_t accepted = 0, rejected = 0;
  for (std::size_t r = 0; r < readers.size(); ++r) {
    for (int trial = 0; trial < 400; ++trial) {
      std::string text = inputs[r];
      std::uniform_int_distribution<std::size_t> letter(0, alphabet.size() - 1);
      for (int edits = 1 + trial % 4; edits > 0 && !text.empty(); --edits) {
        const std::size_t at = std::uniform_int_distribution<std::size_t>(0, text.size() - 1)(rng);
        if (trial % 3 == 0) {
          text.erase(at, 1);
        } else {
          text[at] = alphabet[letter(rng)];
        }
      }
      try {
        readers[r](text);
        ++accepted;
      } catch (const io::FormatError&) {
        ++rejected;
      }  // anything else escapes and fails the test
    }
  }
  EXPECT_GT(rejected, 0u);
  EXPECT_GT(accepted, 0u);  // some edits are harmless (a digit for a digit)
}

}  // namespace
}  // namespace liespline
