#include "omninav/sim/ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>

#include "helpers/test_helpers.h"

namespace omninav::sim {
namespace {

using omninav::testing::Box;
using omninav::testing::Cylinder;

TEST(RayCasterTest, HorizontalRayMeetsBoxAndCylinderExactly) {
  World w;
  w.objects = {Box(3.05, 0.0, 0.1, 10.0, 0.0, 2.0), Cylinder(0.0, 2.0, 0.5, 0.0, 1.0)};
  RayCaster caster(w);
  EXPECT_NEAR(*caster.CastHorizontal({0, 0}, 0.0, 0.35, 30.0), 3.0, 1e-12);
  EXPECT_NEAR(*caster.CastHorizontal({0, 0}, M_PI / 4, 0.35, 30.0), 3.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(*caster.CastHorizontal({0, 0}, M_PI / 2, 0.35, 30.0), 1.5, 1e-12);
  // Above the cylinder's top the ray passes over it.
  EXPECT_FALSE(caster.CastHorizontal({0, 0}, M_PI / 2, 1.5, 30.0).has_value());
  // Beyond the maximum range nothing is hit.
  EXPECT_FALSE(caster.CastHorizontal({0, 0}, 0.0, 0.35, 2.5).has_value());
}

TEST(RayCasterTest, RotatedBoxFootprintIsRespected) {
  World w;
  w.objects = {Box(2.0, 0.0, 1.0, 1.0, 0.0, 1.0, true, M_PI / 4)};  // a diamond
  RayCaster caster(w);
  EXPECT_NEAR(*caster.CastHorizontal({0, 0}, 0.0, 0.5, 30.0), 2.0 - std::sqrt(0.5), 1e-12);
}

TEST(RayCasterTest, SlantedLineOfSightMeetsTopFaceFloorAndSide) {
  World w;
  w.objects = {Box(2.5, 0.0, 1.0, 1.0, 0.0, 0.5)};  // footprint x in [2, 3], 0.5 m high
  RayCaster caster(w);
  std::vector<RayCaster::Crossing> crossings;
  caster.ColumnCrossings({0, 0}, {1, 0}, &crossings);
  ASSERT_EQ(crossings.size(), 1u);
  // From 1 m high, slope -0.2: z = 0.5 at rho = 2.5, on the top face.
  auto top = caster.FirstHit(crossings, 1.0, -0.2, 30.0, true);
  ASSERT_TRUE(top.has_value());
  EXPECT_NEAR(top->rho_m, 2.5, 1e-12);
  EXPECT_NEAR(top->z_m, 0.5, 1e-12);
  EXPECT_EQ(top->object, 0);
  // Slope -0.4: z = 0.2 at rho 2, on the front face.
  auto side = caster.FirstHit(crossings, 1.0, -0.4, 30.0, true);
  EXPECT_NEAR(side->rho_m, 2.0, 1e-12);
  // Slope -1: the floor at rho 1, before the box.
  auto floor = caster.FirstHit(crossings, 1.0, -1.0, 30.0, true);
  EXPECT_EQ(floor->object, -1);
  EXPECT_NEAR(floor->rho_m, 1.0, 1e-12);
}

TEST(RayCasterTest, OcclusionOfASegment) {
  World w;
  w.objects = {Box(1.5, 0.0, 1.0, 1.0, 1.1, 1.2)};  // a slab between 1.1 and 1.2 m
  RayCaster caster(w);
  std::vector<RayCaster::Crossing> crossings;
  caster.ColumnCrossings({0, 0}, {1, 0}, &crossings);
  EXPECT_TRUE(caster.Occluded(crossings, 1.25, 3.0, 1.0));   // passes through the slab
  EXPECT_FALSE(caster.Occluded(crossings, 1.0, 3.0, 1.0));   // passes below it
  EXPECT_FALSE(caster.Occluded(crossings, 1.25, 0.9, 1.0));  // ends before it
}

TEST(RayCasterTest, DistanceToSurface) {
  World w;
  w.objects = {Box(0.0, 0.0, 2.0, 2.0, 0.0, 1.0), Cylinder(5.0, 0.0, 1.0, 0.0, 2.0)};
  RayCaster caster(w);
  EXPECT_NEAR(caster.DistanceToSurface({2.0, 0.0, 0.5}), 0.5,
              1e-12);  // the floor is nearer than the face
  EXPECT_NEAR(caster.DistanceToSurface({0.0, 0.0, 0.9}), 0.1, 1e-12);    // inside, under the top
  EXPECT_NEAR(caster.DistanceToSurface({5.0, 1.25, 1.0}), 0.25, 1e-12);  // outside the cylinder
  EXPECT_NEAR(caster.DistanceToSurface({10.0, 10.0, 0.3}), 0.3, 1e-12);  // the floor
}

}  // namespace
}  // namespace omninav::sim
