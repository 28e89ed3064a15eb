#include "omninav/core/pose2.h"

#include <gtest/gtest.h>

#include <cmath>

#include "omninav/core/trajectory.h"

namespace omninav {
namespace {

TEST(Pose2Test, MapsAPointIntoTheParentFrame) {
  const Pose2 world_T_robot(1.0, 2.0, M_PI / 2.0);
  const Eigen::Vector2d p = world_T_robot * Eigen::Vector2d(1.0, 0.0);  // 1 m ahead
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
}

TEST(Pose2Test, ComposesAndInverts) {
  const Pose2 a(1.0, -2.0, 0.3);
  const Pose2 b(0.5, 0.25, -1.1);
  const Pose2 ab = a * b;
  const Pose2 back = ab * b.inverse();
  EXPECT_NEAR(back.x, 1.0, 1e-12);
  EXPECT_NEAR(back.y, -2.0, 1e-12);
  EXPECT_NEAR(back.theta, 0.3, 1e-12);
  const Pose2 rel = Between(a, ab);
  EXPECT_NEAR(rel.x, 0.5, 1e-12);
  EXPECT_NEAR(rel.y, 0.25, 1e-12);
  EXPECT_NEAR(rel.theta, -1.1, 1e-12);
}

TEST(Pose2Test, NormalizesAnglesIntoHalfOpenInterval) {
  EXPECT_NEAR(NormalizeAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(2.0 * M_PI + 0.1), 0.1, 1e-12);
}

TEST(Pose2Test, InterpolatesTheShortWayRound) {
  const Pose2 p = Interpolate(Pose2(0, 0, 3.0), Pose2(2, 4, -3.0), 0.5);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 2.0, 1e-12);
  EXPECT_NEAR(std::fabs(p.theta), M_PI, 1e-9);  // across +-pi, not through 0
}

TEST(TrajectoryTest, InterpolatesBetweenSamplesAndRefusesOutside) {
  Trajectory t;
  t.Add(1.0, Pose2(0, 0, 0));
  t.Add(2.0, Pose2(1, 0, 0.2));
  t.Add(4.0, Pose2(1, 2, 0.2));
  ASSERT_TRUE(t.At(1.5).has_value());
  EXPECT_NEAR(t.At(1.5)->x, 0.5, 1e-12);
  EXPECT_NEAR(t.At(1.5)->theta, 0.1, 1e-12);
  EXPECT_NEAR(t.At(3.0)->y, 1.0, 1e-12);
  EXPECT_FALSE(t.At(0.99).has_value());
  EXPECT_FALSE(t.At(4.01).has_value());
  EXPECT_NEAR(t.Length(), 3.0, 1e-12);
}

}  // namespace
}  // namespace omninav
