// Camera models: round trips, analytic Jacobians against central differences and ceres::Jet,
// pixels against the published formulas written out here independently, domains, and the name
// table. Typed over every model of CameraModelTypes.

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liespline/camera/camera_models.hpp"
#include "liespline/camera/projection_uncertainty.hpp"

namespace liespline {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// A model's realistic parameters, the polar angle of its domain's edge (from the papers' domain
// conditions, written here in closed form), the largest angle the round-trip samples use, and its
// pixel from the published formula as plain scalar code.
template <class Model>
struct ModelCase;

// EuRoC cam0 (pinhole, radtan).
constexpr double kEurocIntrinsics[4] = {458.654, 457.296, 367.215, 248.375};
constexpr double kEurocRadtan[4] = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};

Vector2d affine(const double* f_and_c, double mx, double my) {
  return {f_and_c[0] * mx + f_and_c[2], f_and_c[1] * my + f_and_c[3]};
}

// Brown–Conrady with k1, k2 radial and r1 = p1, r2 = p2 tangential (Kalibr's radtan).
void apply_radtan(const double* k, double& x, double& y) {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k[0] * r2 + k[1] * r2 * r2;
  const double xd = x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y;
  x = xd;
  y = yd;
}

template <>
struct ModelCase<PinholeCamera> {
  static std::vector<double> parameters() { return {kEurocIntrinsics, kEurocIntrinsics + 4}; }
  static double edge_angle() { return std::numbers::pi / 2; }
  static double sample_angle() { return 1.0; }
  static Vector2d reference(const std::vector<double>& q, const Vector3d& p) {
    return affine(q.data(), p.x() / p.z(), p.y() / p.z());
  }
};

template <>
struct ModelCase<PinholeRadtanCamera> {
  static std::vector<double> parameters() {
    std::vector<double> q(kEurocIntrinsics, kEurocIntrinsics + 4);
    q.insert(q.end(), kEurocRadtan, kEurocRadtan + 4);
    return q;
  }
  static double edge_angle() { return std::numbers::pi / 2; }
  static double sample_angle() { return 1.0; }
  static Vector2d reference(const std::vector<double>& q, const Vector3d& p) {
    double x = p.x() / p.z(), y = p.y() / p.z();
    apply_radtan(q.data() + 4, x, y);
    return affine(q.data(), x, y);
  }
};

// TUM-VI-like 512 x 512 fisheye (Kannala–Brandt).
template <>
struct ModelCase<PinholeEquidistantCamera> {
  static std::vector<double> parameters() {
    return {190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504,
            0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202, 0.00020293673591811182};
  }
  static double edge_angle() { return std::numbers::pi / 2; }
  static double sample_angle() { return 1.4; }
  static Vector2d reference(const std::vector<double>& q, const Vector3d& p) {
    const double r = std::hypot(p.x(), p.y()) / p.z();
    const double theta = std::atan(r);
    const double t2 = theta * theta;
    const double theta_d = theta * (1 + q[4] * t2 + q[5] * t2 * t2 + q[6] * t2 * t2 * t2 + q[7] * t2 * t2 * t2 * t2);
    const double scale = r > 0 ? theta_d / r : 1.0;
    return affine(q.data(), scale * p.x() / p.z(), scale * p.y() / p.z());
  }
};

// Mei's unified model: m = (x, y)/(z + ξ‖p‖).
Vector2d unified_normalised(double xi, const Vector3d& p) {
  const double den = p.z() + xi * p.norm();
  return {p.x() / den, p.y() / den};
}

template <>
struct ModelCase<OmniCamera> {
  static std::vector<double> parameters() { return {0.9, 700.5, 699.8, 320.3, 240.7}; }
  static double edge_angle() { return std::acos(-0.9); }  // z = −ξ d for ξ ≤ 1
  static double sample_angle() { return 1.9; }
  static Vector2d reference(const std::vector<double>& q, const Vector3d& p) {
    const Vector2d m = unified_normalised(q[0], p);
    return affine(q.data() + 1, m.x(), m.y());
  }
};

