// Reprojection (corner) residuals: analytic Jacobians against central differences on the manifold
// of every block and against the autodiff twin (one order per pose model), both pose models, every
// camera model, with extrinsics, target pose, intrinsics, rolling-shutter line delay and camera
// time offset estimated or fixed; near-identity and large rotations; at both ends of a segment.

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "liespline/camera/camera_models.hpp"
#include "liespline/optimisation/residuals/corner_frame.hpp"
#include "liespline/optimisation/residuals/corner_residual.hpp"
#include "liespline/optimisation/residuals/segment_batch.hpp"
#include "test_support/residual_test_helpers.hpp"

namespace liespline {
namespace {

using test::Blocks;
using test::expect_consistent;
using test::random_blocks;
using test::random_weight;

template <class Model>
class CornerResiduals : public ::testing::Test {};
TYPED_TEST_SUITE(CornerResiduals, test::PoseModels);

// Intrinsics of a 512 × 512 camera per model, in Kalibr's order, with mild distortion.
template <class Camera>
Eigen::Matrix<double, Camera::kParameterCount, 1> test_intrinsics();

// The trajectory's pose at the residual's evaluation time, from the trajectory blocks.
template <class Residual, class Model>
SE3d trajectory_pose(const Blocks& blocks, double u, double inv_dt) {
  constexpr PoseNeeds kNeeds{.rotation = true, .position = true};
  const auto pointers = blocks.pointers();
  const PoseKinematics<double> k = Model::template kinematics<kNeeds>(pointers.data(), u, inv_dt);
  return SE3d(k.rotation, k.position);
}

// Parameter blocks around a rig looking at corners about 1 m ahead, the fixed calibration, and
// corners placed where the camera sees them: control points turned by random rotations of a
// given size, at normalised time u of segment 3 (Δt = 40 ms).
template <class Model, class Camera, CameraResidualOptions Options>
struct CornerScene {
  using Residual = CornerResidual<Model, Camera, Options>;
  using Layout = typename Residual::Layout;
  static constexpr double kRow = 300.0;

  CornerScene(std::mt19937& rng, double rotation_scale, double u) : blocks(random_blocks<Layout>(rng)), at{3, u, 25.0} {
    for (int b = 0; b < Residual::kTrajectoryBlocks; ++b) {
      auto& v = blocks.values[static_cast<std::size_t>(b)];
      if (v.size() == 7 || v.size() == 4) {
        const SO3d R = test::random_rotation(rng, rotation_scale);
        for (int c = 0; c < 4; ++c) v[static_cast<std::size_t>(c)] = R.parameters()[c];
      }
    }
    fixed.camera_from_imu = SE3d(test::random_rotation(rng, 0.3), Eigen::Vector3d(0.05, -0.02, 0.01));
    fixed.world_from_target = SE3d(test::random_rotation(rng, 0.2), Eigen::Vector3d(0.1, 0.0, -0.05));
    fixed.intrinsics = test_intrinsics<Camera>();
    fixed.line_delay_s = 2e-5;
    double tau = 0.0, line_delay = fixed.line_delay_s;
    if constexpr (Options.estimate_extrinsics) {
      const auto p = fixed.camera_from_imu.parameters();
      blocks.values[Residual::kExtrinsicsBlock].assign(p.data(), p.data() + 7);
    }
    if constexpr (Options.estimate_target_pose) {
      const auto p = fixed.world_from_target.parameters();
      blocks.values[Residual::kTargetPoseBlock].assign(p.data(), p.data() + 7);
    }
    if constexpr (Options.estimate_intrinsics) {
      blocks.values[Residual::kIntrinsicsBlock].assign(fixed.intrinsics.data(),
                                                       fixed.intrinsics.data() + Camera::kParameterCount);
    }
    if constexpr (Options.estimate_line_delay) {
      line_delay = 2.4e-5;
      blocks.values[Residual::kLineDelayBlock] = {line_delay};
    }
    if constexpr (Options.estimate_time_offset) {
      tau = 0.004;
      blocks.values[Residual::kTimeOffsetBlock] = {tau};
    }
    const double moved = tau + (Options.estimate_line_delay ? kRow * (line_delay - fixed.line_delay_s) : 0.0);
    imu_pose = trajectory_pose<Residual, Model>(blocks, u + moved * at.inv_dt, at.inv_dt);
  }

