// LieGroupManifold against Ceres' own manifold invariants (Plus/Minus consistency, Plus and
// Minus Jacobians by numeric differentiation, Minus∘Plus = identity) for every group.

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "liespline/groups/rn.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"
#include "liespline/optimisation/lie_group_manifold.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline {
namespace {

template <class G>
class LieGroupManifoldTest : public ::testing::Test {};
using Groups = ::testing::Types<SO3d, SE3d, R3d, Rn<double, 5>>;
TYPED_TEST_SUITE(LieGroupManifoldTest, Groups);

TYPED_TEST(LieGroupManifoldTest, CeresInvariantsHold) {
  using G = TypeParam;
  using namespace ceres;  // the invariant macro names Ceres' matchers and ceres::Vector unqualified
  const LieGroupManifold<G> manifold;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    // Tangent steps up to ~1.7 rad: Minus must invert Plus away from the identity too.
    typename G::Tangent x_tangent, delta, y_tangent;
    for (int i = 0; i < G::DoF; ++i) {
      x_tangent[i] = 2.0 * uniform(rng);
      delta[i] = uniform(rng);
      y_tangent[i] = uniform(rng);
    }
    const Vector x = G::exp(x_tangent).parameters();
    const Vector y = (G::exp(x_tangent) * G::exp(y_tangent)).parameters();
    const Vector step = delta;
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, step, y, 1e-9);
  }
}

TYPED_TEST(LieGroupManifoldTest, MinusJacobianIsLeftInverseOfPlusJacobian) {
  using G = TypeParam;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const G X = test::random_element<G>(rng, 2.5);
    const auto product = (X.minus_jacobian() * X.plus_jacobian()).eval();
    EXPECT_TRUE(product.isApprox(decltype(product)::Identity(), 1e-14)) << product;
  }
}

TEST(LieGroupManifold, NonFiniteQuaternionFailsInsteadOfThrowing) {
  const LieGroupManifold<SO3d> manifold;
  const double x[4] = {0.0, 0.0, std::nan(""), 1.0};  // NaN: no rotation to project to
  const double delta[3] = {0.1, 0.0, 0.0};
  double out[4];
  EXPECT_FALSE(manifold.Plus(x, delta, out));
  double jacobian[12];
  EXPECT_FALSE(manifold.PlusJacobian(x, jacobian));
}

}  // namespace
}  // namespace liespline

namespace liespline {
namespace {

TEST(LieGroupManifold, OffSphereQuaternionIsProjectedBeforePlus) {
  const LieGroupManifold<SO3d> manifold;
  const Eigen::Vector4d unit = SO3d::exp(Eigen::Vector3d(0.3, -0.2, 0.1)).parameters();
  const Eigen::Vector4d scaled = 2.0 * unit;  // the same rotation, off the unit sphere
  const Eigen::Vector3d delta(0.05, 0.02, -0.04);
  Eigen::Vector4d from_unit, from_scaled;
  ASSERT_TRUE(manifold.Plus(unit.data(), delta.data(), from_unit.data()));
  ASSERT_TRUE(manifold.Plus(scaled.data(), delta.data(), from_scaled.data()));
  EXPECT_NEAR(from_scaled.norm(), 1.0, 1e-15);
  EXPECT_TRUE(from_scaled.isApprox(from_unit, 1e-15));
}

}  // namespace
}  // namespace liespline