template <>
struct ModelCase<OmniRadtanCamera> {
  static std::vector<double> parameters() { return {0.9, 700.5, 699.8, 320.3, 240.7, -0.02, 0.001, 1e-4, -2e-4}; }
  static double edge_angle() { return std::acos(-0.9); }
  static double sample_angle() { return 1.9; }
  static Vector2d reference(const std::vector<double>& q, const Vector3d& p) {
    const Vector2d m = unified_normalised(q[0], p);
    double x = m.x(), y = m.y();
    apply_radtan(q.data() + 5, x, y);
    return affine(q.data() + 1, x, y);
  }
};

// TUM-VI-like double sphere, 512 x 512.
template <>
struct ModelCase<DoubleSphereCamera> {
  static std::vector<double> parameters() { return {-0.2, 0.6, 190.5, 190.4, 254.9, 256.9}; }
  static double edge_angle() {
    const double xi = -0.2, alpha = 0.6;
    const double w1 = alpha <= 0.5 ? alpha / (1 - alpha) : (1 - alpha) / alpha;
    const double w2 = (w1 + xi) / std::sqrt(2 * w1 * xi + xi * xi + 1);
    return std::acos(-w2);  // z = −w2 ‖p‖
  }
  static double sample_angle() { return edge_angle(); }
  static Vector2d reference(const std::vector<double>& q, const Vector3d& p) {
    const double xi = q[0], alpha = q[1];
    const double d1 = std::sqrt(p.x() * p.x() + p.y() * p.y() + p.z() * p.z());
    const double k = xi * d1 + p.z();
    const double d2 = std::sqrt(p.x() * p.x() + p.y() * p.y() + k * k);
    const double den = alpha * d2 + (1 - alpha) * k;
    return affine(q.data() + 2, p.x() / den, p.y() / den);
  }
};

template <>
struct ModelCase<ExtendedUnifiedCamera> {
  static std::vector<double> parameters() { return {0.63, 1.04, 157.8, 157.7, 254.9, 256.9}; }
  static double edge_angle() {
    // z = −w √(β ρ² + z²), ρ = sin θ, z = cos θ < 0: tan² θ = (1 − w²)/(w² β).
    const double alpha = 0.63, beta = 1.04;
    const double w = (1 - alpha) / alpha;
    return std::numbers::pi - std::atan(std::sqrt((1 - w * w) / (w * w * beta)));
  }
  static double sample_angle() { return edge_angle(); }
  static Vector2d reference(const std::vector<double>& q, const Vector3d& p) {
    const double alpha = q[0], beta = q[1];
    const double d = std::sqrt(beta * (p.x() * p.x() + p.y() * p.y()) + p.z() * p.z());
    const double den = alpha * d + (1 - alpha) * p.z();
    return affine(q.data() + 2, p.x() / den, p.y() / den);
  }
};

template <class Model>
class CameraModelTest : public ::testing::Test {
 protected:
  using Parameters = typename Model::template Parameters<double>;
  static Parameters parameters() {
    const std::vector<double> q = ModelCase<Model>::parameters();
    EXPECT_EQ(int(q.size()), Model::kParameterCount);
    return Eigen::Map<const Parameters>(q.data());
  }

  // A point at polar angle theta from the optical axis, azimuth phi, distance distance.
  static Vector3d point_at(double theta, double phi, double distance) {
    return distance * Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  }

  // Random points inside the sampled field of view, plus points on and near the axis and near its edge.
  static std::vector<Vector3d> sample_points(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double max_angle = ModelCase<Model>::sample_angle();
    std::vector<Vector3d> points = {Vector3d(0, 0, 1), Vector3d(0, 0, 3.5), point_at(1e-9, 0.3, 1.0),
                                    point_at(1e-5, 2.0, 2.0)};
    for (const double phi : {0.0, 0.7, 2.5, -1.9}) {
      points.push_back(point_at(max_angle * 0.999, phi, 1.5));
      points.push_back(point_at(max_angle * 0.99, phi, 0.7));
    }
    for (int i = 0; i < 200; ++i) {
      // Uniform in solid angle up to max_angle.
      const double theta = std::acos(1.0 - unit(rng) * (1.0 - std::cos(max_angle * 0.999)));
      points.push_back(point_at(theta, 2 * std::numbers::pi * unit(rng), 0.5 + 4.5 * unit(rng)));
    }
    return points;
  }
};

using AllModels = ::testing::Types<PinholeCamera, PinholeRadtanCamera, PinholeEquidistantCamera, OmniCamera,
                                   OmniRadtanCamera, DoubleSphereCamera, ExtendedUnifiedCamera>;
