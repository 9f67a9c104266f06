#include "marsupial_explorer/common/scoped_timer.h"
#include "marsupial_explorer/common/transform.h"

#include <gtest/gtest.h>

#include <thread>

namespace me {
namespace {

TEST(Transform, XyzYawComposesAndInverts) {
  const Transform T_W_B = makeTransformXyzYaw(1.0, 2.0, 0.5, M_PI / 2);
  const Vec3d p_B(1.0, 0.0, 0.0);
  EXPECT_TRUE((T_W_B * p_B).isApprox(Vec3d(1.0, 3.0, 0.5), 1e-12));
  EXPECT_TRUE((T_W_B.inverse() * (T_W_B * p_B)).isApprox(p_B, 1e-12));
  EXPECT_NEAR(yawOf(T_W_B), M_PI / 2, 1e-12);
  EXPECT_TRUE(isValidTransform(T_W_B));
}

TEST(Transform, MakeTransformNormalisesAndRejectsZeroQuaternion) {
  const Transform T = makeTransform(Vec3d(1, 2, 3), Quatd(2.0, 0.0, 0.0, 0.0));
  EXPECT_TRUE(isValidTransform(T));
  EXPECT_THROW(makeTransform(Vec3d::Zero(), Quatd(0, 0, 0, 0)), std::invalid_argument);
  Transform bad = Transform::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_FALSE(isValidTransform(bad));
  bad = Transform::Identity();
  bad.linear() *= 2.0;
  EXPECT_FALSE(isValidTransform(bad));
}

TEST(Transform, WrapAngleAndInterpolation) {
  EXPECT_NEAR(wrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.5 - 4 * M_PI), -0.5, 1e-12);
  const Transform a = makeTransformXyzYaw(0, 0, 0, 0.0);
  const Transform b = makeTransformXyzYaw(2, 0, 0, 1.0);
  const Transform m = interpolate(a, b, 0.5);
  EXPECT_NEAR(m.translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(yawOf(m), 0.5, 1e-12);
  EXPECT_NEAR(rotationDistance(a, b), 1.0, 1e-12);
}

TEST(ScopedTimer, AccumulatesSamples) {
  TimingStats stats;
  {
    ScopedTimer t(&stats);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  {
    ScopedTimer t(&stats);
    t.stop();
    t.stop();  // second stop records nothing
  }
  EXPECT_EQ(stats.count(), 2u);
  EXPECT_GE(stats.maxS(), 0.002);
  EXPECT_LE(stats.minS(), stats.maxS());
  EXPECT_NEAR(stats.meanS(), stats.totalS() / 2.0, 1e-15);
}

}  // namespace
}  // namespace me
