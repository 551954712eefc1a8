#include <gtest/gtest.h>
#include "liespline/liespline.hpp"
using namespace liespline;
TEST(Smoke, Compiles) {
  std::vector<SO3d> R;
  for (int i = 0; i < 6; ++i) R.push_back(SO3d::exp(Eigen::Vector3d(0.1 * i, 0.2, -0.3 * i)));
  UniformSpline<SO3d, 4> s(0, 1'000'000'000, R);
  auto e = s.evaluate<kJerk>(1'500'000'000);
  EXPECT_TRUE(e.body_velocity.allFinite());
  std::vector<SE3d> X;
  for (int i = 0; i < 6; ++i) { Eigen::Matrix<double,6,1> x; x << 1,2,3,0.1*i,0.2,0.3; X.push_back(SE3d::exp(x)); }
  UniformSpline<SE3d, 5> s2(0, 1'000'000'000, X);
  auto k = pose_kinematics<kJerk>(s2, 1'200'000'000);
  EXPECT_TRUE(k.world_linear_jerk.allFinite());
  std::vector<R3d> P;
  for (int i = 0; i < 6; ++i) P.emplace_back(Eigen::Vector3d(i, i*i, 1));
  UniformSpline<R3d, 3> s3(0, 1'000'000'000, P);
  EXPECT_NEAR(s3.value(2'000'000'000).vector().x(), 2.5, 1e-12);  // (p2 + p3)/2 at u = 0
  SplitSpline<4> sp(0, 1000, R, {Eigen::Vector3d::Zero(),Eigen::Vector3d::Zero(),Eigen::Vector3d::Zero(),Eigen::Vector3d::Zero(),Eigen::Vector3d::Zero(),Eigen::Vector3d::Zero()});
  auto kk = pose_kinematics<kJerk>(sp, 1500);
  EXPECT_TRUE(kk.specific_force(Eigen::Vector3d(0,0,-9.81)).allFinite());
}