class ModelNames {
 public:
  template <class Model>
  static std::string GetName(int) {
    return std::string(Model::kCameraModel) + "_" + std::string(Model::kDistortionModel);
  }
};
TYPED_TEST_SUITE(CameraModelTest, AllModels, ModelNames);

TYPED_TEST(CameraModelTest, ProjectUnprojectRoundTrip) {
  using Model = TypeParam;
  const auto q = this->parameters();
  for (const Vector3d& point : this->sample_points(13)) {
    Vector2d pixel;
    ASSERT_TRUE(Model::project(q, point, &pixel)) << point.transpose();
    Vector3d bearing;
    ASSERT_TRUE(Model::unproject(q, pixel, &bearing)) << point.transpose() << " at " << pixel.transpose();
    EXPECT_NEAR(bearing.norm(), 1.0, 1e-14);
    EXPECT_LT((bearing - point.normalized()).norm(), 1e-9) << point.transpose();
    Vector2d again;
    ASSERT_TRUE(Model::project(q, bearing, &again));
    EXPECT_LT((again - pixel).norm(), 1e-9) << point.transpose() << " at " << pixel.transpose();
  }
}

// (f(x + h e_i) − f(x − h e_i))/2h column by column, h = 1e-6 · max(1, |x_i|): the truncation error
// O(h²) and the rounding error O(ε |f|/h) both stay below 1e-7 of the Jacobians here.
template <int Size, class PixelOf>
Eigen::Matrix<double, 2, Size> central_differences(const Eigen::Matrix<double, Size, 1>& x, PixelOf&& pixel_of) {
  Eigen::Matrix<double, 2, Size> jacobian;
  for (int i = 0; i < Size; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(i)));
    Eigen::Matrix<double, Size, 1> plus = x, minus = x;
    plus(i) += h;
    minus(i) -= h;
    Vector2d pixel_plus, pixel_minus;
    EXPECT_TRUE(pixel_of(plus, &pixel_plus) && pixel_of(minus, &pixel_minus)) << "step " << i << " left the domain";
    jacobian.col(i) = (pixel_plus - pixel_minus) / (2 * h);
  }
  return jacobian;
}

TYPED_TEST(CameraModelTest, JacobiansMatchCentralDifferences) {
  using Model = TypeParam;
  constexpr int N = Model::kParameterCount;
  const auto q = this->parameters();
  for (const Vector3d& point : this->sample_points(29)) {
    if (point.head<2>().norm() < 1e-4 * point.norm()) continue;  // the series branch is checked by the Jet test
    Vector2d pixel;
    Eigen::Matrix<double, 2, 3> d_point;
    Eigen::Matrix<double, 2, N> d_parameters;
    ASSERT_TRUE(Model::project(q, point, &pixel, &d_point, &d_parameters));
    const auto expect_close = [&](const auto& analytic, const auto& numeric, const char* what) {
      const double scale = std::max(1.0, analytic.cwiseAbs().maxCoeff());
      EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << what << " at " << point.transpose() << "\nanalytic\n" << analytic << "\nnumeric\n" << numeric;
    };
    expect_close(d_point, central_differences(point, [&](const Vector3d& p, Vector2d* out) {
                   return Model::project(q, p, out);
                 }), "d_pixel_d_point");
    const Eigen::Matrix<double, 2, N> numeric_parameters = central_differences(q, [&](const auto& p, Vector2d* out) {
      return Model::project(p, point, out);
    });
    expect_close(d_parameters, numeric_parameters, "d_pixel_d_parameters");
  }
}