  /// A corner the camera sees at p_c ≈ (0.15, −0.1, 1) m (± spread), measured at `measured`.
  Residual corner(std::mt19937& rng, const Eigen::Vector2d& measured, double row = kRow, double spread = 0.05) const {
    const Eigen::Vector3d p_c = Eigen::Vector3d(0.15, -0.1, 1.0) + spread * test::random_vector<Eigen::Vector3d>(rng);
    const Eigen::Vector3d corner =
        (fixed.world_from_target.inverse() * imu_pose * fixed.camera_from_imu.inverse()).act(p_c);
    return Residual(at, corner, measured, random_weight<2>(rng), fixed, row);
  }

  Blocks blocks;
  SegmentLocation at;
  CameraCalibration<Camera> fixed;
  SE3d imu_pose;
};

// One configuration of the checks: camera, options, and how far the control points turn.
template <class Model, class Camera, CameraResidualOptions Options>
void check_corner_residual(std::mt19937& rng, double rotation_scale, double u) {
  using Scene = CornerScene<Model, Camera, Options>;
  using Residual = typename Scene::Residual;
  const Scene scene(rng, rotation_scale, u);
  const Residual residual = scene.corner(rng, Eigen::Vector2d(260.0, 240.0));
  // Central-difference steps per block. The pixels are ~300, so each residual carries a round-off
  // of ~1e-13 px and a step h adds ~1e-13/h to the difference: at a segment's end a control point's
  // Jacobian can be ~1e-4 px/rad, which needs h = 1e-5 for the trajectory (the truncation error,
  // ∝ h², stays far below). A step of 1e-6 s/row in the line delay would move the time by 0.3 ms
  // at row 300 (truncation error 5e-5 relative); 1e-9 s/row moves it by 0.3 µs, like the τ step.
  std::vector<double> steps(static_cast<std::size_t>(Residual::Layout::count), 1e-6);
  std::fill_n(steps.begin(), Residual::kTrajectoryBlocks, 1e-5);
  if constexpr (Options.estimate_line_delay) steps[Residual::kLineDelayBlock] = 1e-9;
  expect_consistent<test::autodiff_twin_for<Model>>(residual, scene.blocks, steps);
}

template <class Model, CameraResidualOptions Options>
void check_every_camera(std::mt19937& rng, double rotation_scale, double u) {
  CameraModelTypes::for_each([&]<class Camera>() {
    SCOPED_TRACE(std::string(Camera::kCameraModel) + "-" + std::string(Camera::kDistortionModel));
    check_corner_residual<Model, Camera, Options>(rng, rotation_scale, u);
  });
}

constexpr CameraResidualOptions kEverything{.estimate_extrinsics = true, .estimate_target_pose = true,
                                            .estimate_intrinsics = true, .estimate_line_delay = true,
                                            .estimate_time_offset = true};
constexpr CameraResidualOptions kCalibration{};  // T_c_i and τ_c: the Table 3 setting
constexpr CameraResidualOptions kTrajectoryOnly{.estimate_extrinsics = false, .estimate_time_offset = false};

TYPED_TEST(CornerResiduals, EveryBlockEveryCameraModel) {
  std::mt19937 rng(41);
  check_every_camera<TypeParam, kEverything>(rng, 0.5, 0.37);
  check_every_camera<TypeParam, kCalibration>(rng, 0.5, 0.81);
  check_every_camera<TypeParam, kTrajectoryOnly>(rng, 0.5, 0.55);
}

TYPED_TEST(CornerResiduals, NearIdentityAndLargeRotationsAtSegmentEnds) {
  std::mt19937 rng(43);
  for (const double u : {0.0, 1.0 - 1e-9}) {
    check_every_camera<TypeParam, kEverything>(rng, 1e-7, u);  // control points within 1e-7 rad of each other
    check_every_camera<TypeParam, kEverything>(rng, 2.5, u);   // and apart by up to 2.5 rad
  }
}

// One camera frame is one Ceres block (SegmentBatchCostFunction): its rows are the per-corner
// residuals and Jacobians, and a Huber loss inside it acts per corner (the cost and gradient of
// the problem equal those of one block per corner with the loss on each). The batch evaluates
// the trajectory once for consecutive corners at the same time: all of a global-shutter image
// (kCalibration), and pairs of corners on the same row with a rolling shutter (kRollingShutter:
// rows 300, 300, 310, 310, ...), which must give each corner its own row's time.
constexpr CameraResidualOptions kRollingShutter{.estimate_line_delay = true};

template <CameraResidualOptions Options>
void expect_frame_block_equals_corner_blocks() {
  using Scene = CornerScene<SplitPoseModel<4>, DoubleSphereCamera, Options>;
  using Residual = typename Scene::Residual;
  std::mt19937 rng(53);
  const Scene scene(rng, 0.5, 0.6);
  std::vector<Residual> corners;
  for (int n = 0; n < 12; ++n) {
    corners.push_back(scene.corner(rng, Eigen::Vector2d(255, 255) + test::random_vector<Eigen::Vector2d>(rng, 40.0),
                                   Scene::kRow + 10.0 * (n / 2)));
  }
  const SegmentBatchCostFunction<Residual> frame(corners);
  ASSERT_EQ(frame.num_residuals(), 24);
  const test::Evaluation batch = test::evaluate(frame, scene.blocks);
  for (std::size_t n = 0; n < corners.size(); ++n) {
    const test::Evaluation single = test::evaluate(*make_analytic_cost_function(corners[n]), scene.blocks);
    EXPECT_TRUE(test::matrices_near(batch.residual.segment(2 * n, 2), single.residual, 0.0, 1e-12 * 300));
    for (std::size_t b = 0; b < single.tangent_jacobians.size(); ++b) {
      const double scale = std::max(1.0, single.tangent_jacobians[b].cwiseAbs().maxCoeff());
      EXPECT_TRUE(test::matrices_near(batch.tangent_jacobians[b].middleRows(2 * n, 2), single.tangent_jacobians[b],
                                      0.0, 1e-12 * scale))
          << "corner " << n << ", block " << b;
    }
  }
  // The loss: quadratic on some corners, robust on others (scale 1 px² against residuals of ~40 px).
  ceres::HuberLoss huber(1.0);
  const auto cost_and_gradient = [&](bool batched) {
    const auto [cost, gradient] =
        test::problem_cost_and_gradient(scene.blocks, [&](ceres::Problem& problem, const std::vector<double*>& pointers) {
          if (batched) {
            problem.AddResidualBlock(new SegmentBatchCostFunction<Residual>(corners, &huber), nullptr, pointers);
          } else {
            for (const Residual& r : corners) problem.AddResidualBlock(make_analytic_cost_function(r).release(), &huber, pointers);
          }
        });
    return std::pair{cost, Eigen::Map<const Eigen::VectorXd>(gradient.data(), Eigen::Index(gradient.size())).eval()};
  };
  const auto [cost_per_corner, gradient_per_corner] = cost_and_gradient(false);
  const auto [cost_per_frame, gradient_per_frame] = cost_and_gradient(true);
  EXPECT_NEAR(cost_per_frame, cost_per_corner, 1e-9 * cost_per_corner);
  EXPECT_TRUE(test::matrices_near(gradient_per_frame, gradient_per_corner, 1e-9, 0.0));
}

TEST(CornerResidual, OneFrameIsOneBlockWithTheLossPerCorner) {
  static_assert(SharedTrajectoryResidual<CornerResidual<SplitPoseModel<4>, DoubleSphereCamera, kCalibration>>);
  expect_frame_block_equals_corner_blocks<kCalibration>();
}

TEST(CornerResidual, RollingShutterRowsInOneBlockEachHaveTheirTime) {
  expect_frame_block_equals_corner_blocks<kRollingShutter>();
}

// A frame as one CornerFrameCostFunction of 7 rows (7 + P with the P intrinsics estimated): the
// cost, gradient and Gauss–Newton matrix of one analytic block per corner with Ceres' Huber loss
// on each (its corrector: √ρ′·J for ρ″ ≤ 0), with some corners beyond the Huber scale and some
// inside, for both pose models. With the intrinsics held constant (the calibration's default),
// the frame leaves their rows out and the rest is unchanged. One frame does not determine the
// intrinsics and its pose together (a plane seen once), so its A is near singular there.
constexpr CameraResidualOptions kCalibrationWithIntrinsics{.estimate_intrinsics = true};

template <class Model, CameraResidualOptions Options>
void expect_compressed_frame_equals_corner_blocks(bool intrinsics_constant) {
  using Scene = CornerScene<Model, DoubleSphereCamera, Options>;
  using Residual = typename Scene::Residual;
  std::mt19937 rng(59);
  const Scene scene(rng, 0.5, 0.3);
  std::vector<Residual> corners;
  // With the intrinsics, corners over much of the image (± 0.4 m at 1 m), as a target fills it:
  // a clump determines the intrinsics and the pose together too poorly (directions dropped).
  const double spread = Options.estimate_intrinsics ? 0.4 : 0.05;
  for (int n = 0; n < 20; ++n) {
    corners.push_back(scene.corner(rng, Eigen::Vector2d(255, 255) + test::random_vector<Eigen::Vector2d>(rng, 40.0),
                                   Scene::kRow, spread));
  }
  const bool with_intrinsics = Options.estimate_intrinsics && !intrinsics_constant;
  const CornerFrameCostFunction<Residual> frame_block(corners, nullptr, with_intrinsics);
  EXPECT_EQ(frame_block.num_residuals(), with_intrinsics ? 7 + DoubleSphereCamera::kParameterCount : 7);
  // The Huber scale at the median residual norm (in ρ's units, the squared norm): half of the
  // corners on each side.
  std::vector<double> norms;
  for (const Residual& r : corners) {
    Eigen::Vector2d e;
    const auto p = scene.blocks.pointers();
    r(p.data(), e.data());
    norms.push_back(e.norm());
  }
  std::nth_element(norms.begin(), norms.begin() + 10, norms.end());
  const double huber_scale = norms[10];
  ceres::HuberLoss huber(huber_scale);
  const auto normal_equations = [&](bool compressed, ceres::LossFunction* loss) {
    return test::problem_normal_equations(scene.blocks, [&](ceres::Problem& problem, const std::vector<double*>& pointers) {
      if (compressed) {
        problem.AddResidualBlock(new CornerFrameCostFunction<Residual>(corners, loss, with_intrinsics), nullptr, pointers);
      } else {
        for (const Residual& r : corners) problem.AddResidualBlock(make_analytic_cost_function(r).release(), loss, pointers);
      }
      if constexpr (Options.estimate_intrinsics) {
        if (intrinsics_constant) problem.SetParameterBlockConstant(pointers[Residual::kIntrinsicsBlock]);
      }
    });
  };
  // The columns compared: all, or all but the intrinsics' when they are held constant.
  std::vector<Eigen::Index> columns;
  for (int i = 0; i < Residual::Layout::tangent_size; ++i) {
    bool intrinsic = false;
    if constexpr (Options.estimate_intrinsics) {
      const int first = Residual::Layout::tangent_offsets[Residual::kIntrinsicsBlock];
      intrinsic = i >= first && i < first + DoubleSphereCamera::kParameterCount;
    }
    if (!(intrinsic && intrinsics_constant)) columns.push_back(i);
  }
  for (ceres::LossFunction* loss : {static_cast<ceres::LossFunction*>(nullptr), static_cast<ceres::LossFunction*>(&huber)}) {
    const test::NormalEquations per_corner = normal_equations(false, loss);
    const test::NormalEquations frame = normal_equations(true, loss);
    const std::string what = loss ? "Huber" : "no loss";
    EXPECT_NEAR(frame.cost, per_corner.cost, 1e-12 * per_corner.cost) << what;
    const Eigen::VectorXd g = per_corner.gradient(columns), g_frame = frame.gradient(columns);
    const Eigen::MatrixXd H = per_corner.information(columns, columns), H_frame = frame.information(columns, columns);
    // Round-off relative to the largest entry: entries that cancel to near zero have no digits to compare.
    EXPECT_TRUE(test::matrices_near(g_frame, g, 1e-9, 1e-12 * g.cwiseAbs().maxCoeff())) << what;
    EXPECT_TRUE(test::matrices_near(H_frame, H, 1e-9, 1e-12 * H.cwiseAbs().maxCoeff())) << what;
    if (loss) {
      int beyond = 0;
      for (const Residual& r : corners) {
        Eigen::Vector2d e;
        const auto p = scene.blocks.pointers();
        r(p.data(), e.data());
        beyond += e.norm() > huber_scale ? 1 : 0;
      }
      EXPECT_GT(beyond, 2);
      EXPECT_LT(beyond, 18);
    }
  }
}

TEST(CornerResidual, CompressedFrameHasTheNormalEquationsOfItsCorners) {
  expect_compressed_frame_equals_corner_blocks<SplitPoseModel<4>, kCalibration>(false);
  expect_compressed_frame_equals_corner_blocks<SE3PoseModel<5>, kCalibration>(false);
}

TEST(CornerResidual, CompressedFrameWithIntrinsicsHasTheNormalEquationsOfItsCorners) {
  expect_compressed_frame_equals_corner_blocks<SplitPoseModel<4>, kCalibrationWithIntrinsics>(false);
  expect_compressed_frame_equals_corner_blocks<SE3PoseModel<5>, kCalibrationWithIntrinsics>(false);
  expect_compressed_frame_equals_corner_blocks<SplitPoseModel<4>, kCalibrationWithIntrinsics>(true);
}

// A frame built without the intrinsics' rows refuses to give their Jacobian (it would be wrong),
// so a problem that does not hold them constant fails instead of ignoring them.
TEST(CornerResidual, CompressedFrameWithoutIntrinsicRowsRefusesTheirJacobian) {
  using Scene = CornerScene<SplitPoseModel<4>, DoubleSphereCamera, kCalibrationWithIntrinsics>;
  using Residual = Scene::Residual;
  std::mt19937 rng(61);
  const Scene scene(rng, 0.5, 0.3);
  std::vector<Residual> corners;
  for (int n = 0; n < 5; ++n) corners.push_back(scene.corner(rng, Eigen::Vector2d(250.0 + n, 260.0 - n)));
  const CornerFrameCostFunction<Residual> frame(corners, nullptr, false);
  const auto p = scene.blocks.pointers();
  std::vector<std::vector<double>> storage;
  std::vector<double*> jacobians;
  for (int size : frame.parameter_block_sizes()) {
    storage.emplace_back(static_cast<std::size_t>(7 * size));
    jacobians.push_back(storage.back().data());
  }
  double r[7];
  EXPECT_FALSE(frame.Evaluate(p.data(), r, jacobians.data()));
  jacobians[Residual::kIntrinsicsBlock] = nullptr;
  EXPECT_TRUE(frame.Evaluate(p.data(), r, jacobians.data()));
}

// A corner behind the camera is refused (Ceres rejects the step), never a NaN residual.
TEST(CornerResidual, BehindTheCameraReturnsFalse) {
  using Camera = PinholeRadtanCamera;
  using Residual = CornerResidual<SplitPoseModel<4>, Camera, kTrajectoryOnly>;
  std::mt19937 rng(47);
  Blocks blocks = random_blocks<Residual::Layout>(rng);
  CameraCalibration<Camera> fixed;
  fixed.intrinsics = test_intrinsics<Camera>();
  const SegmentLocation at{3, 0.5, 25.0};
  const SE3d T_w_i = trajectory_pose<Residual, SplitPoseModel<4>>(blocks, at.u, at.inv_dt);
  const Eigen::Vector3d corner = T_w_i.act(Eigen::Vector3d(0.1, 0.1, -1.0));
  const Residual residual(at, corner, Eigen::Vector2d(10, 10), SqrtInformation<2>::Identity(), fixed);
  const auto p = blocks.pointers();
  double r[2] = {0, 0};
  EXPECT_FALSE(residual(p.data(), r));
  Eigen::Matrix<double, 2, Residual::Layout::tangent_size> J;
  EXPECT_FALSE(residual.evaluate_with_jacobians(p.data(), r, J));
}

template <class Camera>
Eigen::Matrix<double, Camera::kParameterCount, 1> test_intrinsics() {
  Eigen::Matrix<double, Camera::kParameterCount, 1> p;
  const std::string_view model = Camera::kCameraModel, distortion = Camera::kDistortionModel;
  Eigen::VectorXd projection;
  if (model == "pinhole") projection = Eigen::Vector4d(300.0, 310.0, 255.0, 250.0);
  if (model == "omni") projection = (Eigen::VectorXd(5) << 0.9, 600.0, 610.0, 255.0, 250.0).finished();
  if (model == "ds") projection = (Eigen::VectorXd(6) << -0.2, 0.6, 190.0, 191.0, 255.0, 256.0).finished();
  if (model == "eucm") projection = (Eigen::VectorXd(6) << 0.6, 1.1, 250.0, 251.0, 255.0, 256.0).finished();
  Eigen::VectorXd coefficients(0);
  if (distortion == "radtan") coefficients = Eigen::Vector4d(-0.28, 0.07, 2e-4, 1.8e-5);
  if (distortion == "equidistant") coefficients = Eigen::Vector4d(0.02, -0.01, 0.004, -0.001);
  EXPECT_EQ(projection.size() + coefficients.size(), Camera::kParameterCount);
  p << projection, coefficients;
  return p;
}

}  // namespace
}  // namespace liespline
