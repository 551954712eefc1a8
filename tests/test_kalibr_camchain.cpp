// Kalibr camchain.yaml / camchain-imucam.yaml: chains written here by the test (a TUM-VI-like
// stereo double-sphere rig and a EuRoC-like pinhole-radtan rig) read, written and read again bit
// for bit; the camera-IMU writer's transforms and time shift; every malformed input rejected with
// a TextFormatError naming the camera and the key.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>
#include <unistd.h>

#include "liespline/io/io_errors.hpp"
#include "liespline/io/kalibr_camchain.hpp"

namespace liespline::io {
namespace {

namespace fs = std::filesystem;

// A rigid transform with a rotation about `axis` by `angle` and translation t, as a 4x4 matrix.
Eigen::Matrix4d rigid(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.topRightCorner<3, 1>() = t;
  return T;
}

std::string matrix_yaml(const char* key, const Eigen::Matrix4d& T) {
  std::ostringstream out;
  out << std::setprecision(17) << "  " << key << ":\n";
  for (int row = 0; row < 4; ++row) {
    out << "  - [" << T(row, 0) << ", " << T(row, 1) << ", " << T(row, 2) << ", " << T(row, 3) << "]\n";
  }
  return out.str();
}

// TUM-VI-like: two 512 x 512 fisheye cameras (double sphere), IMU extrinsics and time shift.
const Eigen::Matrix4d kTumCam0Imu = rigid({0.3, -1.0, 0.2}, 1.6, {0.047, -0.047, -0.068});
const Eigen::Matrix4d kTumCam1Imu = rigid({0.2, -1.0, 0.25}, 1.58, {-0.054, -0.048, -0.069});

std::string tum_vi_camchain() {
  const Eigen::Matrix4d cam1_cam0 = kTumCam1Imu * kTumCam0Imu.inverse();
  return "cam0:\n" + matrix_yaml("T_cam_imu", kTumCam0Imu) +
         "  cam_overlaps: [1]\n"
         "  camera_model: ds\n"
         "  distortion_coeffs: []\n"
         "  distortion_model: none\n"
         "  intrinsics: [-0.19520018366331684, 0.5899797939657219, 158.28600034966977, 158.2743455478755, 254.96917764145826, 256.8981991624114]\n"
         "  resolution: [512, 512]\n"
         "  rostopic: /cam0/image_raw\n"
         "  timeshift_cam_imu: 0.0021456718899999999\n"
         "cam1:\n" + matrix_yaml("T_cam_imu", kTumCam1Imu) + matrix_yaml("T_cn_cnm1", cam1_cam0) +
         "  cam_overlaps: [0]\n"
         "  camera_model: ds\n"
         "  distortion_coeffs: []\n"
         "  distortion_model: none\n"
         "  intrinsics: [-0.19105190136571992, 0.5924289011066862, 157.82396553874634, 157.78981929109526, 252.42883716591215, 255.75773316002342]\n"
         "  resolution: [512, 512]\n"
         "  rostopic: /cam1/image_raw\n"
         "  timeshift_cam_imu: -0.0000012\n";
}

// EuRoC-like: two 752 x 480 pinhole-radtan cameras, the stereo extrinsics only.
const Eigen::Matrix4d kEurocCam1Cam0 = rigid({0.1, -0.3, 1.0}, 0.0045, {-0.110073808127187, 0.000399121547014, -0.000853702503358});

std::string euroc_camchain() {
  return "cam0:\n"
         "  camera_model: pinhole\n"
         "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
         "  distortion_model: radtan\n"
         "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
         "  resolution: [752, 480]\n"
         "  rostopic: /cam0/image_raw\n"
         "cam1:\n" + matrix_yaml("T_cn_cnm1", kEurocCam1Cam0) +
         "  camera_model: pinhole\n"
         "  intrinsics: [457.587, 456.134, 379.999, 255.238]\n"
         "  distortion_model: radtan\n"
         "  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05]\n"
         "  resolution: [752, 480]\n"
         "  rostopic: /cam1/image_raw\n";
}

class KalibrCamchainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("liespline_camchain_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write_file(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  // Writes `chain` to a file and returns its text.
  std::string write_chain(const std::string& name, const KalibrCamchain& chain) const {
    std::ostringstream out;
    write_kalibr_camchain(out, chain);
    write_file(name, out.str());
    return out.str();
  }

  // Writes `chain`, reads it back (the same values, bit for bit) and writes that again (the same text).
  void expect_exact_round_trip(const KalibrCamchain& chain) const;

  fs::path dir_;
};

void expect_transforms_identical(const std::optional<KalibrTransform>& a, const std::optional<KalibrTransform>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_TRUE(a->matrix == b->matrix) << a->matrix << "\n" << b->matrix;
  EXPECT_TRUE(a->pose.parameters() == b->pose.parameters());
}

void expect_identical(const KalibrCamchain& a, const KalibrCamchain& b) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (std::size_t i = 0; i < a.cameras.size(); ++i) {
    SCOPED_TRACE("cam" + std::to_string(i));
    // == on doubles is bit for bit here (no NaN can be read).
    const auto fields = [](const KalibrCamera& c) {
      return std::tie(c.intrinsics.kind, c.intrinsics.parameters, c.intrinsics.width, c.intrinsics.height, c.rostopic,
                      c.cam_overlaps, c.timeshift_cam_imu_ns);
    };
    EXPECT_TRUE(fields(a.cameras[i]) == fields(b.cameras[i]));
    expect_transforms_identical(a.cameras[i].T_cam_imu, b.cameras[i].T_cam_imu);
    expect_transforms_identical(a.cameras[i].T_cn_cnm1, b.cameras[i].T_cn_cnm1);
  }
}

void KalibrCamchainTest::expect_exact_round_trip(const KalibrCamchain& chain) const {
  const std::string first = write_chain("written.yaml", chain);
  const KalibrCamchain again = read_kalibr_camchain(dir_ / "written.yaml");
  expect_identical(chain, again);
  EXPECT_EQ(write_chain("written_again.yaml", again), first);
}

TEST_F(KalibrCamchainTest, TumViDoubleSphereStereoRoundTripsExactly) {
  const KalibrCamchain chain = read_kalibr_camchain(write_file("camchain.yaml", tum_vi_camchain()));
  ASSERT_EQ(chain.cameras.size(), 2u);
  const KalibrCamera& cam0 = chain.cameras[0];
  EXPECT_EQ(cam0.intrinsics.kind, CameraModelKind::kDoubleSphere);
  EXPECT_EQ(cam0.intrinsics.parameters,
            (std::vector<double>{-0.19520018366331684, 0.5899797939657219, 158.28600034966977, 158.2743455478755,
                                 254.96917764145826, 256.8981991624114}));
  EXPECT_EQ(cam0.intrinsics.width, 512);
  EXPECT_EQ(cam0.rostopic, "/cam0/image_raw");
  EXPECT_EQ(cam0.cam_overlaps, std::vector<int>{1});
  EXPECT_EQ(cam0.timeshift_cam_imu_ns, 2145672);  // 2145671.89 ns, rounded to the nearest
  EXPECT_EQ(chain.cameras[1].timeshift_cam_imu_ns, -1200);
  ASSERT_TRUE(cam0.T_cam_imu.has_value());
  EXPECT_TRUE(cam0.T_cam_imu->matrix == kTumCam0Imu);
  EXPECT_LT((cam0.T_cam_imu->pose.matrix() - kTumCam0Imu).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_FALSE(cam0.T_cn_cnm1.has_value());
  ASSERT_TRUE(chain.cameras[1].T_cn_cnm1.has_value());
  EXPECT_LT((chain.cameras[1].T_cn_cnm1->matrix - kTumCam1Imu * kTumCam0Imu.inverse()).cwiseAbs().maxCoeff(), 1e-15);

  expect_exact_round_trip(chain);
}

TEST_F(KalibrCamchainTest, EurocPinholeRadtanRoundTripsExactly) {
  const KalibrCamchain chain = read_kalibr_camchain(write_file("camchain.yaml", euroc_camchain()));
  ASSERT_EQ(chain.cameras.size(), 2u);
  EXPECT_EQ(chain.cameras[1].intrinsics.kind, CameraModelKind::kPinholeRadtan);
  EXPECT_EQ(chain.cameras[1].intrinsics.parameters[7], -3.55590700e-05);
  EXPECT_FALSE(chain.cameras[0].T_cam_imu.has_value());
  EXPECT_FALSE(chain.cameras[0].timeshift_cam_imu_ns.has_value());
  EXPECT_FALSE(chain.cameras[0].cam_overlaps.has_value());
  EXPECT_TRUE(chain.cameras[1].T_cn_cnm1->matrix == kEurocCam1Cam0);
  // The cameras project like the models they name.
  Eigen::Vector2d pixel;
  ASSERT_TRUE(chain.cameras[0].intrinsics.project(Eigen::Vector3d(0, 0, 1), &pixel));
  EXPECT_EQ(pixel, Eigen::Vector2d(367.215, 248.375));

  expect_exact_round_trip(chain);
}

TEST_F(KalibrCamchainTest, ImuCamChainHasTheCalibrationAndTheStereoTransform) {
  const KalibrCamchain chain = read_kalibr_camchain(write_file("camchain.yaml", euroc_camchain()));
  const SE3d cam0_imu = SE3d::exp((SE3d::Tangent() << -0.0216, -0.0647, 0.0098, -0.0077, 0.0154, 1.5567).finished());
  const SE3d cam1_imu = SE3d::exp((SE3d::Tangent() << -0.0198, 0.0453, 0.0078, -0.0026, 0.0122, 1.5560).finished());
  const std::vector<CameraImuCalibration> calibrations = {{cam0_imu, 1234567}, {cam1_imu, -42}};
  std::ostringstream out;
  write_kalibr_camchain_imucam(out, chain, calibrations);
  write_file("camchain-imucam.yaml", out.str());
  EXPECT_NE(out.str().find("  timeshift_cam_imu: 0.001234567"), std::string::npos) << out.str();
  const KalibrCamchain imucam = read_kalibr_camchain(dir_ / "camchain-imucam.yaml");
  ASSERT_EQ(imucam.cameras.size(), 2u);
  EXPECT_EQ(imucam.cameras[0].timeshift_cam_imu_ns, 1234567);
  EXPECT_EQ(imucam.cameras[1].timeshift_cam_imu_ns, -42);
  EXPECT_TRUE(imucam.cameras[0].T_cam_imu->matrix == cam0_imu.matrix());
  EXPECT_TRUE(imucam.cameras[1].T_cam_imu->matrix == cam1_imu.matrix());
  EXPECT_FALSE(imucam.cameras[0].T_cn_cnm1.has_value());
  // T_cn_cnm1 maps cam0 points into cam1: through the IMU frame.
  const Eigen::Vector4d point_in_cam0(0.3, -0.2, 2.5, 1.0);
  const Eigen::Vector4d via_imu = cam1_imu.matrix() * cam0_imu.inverse().matrix() * point_in_cam0;
  EXPECT_LT((imucam.cameras[1].T_cn_cnm1->matrix * point_in_cam0 - via_imu).norm(), 1e-12);
  // Intrinsics and the rest are those of the input chain.
  EXPECT_EQ(imucam.cameras[1].intrinsics.parameters, chain.cameras[1].intrinsics.parameters);
  EXPECT_EQ(imucam.cameras[1].rostopic, "/cam1/image_raw");
  // with_imu_calibration's result is what reading the written file gives.
  expect_identical(with_imu_calibration(chain, calibrations), imucam);
  EXPECT_THROW(with_imu_calibration(chain, {calibrations[0]}), InvalidArgument);
}

// Replaces the first occurrence of `from` in `text` with `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct BadInput {
  const char* what;
  std::string text;
  std::vector<std::string> message_parts;
};

TEST_F(KalibrCamchainTest, MalformedChainsNameTheCameraAndTheKey) {
  const std::string euroc = euroc_camchain();
  const std::string tum = tum_vi_camchain();
  const std::string cam1_intrinsics = "  intrinsics: [457.587, 456.134, 379.999, 255.238]\n";
  const auto euroc_resolution = [&](const std::string& value) {
    return replaced(euroc, "resolution: [752, 480]", "resolution: " + value);
  };
  // The EuRoC chain with a T_cam_imu of these rows appended to cam1.
  const auto euroc_cam1_imu = [&](const auto&... rows) { return euroc + "  T_cam_imu:\n" + ((std::string("  - ") + rows + "\n") + ...); };
  const std::vector<BadInput> cases = {
      {"missing key", replaced(euroc, cam1_intrinsics, ""), {"cam1: missing key 'intrinsics'"}},
      {"missing resolution", replaced(euroc, "  resolution: [752, 480]\n", ""), {"cam0: missing key 'resolution'"}},
      {"unknown camera model", replaced(euroc, "camera_model: pinhole", "camera_model: kb4"),
       {"cam0: camera_model 'kb4'", "pinhole-none, pinhole-radtan, pinhole-equidistant, omni-none, omni-radtan, ds-none, eucm-none"}},
      {"unknown pair", replaced(tum, "distortion_model: none", "distortion_model: radtan"),
       {"cam0:", "distortion_model 'radtan'", "ds-none"}},
      {"too few intrinsics", replaced(euroc, cam1_intrinsics, "  intrinsics: [457.587, 456.134, 379.999]\n"),
       {"cam1: intrinsics has 3 values; pinhole-radtan wants 4 [fu, fv, pu, pv]"}},
      {"ds intrinsics of pinhole", replaced(tum, "intrinsics: [-0.19520018366331684, 0.5899797939657219, ", "intrinsics: ["),
       {"cam0: intrinsics has 4 values; ds-none wants 6 [xi, alpha, fu, fv, pu, pv]"}},
      {"too many coefficients", replaced(euroc, "1.76187114e-05]", "1.76187114e-05, 0.1]"),
       {"cam0: distortion_coeffs has 5 values; pinhole-radtan wants 4 [k1, k2, r1, r2]"}},
      {"coefficients for none", replaced(tum, "distortion_coeffs: []", "distortion_coeffs: [0.1]"),
       {"cam0: distortion_coeffs has 1 values; ds-none wants 0"}},
      {"not finite", replaced(euroc, "379.999", "nan"), {"cam1: intrinsics[2] (pu)", "not finite"}},
      {"YAML's nan", replaced(euroc, "379.999", ".nan"), {"cam1: intrinsics[2] (pu)", "'.nan'"}},
      {"not a number", replaced(euroc, "0.07395907", "abc"), {"cam0: distortion_coeffs[1] (k2)"}},
      {"zero width", euroc_resolution("[0, 480]"), {"cam0: resolution width = 0 must be a whole number in [1, "}},
      {"negative height", euroc_resolution("[752, -480]"), {"cam0: resolution height = -480"}},
      {"fractional width", euroc_resolution("[752.5, 480]"), {"cam0: resolution width = 752.5"}},
      {"resolution of one value", euroc_resolution("[752]"), {"cam0: resolution must be [width, height]"}},
      {"bottom row", replaced(tum, "  - [0, 0, 0, 1]\n  cam_overlaps: [1]", "  - [0, 0, 0.5, 1]\n  cam_overlaps: [1]"),
       {"cam0: T_cam_imu bottom row is not (0, 0, 0, 1)"}},
      {"not a rotation", euroc_cam1_imu("[1.001, 0, 0, 0]", "[0, 1, 0, 0]", "[0, 0, 1, 0]", "[0, 0, 0, 1]"),
       {"cam1: T_cam_imu rotation block is not a rotation", "tolerance 1e-6"}},
      {"a reflection", euroc_cam1_imu("[-1, 0, 0, 0]", "[0, 1, 0, 0]", "[0, 0, 1, 0]", "[0, 0, 0, 1]"),
       {"cam1: T_cam_imu rotation block is not a rotation", "det must be +1"}},
      {"three rows", euroc_cam1_imu("[1, 0, 0, 0]", "[0, 1, 0, 0]", "[0, 0, 1, 0]"), {"cam1: T_cam_imu must be a 4x4 matrix"}},
      {"not finite transform", euroc_cam1_imu("[1, 0, 0, -inf]", "[0, 1, 0, 0]", "[0, 0, 1, 0]", "[0, 0, 0, 1]"),
       {"cam1: T_cam_imu[0][3]", "not finite"}},
      {"T_cn_cnm1 on cam0", replaced(euroc, "cam0:\n", "cam0:\n" + matrix_yaml("T_cn_cnm1", kEurocCam1Cam0)),
       {"cam0: T_cn_cnm1", "cam1 and later"}},
      {"gap", replaced(euroc, "cam1:", "cam2:"), {"cam2 without cam1", "cam0..camN-1"}},
      {"no cam0", replaced(euroc, "cam0:", "cam3:"), {"cam1 without cam0"}},
      {"leading zero", replaced(euroc, "cam1:", "cam01:"), {"top-level key 'cam01' is not a camera"}},
      {"other top-level key", euroc + "imu0:\n  rostopic: /imu0\n", {"top-level key 'imu0' is not a camera"}},
      {"duplicate key", replaced(euroc, cam1_intrinsics, cam1_intrinsics + cam1_intrinsics),
       {"duplicate key 'intrinsics' in cam1", "already set on line"}},
      {"duplicate camera", euroc + "cam0:\n  camera_model: pinhole\n", {"duplicate key 'cam0'"}},
      {"timeshift not a number", replaced(tum, "timeshift_cam_imu: -0.0000012", "timeshift_cam_imu: [1]"),
       {"cam1: timeshift_cam_imu"}},
      {"timeshift out of range", replaced(tum, "timeshift_cam_imu: -0.0000012", "timeshift_cam_imu: 1e12"),
       {"cam1: timeshift_cam_imu", "int64"}},
      {"overlap out of range", replaced(tum, "cam_overlaps: [0]", "cam_overlaps: [2]"),
       {"cam1: cam_overlaps[0] = 2 must be a whole number in [0, 1]"}},
      {"camera not a block", "cam0: 3\n", {"cam0: must be a block of keys"}},
      {"empty file", "", {"no keys; expected a Kalibr camchain.yaml"}},
  };
  for (const BadInput& bad : cases) {
    SCOPED_TRACE(bad.what);
    const fs::path path = write_file("bad.yaml", bad.text);
    try {
      read_kalibr_camchain(path);
      ADD_FAILURE() << "accepted:\n" << bad.text;
    } catch (const TextFormatError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path.string() + ":", 0), 0u) << message;
      for (const std::string& part : bad.message_parts) EXPECT_NE(message.find(part), std::string::npos) << message;
    }
  }
}