TYPED_TEST(CameraModelTest, JetDerivativesEqualAnalyticJacobians) {
  using Model = TypeParam;
  constexpr int N = Model::kParameterCount;
  using Jet = ceres::Jet<double, 3 + N>;
  const auto q = this->parameters();
  for (const Vector3d& point : this->sample_points(31)) {
    Vector2d pixel;
    Eigen::Matrix<double, 2, 3> d_point;
    Eigen::Matrix<double, 2, N> d_parameters;
    ASSERT_TRUE(Model::project(q, point, &pixel, &d_point, &d_parameters));
    Eigen::Matrix<Jet, 3, 1> point_jet;
    Eigen::Matrix<Jet, N, 1> q_jet;
    for (int i = 0; i < 3; ++i) point_jet(i) = Jet(point(i), i);
    for (int i = 0; i < N; ++i) q_jet(i) = Jet(q(i), 3 + i);
    Eigen::Matrix<Jet, 2, 1> pixel_jet;
    ASSERT_TRUE(Model::project(q_jet, point_jet, &pixel_jet));
    for (int row = 0; row < 2; ++row) {
      EXPECT_NEAR(pixel_jet(row).a, pixel(row), 1e-12 * std::max(1.0, std::abs(pixel(row))));
      const double scale = std::max(1.0, std::max(d_point.cwiseAbs().maxCoeff(), d_parameters.cwiseAbs().maxCoeff()));
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(pixel_jet(row).v(i), d_point(row, i), 1e-10 * scale) << point.transpose();
      for (int i = 0; i < N; ++i) {
        EXPECT_NEAR(pixel_jet(row).v(3 + i), d_parameters(row, i), 1e-10 * scale) << point.transpose() << " parameter " << i;
      }
    }
  }
}

TYPED_TEST(CameraModelTest, PixelsMatchThePublishedFormula) {
  using Model = TypeParam;
  const std::vector<double> q_values = ModelCase<Model>::parameters();
  const auto q = this->parameters();
  for (const Vector3d& point : this->sample_points(37)) {
    Vector2d pixel;
    ASSERT_TRUE(Model::project(q, point, &pixel));
    const Vector2d expected = ModelCase<Model>::reference(q_values, point);
    EXPECT_LT((pixel - expected).norm(), 1e-9 * std::max(1.0, expected.norm())) << point.transpose();
  }
}

