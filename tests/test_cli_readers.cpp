// The readers through the tool (issue 12, items 6 and 7): `fit --pose-format euroc` on mocap0,
// --non-finite, the IMU as named-column CSV with units and its noise from options or a Kalibr
// imu.yaml, the quaternion tolerance in --help, and bad input (BOM in eval --times, binary bytes,
// directories, a spline that would evaluate to inf) with exit 1 and a message.

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support/cli_fixture.hpp"

namespace liespline::test {
namespace {

class CliReaders : public CliTest {
 protected:
  // 2 s of a resting body at 100 Hz in the EuRoC mocap0 layout; row `nan_row` (0-based) is a dropout.
  fs::path mocap(const std::string& name, int nan_row = -1) const {
    std::string text = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n";
    for (int i = 0; i < 200; ++i) {
      const std::string t = std::to_string(1'000'000'000LL + 10'000'000LL * i);
      text += t + (i == nan_row ? ",nan,nan,nan,nan,nan,nan,nan\n" : ",0.5,0.25,1,1,0,0,0\n");
    }
    return file(name, text);
  }
  // The same 2 s of rest seen by a 200 Hz IMU, in degrees per second and g.
  fs::path resting_imu_csv(const std::string& name) const {
    std::string text = "t [ns],gx [deg/s],gy [deg/s],gz [deg/s],ax [g],ay [g],az [g]\n";
    for (int i = 0; i < 400; ++i) text += std::to_string(1'000'000'000LL + 5'000'000LL * i) + ",0,0,0,0,0,1\n";
    return file(name, text);
  }
  std::string out() const { return " --out " + quoted(dir_ / "out.json"); }
};

bool printable_ascii(const std::string& text) {
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20 && c != '\n') || byte >= 0x7f) return false;
  }
  return true;
}

TEST_F(CliReaders, EurocMocapWithDropoutsFitsWithNonFiniteSkip) {
  const std::string poses = "fit --quiet --pose-format euroc --poses " + quoted(mocap("mocap0.csv", 57));
  const ToolRun strict = run(poses + out());
  EXPECT_EQ(strict.status, 1);
  EXPECT_NE(strict.err.find("mocap0.csv:59:"), std::string::npos) << strict.err;  // header + 57 rows before it
  EXPECT_NE(strict.err.find("--non-finite skip"), std::string::npos) << strict.err;
  EXPECT_EQ(strict.err.find("NonFinitePolicy"), std::string::npos) << strict.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.json"));

  const ToolRun skipped = run("fit --pose-format euroc --poses " + quoted(mocap("mocap0.csv", 57)) +
                              " --non-finite skip --report-json " + quoted(dir_ / "r.json") + out());
  ASSERT_EQ(skipped.status, 0) << skipped.err;
  EXPECT_NE(skipped.out.find("199 read"), std::string::npos) << skipped.out;
  EXPECT_NE(skipped.out.find("1 rows with nan/inf skipped (first on line 59)"), std::string::npos) << skipped.out;
  const auto report = nlohmann::json::parse(read_text(dir_ / "r.json"));
  EXPECT_EQ(report["input"]["pose_non_finite_skipped"], 1);
  EXPECT_EQ(report["input"]["poses_read"], 199);

  const ToolRun wrong = run(poses + " --non-finite keep" + out());
  EXPECT_EQ(wrong.status, 2) << wrong.err;
  EXPECT_NE(wrong.err.find("keep"), std::string::npos) << wrong.err;
}

TEST_F(CliReaders, ImuCsvWithUnitsAndNoiseFromOptionsOrKalibrYaml) {
  const std::string base = "fit --pose-format euroc --poses " + quoted(mocap("mocap0.csv")) + " --imu " +
                           quoted(resting_imu_csv("imu.csv")) + " --imu-format csv --imu-csv-time-column t " +
                           "--imu-csv-columns gx,gy,gz,ax,ay,az --no-estimate-biases";
  const std::string noise = " --gyroscope-noise-density 1e-3 --gyroscope-random-walk 1e-5 "
                            "--accelerometer-noise-density 1e-2 --accelerometer-random-walk 1e-4 --imu-rate 200";
  const ToolRun from_options = run(base + noise + " --report-json " + quoted(dir_ / "r.json") + out());
  ASSERT_EQ(from_options.status, 0) << from_options.err;
  EXPECT_NE(from_options.out.find("noise --gyroscope-noise-density 0.001"), std::string::npos) << from_options.out;
  const auto report = nlohmann::json::parse(read_text(dir_ / "r.json"));
  EXPECT_EQ(report["input"]["imu_read"], 400);

  const fs::path kalibr = file("imu.yaml",
                               "accelerometer_noise_density: 1e-2\naccelerometer_random_walk: 1e-4\n"
                               "gyroscope_noise_density: 1e-3\ngyroscope_random_walk: 1e-5\nrostopic: /imu0\n"
                               "update_rate: 200.0\n");
  const ToolRun from_yaml = run(base + " --imu-noise " + quoted(kalibr) + " --gyroscope-noise-density 2e-3" + out());
  ASSERT_EQ(from_yaml.status, 0) << from_yaml.err;
  EXPECT_NE(from_yaml.out.find("imu.yaml with --gyroscope-noise-density 0.002"), std::string::npos) << from_yaml.out;

  const ToolRun partial = run(base + " --gyroscope-noise-density 1e-3 --imu-rate 200" + out());
  EXPECT_EQ(partial.status, 2);
  EXPECT_NE(partial.err.find("missing: --gyroscope-random-walk, --accelerometer-noise-density, "
                             "--accelerometer-random-walk"),
            std::string::npos)
      << partial.err;
  const ToolRun without_imu = run("fit --poses " + quoted(file("p.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n")) +
                                  " --imu-rate 200" + out());
  EXPECT_EQ(without_imu.status, 2);
  EXPECT_NE(without_imu.err.find("needs --imu"), std::string::npos) << without_imu.err;
  const ToolRun bad_unit = run("fit --pose-format euroc --poses " + quoted(mocap("m.csv")) + " --imu " +
                               quoted(file("rpm.csv", "t_ns,gyro_x [rpm],gyro_y,gyro_z,accel_x,accel_y,accel_z\n1,0,0,0,0,0,1\n")) +
                               " --imu-format csv" + noise + " --out " + quoted(dir_ / "rpm.json"));
  EXPECT_EQ(bad_unit.status, 1);
  EXPECT_NE(bad_unit.err.find("rpm.csv:1:6:"), std::string::npos) << bad_unit.err;
  EXPECT_FALSE(fs::exists(dir_ / "rpm.json"));
}

// BROAD: poses and IMU from one named-column CSV with units, across its mocap dropout (118 NaN
// rows from line 9894, t = 64.62..65.03 s, see test_readers_data), with the noise from the command
// line. Sanitizer and Debug builds (LIESPLINE_SHORT_FITS) fit 2.5 s around the dropout instead of
// 10 s (343 s under ASan+UBSan at -O0); the checks are the same.
#ifdef LIESPLINE_SHORT_FITS
constexpr double kBroadFromS = 33.5, kBroadDurationS = 2.5;  // the file starts at t = 30.0 s
#else
constexpr double kBroadFromS = 30.0, kBroadDurationS = 10.0;
#endif
constexpr double kBroadImuRateHz = 286.0;

TEST_F(CliReaders, SharedBroadRecordingFitsFromTheCommandLine) {
  const fs::path data = shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "LIESPLINE_SHARED_DIR/data is absent; the BROAD test needs it";
  const std::string csv = quoted(data / "broad/21_undisturbed_fast_combined_30-100s.csv");
  const ToolRun r = run("fit --quiet --pose-format csv --poses " + csv +
                        " --csv-time-column t --csv-columns opt_px,opt_py,opt_pz,opt_qx,opt_qy,opt_qz,opt_qw"
                        " --imu " + csv + " --imu-format csv --imu-csv-time-column t"
                        " --imu-csv-columns gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z --gyroscope-noise-density 2e-3"
                        " --gyroscope-random-walk 1e-5 --accelerometer-noise-density 2e-2"
                        " --accelerometer-random-walk 1e-4 --imu-rate 286 --non-finite skip --smoothness acceleration"
                        " --from " + std::to_string(kBroadFromS) + " --duration " + std::to_string(kBroadDurationS) +
                        " --report-json " + quoted(dir_ / "r.json") + out());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto input = nlohmann::json::parse(read_text(dir_ / "r.json"))["input"];
  EXPECT_EQ(input["pose_non_finite_skipped"], 118);
  EXPECT_EQ(input["imu_non_finite_skipped"], 0);  // the IMU columns have no NaN
  EXPECT_EQ(input["imu_read"].get<int>(), input["poses_read"].get<int>() + 118);
  EXPECT_GT(input["imu_used"].get<int>(), 0.9 * kBroadDurationS * kBroadImuRateHz);
}

TEST_F(CliReaders, HelpStatesTheOneQuaternionTolerance) {
  const ToolRun help = run("fit --help");
  ASSERT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("up to 0.001"), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find("1e-6"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--non-finite"), std::string::npos) << help.out;
}

TEST_F(CliReaders, EvalTimesWithAByteOrderMarkAreReadLikeEveryOtherFile) {
  const fs::path spline = file("s.json",
                               "{\"format\": \"liespline-spline/1\", \"group\": \"Rn\", \"dim\": 1, \"order\": 2, "
                               "\"t0_ns\": 0, \"dt_ns\": 1000, \"control_points\": [[0], [1], [3]]}\n");
  const ToolRun r = run("eval " + quoted(spline) + " --times " + quoted(file("t.txt", "\xEF\xBB\xBF" "0\n1500\n")));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n1500,"), std::string::npos) << r.out;
  // A BOM in the spline file too.
  const ToolRun bom_spline = run("info " + quoted(file("b.json", "\xEF\xBB\xBF" + read_text(spline))));
  EXPECT_EQ(bom_spline.status, 0) << bom_spline.err;
}

TEST_F(CliReaders, BadInputFilesExitOneWithAMessage) {
  fs::create_directories(dir_ / "folder");
  const ToolRun dir_poses = run("fit --poses " + quoted(dir_ / "folder") + out());
  EXPECT_EQ(dir_poses.status, 1);
  EXPECT_NE(dir_poses.err.find("is a directory"), std::string::npos) << dir_poses.err;
  const ToolRun dir_spline = run("eval " + quoted(dir_ / "folder") + " --rate 10");
  EXPECT_EQ(dir_spline.status, 1);
  EXPECT_NE(dir_spline.err.find("is a directory"), std::string::npos) << dir_spline.err;

  const fs::path garbage = file("garbage.txt", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xfe tail", 22));
  const ToolRun binary = run("fit --poses " + quoted(garbage) + out());
  EXPECT_EQ(binary.status, 1);
  EXPECT_NE(binary.err.find("garbage.txt:1:"), std::string::npos) << binary.err;
  EXPECT_TRUE(printable_ascii(binary.err)) << binary.err;

  const ToolRun span = run("fit --poses " +
                           quoted(file("span.txt", "-9223372036.854775808 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n")) + out());
  EXPECT_EQ(span.status, 1);
  EXPECT_NE(span.err.find("span.txt:2:1:"), std::string::npos) << span.err;
  EXPECT_NE(span.err.find("valid times here are [-9223372036.854775808, -0.000000001] s"), std::string::npos) << span.err;

  const fs::path huge = file("huge.json",
                             "{\"format\": \"liespline-spline/1\", \"group\": \"Rn\", \"dim\": 1, \"order\": 2, "
                             "\"t0_ns\": 0, \"dt_ns\": 1000, \"control_points\": [[1e308], [-1e308]]}\n");
  const ToolRun inf = run("eval " + quoted(huge) + " --rate 1000000");
  EXPECT_EQ(inf.status, 1);
  EXPECT_NE(inf.err.find("would not be finite"), std::string::npos) << inf.err;
  EXPECT_EQ(inf.out.find("inf"), std::string::npos) << inf.out;

  const ToolRun duplicate = run("info " + quoted(file("dup.json",
                                                      "{\"format\": \"liespline-spline/1\", \"group\": \"Rn\", \"dim\": 1,\n"
                                                      "\"order\": 2, \"t0_ns\": 0, \"dt_ns\": 1000,\n"
                                                      "\"control_points\": [[0], [1]], \"order\": 3}\n")));
  EXPECT_EQ(duplicate.status, 1);
  EXPECT_NE(duplicate.err.find("dup.json:3: duplicate field \"order\""), std::string::npos) << duplicate.err;
}

}  // namespace
}  // namespace liespline::test