TEST_F(KalibrCamchainTest, WriterRefusesWhatTheReaderRejects) {
  KalibrCamchain chain = read_kalibr_camchain(write_file("camchain.yaml", euroc_camchain()));
  std::ostringstream out;
  KalibrCamchain short_of_one = chain;
  short_of_one.cameras[1].intrinsics.parameters.pop_back();
  EXPECT_THROW(write_kalibr_camchain(out, short_of_one), InvalidArgument);
  KalibrCamchain no_size = chain;
  no_size.cameras[0].intrinsics.width = 0;
  EXPECT_THROW(write_kalibr_camchain(out, no_size), InvalidArgument);
  KalibrCamchain sheared = chain;
  sheared.cameras[1].T_cn_cnm1->matrix(0, 1) = 0.1;
  EXPECT_THROW(write_kalibr_camchain(out, sheared), InvalidArgument);
  EXPECT_THROW(KalibrTransform::from_matrix(Eigen::Matrix4d::Zero()), InvalidArgument);
  // A topic that needs quotes in YAML reads back as written.
  KalibrCamchain quoted = chain;
  quoted.cameras[0].rostopic = "cam: 0 # left";
  std::ostringstream quoted_out;
  write_kalibr_camchain(quoted_out, quoted);
  std::istringstream in(quoted_out.str());
  EXPECT_EQ(read_kalibr_camchain(in, "quoted.yaml").cameras[0].rostopic, "cam: 0 # left");
}

}  // namespace
}  // namespace liespline::io