TYPED_TEST(CameraModelTest, DomainEdgeBehindTheCameraAndNonFiniteInput) {
  using Model = TypeParam;
  const auto q = this->parameters();
  Vector2d pixel;
  Vector3d bearing;
  for (const Vector3d& behind : {Vector3d(0, 0, -1), Vector3d(0.01, -0.02, -3), Vector3d(0, 0, 0)}) {
    EXPECT_FALSE(Model::project(q, behind, &pixel)) << behind.transpose();
  }
  const double edge = ModelCase<Model>::edge_angle();
  for (const double phi : {0.0, 1.0, -2.0}) {
    EXPECT_FALSE(Model::project(q, this->point_at(edge + 1e-6, phi, 1.0), &pixel)) << "just outside " << edge;
    EXPECT_FALSE(Model::project(q, this->point_at(edge + 0.1, phi, 2.0), &pixel));
    if (Model::project(q, this->point_at(edge - 1e-6, phi, 1.0), &pixel)) {
      EXPECT_TRUE(pixel.allFinite());
    } else {
      // Only the pinhole models, whose pixels run off to infinity at the edge, may refuse here.
      EXPECT_EQ(Model::kCameraModel, "pinhole");
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Model::project(q, Vector3d(nan, 0, 1), &pixel));
  EXPECT_FALSE(Model::project(q, Vector3d(0, inf, 1), &pixel));
  EXPECT_FALSE(Model::unproject(q, Vector2d(nan, 10), &bearing));
  EXPECT_FALSE(Model::unproject(q, Vector2d(inf, 10), &bearing));
  for (int i = 0; i < Model::kParameterCount; ++i) {
    auto bad = q;
    bad(i) = nan;
    EXPECT_FALSE(Model::project(bad, Vector3d(0.1, 0.2, 1), &pixel)) << "NaN parameter " << i;
    EXPECT_FALSE(Model::unproject(bad, Vector2d(100, 120), &bearing)) << "NaN parameter " << i;
  }
  // Whatever comes back as valid is finite, over a wide grid of points and pixels.
  for (double theta = 0; theta <= std::numbers::pi; theta += 0.05) {
    for (const double distance : {1e-300, 1e-3, 1.0, 1e3, 1e300}) {
      if (Model::project(q, this->point_at(theta, 0.4, distance), &pixel)) {
        EXPECT_TRUE(pixel.allFinite());
      }
    }
  }
  for (double u = -5000; u <= 5000; u += 250) {
    for (double v = -5000; v <= 5000; v += 250) {
      if (Model::unproject(q, Vector2d(u, v), &bearing)) {
        ASSERT_TRUE(bearing.allFinite());
        EXPECT_NEAR(bearing.norm(), 1.0, 1e-12);
      }
    }
  }
  // Non-positive focal lengths are outside every model's parameter range.
  auto no_focal = q;
  no_focal(Model::kProjectionParameterCount) = 0.0;
  EXPECT_FALSE(Model::project(no_focal, Vector3d(0.1, 0.2, 1), &pixel));
  EXPECT_FALSE(Model::unproject(no_focal, Vector2d(10, 20), &bearing));
}

TEST(CameraModelDomains, ProjectionParametersOutsideTheirRangeAreRejected) {
  Vector2d pixel;
  const Vector3d point(0.1, 0.2, 1.0);
  EXPECT_FALSE(OmniCamera::project(OmniCamera::Parameters<double>(-0.1, 500, 500, 320, 240), point, &pixel));
  EXPECT_FALSE(DoubleSphereCamera::project(DoubleSphereCamera::Parameters<double>(-0.2, 1.2, 190, 190, 256, 256), point, &pixel));
  EXPECT_FALSE(DoubleSphereCamera::project(DoubleSphereCamera::Parameters<double>(1.5, 0.6, 190, 190, 256, 256), point, &pixel));
  EXPECT_FALSE(ExtendedUnifiedCamera::project(ExtendedUnifiedCamera::Parameters<double>(0.6, 0.0, 190, 190, 256, 256), point, &pixel));
  EXPECT_FALSE(ExtendedUnifiedCamera::project(ExtendedUnifiedCamera::Parameters<double>(-0.1, 1.0, 190, 190, 256, 256), point, &pixel));
}

TEST(CameraModelDomains, OmniWithXiAboveOneUsesTheTighterBound) {
  // ξ = 2: w = 1/ξ, so the edge is at z = −d/2 (120°), although z + ξ d > 0 up to 180°.
  const OmniCamera::Parameters<double> q(2.0, 500, 500, 320, 240);
  Vector2d pixel;
  Vector3d bearing;
  const auto at = [](double theta) { return Vector3d(std::sin(theta), 0, std::cos(theta)); };
  const double edge = std::acos(-0.5);
  ASSERT_TRUE(OmniCamera::project(q, at(edge - 1e-3), &pixel));
  ASSERT_TRUE(OmniCamera::unproject(q, pixel, &bearing));
  EXPECT_LT((bearing - at(edge - 1e-3)).norm(), 1e-9);
  EXPECT_FALSE(OmniCamera::project(q, at(edge + 1e-3), &pixel));
  // Pixels beyond r² = 1/(ξ² − 1) have no bearing.
  EXPECT_FALSE(OmniCamera::unproject(q, Vector2d(320 + 500 * 0.6, 240), &bearing));
}

TEST(CameraModelDomains, DistortionFoldsAreOutsideTheDomain) {
  // Strong barrel distortion: d(r (1 + k1 r²))/dr = 1 + 3 k1 r² vanishes at r² = 1/(−3 k1) = 2/3.
  const PinholeRadtanCamera::Parameters<double> radtan =
      (PinholeRadtanCamera::Parameters<double>() << 400, 400, 320, 240, -0.5, 0, 0, 0).finished();
  Vector2d pixel;
  EXPECT_TRUE(PinholeRadtanCamera::project(radtan, Vector3d(std::sqrt(2.0 / 3) - 1e-3, 0, 1), &pixel));
  EXPECT_FALSE(PinholeRadtanCamera::project(radtan, Vector3d(std::sqrt(2.0 / 3) + 1e-3, 0, 1), &pixel));
  // Equidistant with k1 = −0.2: dθd/dθ = 1 − 0.6 θ² vanishes at θ = 1/√0.6 ≈ 1.29 rad.
  const PinholeEquidistantCamera::Parameters<double> equidistant =
      (PinholeEquidistantCamera::Parameters<double>() << 190, 190, 256, 256, -0.2, 0, 0, 0).finished();
  const double fold = 1.0 / std::sqrt(0.6);
  EXPECT_TRUE(PinholeEquidistantCamera::project(equidistant, Vector3d(std::tan(fold - 1e-3), 0, 1), &pixel));
  EXPECT_FALSE(PinholeEquidistantCamera::project(equidistant, Vector3d(std::tan(fold + 1e-3), 0, 1), &pixel));
  // A pixel past the fold's image has no undistorted point.
  Vector3d bearing;
  EXPECT_FALSE(PinholeRadtanCamera::unproject(radtan, Vector2d(320 + 400 * 1.0, 240), &bearing));
}

TEST(CameraModelNames, EveryPairRoundTripsAndCountsMatchTheTypes) {
  std::vector<std::string> names;
  CameraModelTypes::for_each([&]<class Model>() {
    const CameraModelKind kind = camera_model_kind(Model::kCameraModel, Model::kDistortionModel);
    EXPECT_EQ(camera_model_name(kind), Model::kCameraModel);
    EXPECT_EQ(distortion_model_name(kind), Model::kDistortionModel);
    EXPECT_EQ(intrinsic_count(kind), Model::kIntrinsicCount);
    EXPECT_EQ(distortion_count(kind), Model::kDistortionCount);
    EXPECT_EQ(parameter_count(kind), Model::kParameterCount);
    names.push_back(camera_model_kind_name(kind));
  });
  EXPECT_EQ(names, (std::vector<std::string>{"pinhole-none", "pinhole-radtan", "pinhole-equidistant", "omni-none",
                                             "omni-radtan", "ds-none", "eucm-none"}));
  EXPECT_EQ(parameter_names_text(CameraModelKind::kDoubleSphere, 0, 6), "xi, alpha, fu, fv, pu, pv");
  EXPECT_EQ(parameter_names_text(CameraModelKind::kExtendedUnified, 0, 6), "alpha, beta, fu, fv, pu, pv");
  EXPECT_EQ(parameter_names_text(CameraModelKind::kOmniRadtan, 0, 9), "xi, fu, fv, pu, pv, k1, k2, r1, r2");
  EXPECT_EQ(parameter_names_text(CameraModelKind::kPinholeEquidistant, 4, 8), "k1, k2, k3, k4");
}

TEST(CameraModelNames, UnknownPairsListTheValidOnes) {
  for (const auto& [camera, distortion] : std::vector<std::pair<std::string, std::string>>{
           {"ds", "radtan"}, {"pinhole", "fov"}, {"kb4", "none"}, {"", ""}}) {
    try {
      camera_model_kind(camera, distortion);
      ADD_FAILURE() << camera << "-" << distortion << " was accepted";
    } catch (const InvalidArgument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("'" + camera + "'"), std::string::npos) << message;
      EXPECT_NE(message.find("pinhole-none, pinhole-radtan, pinhole-equidistant, omni-none, omni-radtan, ds-none, eucm-none"),
                std::string::npos)
          << message;
    }
  }
  EXPECT_THROW(visit_camera_model(CameraModelKind(99), []<class Model>() { return 0; }), InvalidArgument);
}

TEST(CameraModelIntrinsics, DispatchesAndRejectsWrongParameters) {
  CameraIntrinsics camera{CameraModelKind::kPinholeRadtan, ModelCase<PinholeRadtanCamera>::parameters(), 752, 480};
  EXPECT_NO_THROW(camera.check());
  const Vector3d point(0.3, -0.2, 2.0);
  Vector2d pixel;
  ASSERT_TRUE(camera.project(point, &pixel));
  EXPECT_LT((pixel - ModelCase<PinholeRadtanCamera>::reference(camera.parameters, point)).norm(), 1e-9);
  Vector3d bearing;
  ASSERT_TRUE(camera.unproject(pixel, &bearing));
  EXPECT_LT((bearing - point.normalized()).norm(), 1e-9);

  CameraIntrinsics short_of_one = camera;
  short_of_one.parameters.pop_back();
  try {
    short_of_one.project(point, &pixel);
    ADD_FAILURE() << "7 parameters accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("7 given; the model wants 8 (fu, fv, pu, pv, k1, k2, r1, r2)"), std::string::npos)
        << e.what();
  }
  CameraIntrinsics not_finite = camera;
  not_finite.parameters[5] = std::numeric_limits<double>::infinity();
  try {
    not_finite.unproject(pixel, &bearing);
    ADD_FAILURE() << "inf accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter k2 of pinhole-radtan is not finite"), std::string::npos) << e.what();
  }
  CameraIntrinsics no_size = camera;
  no_size.height = 0;
  EXPECT_THROW(no_size.check(), InvalidArgument);
}

// ---------------------------------------------------------------- projection_uncertainty

// The pixel σ of an intrinsics covariance: the largest √λ_max(J Σ Jᵀ) over the 9 × 9 lattice,
// recomputed here with J from central differences, for a random covariance (fixed seed); and the
// lattice's first and last pixel centres.
TYPED_TEST(CameraModelTest, ProjectionUncertaintyIsTheLargestPixelSigmaOverTheLattice) {
  using Model = TypeParam;
  const auto q = this->parameters();
  CameraIntrinsics camera{camera_model_kind(Model::kCameraModel, Model::kDistortionModel),
                          std::vector<double>(q.data(), q.data() + q.size()), 0, 0};
  // An image centred on the principal point.
  camera.width = int(std::lround(2.0 * q(Model::kProjectionParameterCount + 2) + 1.0));
  camera.height = int(std::lround(2.0 * q(Model::kProjectionParameterCount + 3) + 1.0));
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd A(q.size(), q.size());
  for (Eigen::Index i = 0; i < A.size(); ++i) A(i) = 1e-3 * normal(rng);
  const Eigen::MatrixXd Sigma = A * A.transpose();
  const auto uncertainty = projection_uncertainty(camera, Sigma);
  ASSERT_TRUE(uncertainty.has_value());
  double largest = -1.0;
  int inside = 0;
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      const Vector2d pixel((j + 0.5) / 9 * camera.width - 0.5, (i + 0.5) / 9 * camera.height - 0.5);
      Vector3d bearing;
      if (!Model::unproject(q, pixel, &bearing)) continue;
      ++inside;
      const auto J = central_differences<Model::kParameterCount>(
          q, [&](const typename Model::template Parameters<double>& p, Vector2d* x) {
            return Model::project(p, bearing, x);
          });
      const Eigen::Matrix2d Sigma_x = J * Sigma * J.transpose();
      largest = std::max(largest, std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(Sigma_x).eigenvalues()(1)));
    }
  }
  EXPECT_EQ(uncertainty->samples, inside);
  EXPECT_NEAR(uncertainty->max_sigma_px, largest, 1e-6 * largest);
}

// Pinhole, σ on fu alone: u = fu·x/z + pu moves by σ_fu·|u − pu|/fu, largest at the lattice's
// outermost column; σ on pu alone moves every pixel by σ_pu.
TEST(ProjectionUncertainty, PinholeFocalLengthAndPrincipalPoint) {
  const CameraIntrinsics camera{CameraModelKind::kPinhole, {400.0, 410.0, 320.0, 240.0}, 640, 480};
  Eigen::MatrixXd Sigma = Eigen::MatrixXd::Zero(4, 4);
  Sigma(0, 0) = 2.0 * 2.0;
  const auto focal = projection_uncertainty(camera, Sigma);
  ASSERT_TRUE(focal.has_value());
  const double u_edge = 0.5 / 9 * 640 - 0.5;  // the first column, as far from pu as the last
  EXPECT_NEAR(focal->max_sigma_px, 2.0 * std::abs(u_edge - 320.0) / 400.0, 1e-12);
  EXPECT_NEAR(std::abs(focal->at_pixel.x() - 320.0), std::abs(u_edge - 320.0), 1e-9);
  EXPECT_EQ(focal->samples, 81);
  Sigma.setZero();
  Sigma(2, 2) = 0.3 * 0.3;
  EXPECT_NEAR(projection_uncertainty(camera, Sigma)->max_sigma_px, 0.3, 1e-12);
}

TEST(ProjectionUncertainty, RejectsAWrongCovarianceAndGrid) {
  const CameraIntrinsics camera{CameraModelKind::kPinhole, {400.0, 410.0, 320.0, 240.0}, 640, 480};
  EXPECT_THROW(projection_uncertainty(camera, Eigen::MatrixXd::Zero(5, 5)), InvalidArgument);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(4, 4);
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(projection_uncertainty(camera, nan), InvalidArgument);
  EXPECT_THROW(projection_uncertainty(camera, Eigen::MatrixXd::Zero(4, 4), 1), InvalidArgument);
}

}  // namespace
}  // namespace liespline
