#include "omninav/sim/truth_map.h"

#include <gtest/gtest.h>

#include "helpers/test_helpers.h"

namespace omninav::sim {
namespace {

using omninav::testing::Box;
using omninav::testing::Cylinder;

TEST(TruthMapTest, MarksCellsObjectsOverlapBelowTheRobotHeight) {
  World w;
  w.objects = {Box(1.0, 1.0, 0.5, 0.5, 0.68, 0.72),   // a table top: blocks a 1.1 m robot
               Box(3.0, 1.0, 0.5, 0.5, 1.5, 2.0),     // a shelf above the robot: does not
               Cylinder(2.0, -1.0, 0.02, 0.0, 0.7)};  // a thin leg: one or a few cells
  const io::GrayMap map = RenderTruthOccupancy(w, 1.1, 0.05, 1.0);
  auto at = [&](double x, double y) {
    const int ix = static_cast<int>(std::floor((x - map.origin_x_m) / map.resolution_m));
    const int iy = static_cast<int>(std::floor((y - map.origin_y_m) / map.resolution_m));
    return map.cell(ix, iy);
  };
  EXPECT_EQ(at(1.0, 1.0), io::GrayMap::kOccupied);
  EXPECT_EQ(at(1.24, 1.24), io::GrayMap::kOccupied);
  EXPECT_EQ(at(1.27, 1.0), io::GrayMap::kFree);  // beyond the edge at 1.25 (cell 1.25..1.30)
  EXPECT_EQ(at(3.0, 1.0), io::GrayMap::kFree);
  EXPECT_EQ(at(2.0, -1.0), io::GrayMap::kOccupied);
  EXPECT_EQ(at(2.1, -1.0), io::GrayMap::kFree);
  long occupied = 0;
  for (uint8_t v : map.data) occupied += v == io::GrayMap::kOccupied;
  // The 0.5 m table top covers 10x10 cells; the leg of 4 cm diameter at most 2x2.
  EXPECT_GE(occupied, 100);
  EXPECT_LE(occupied, 100 + 4);
  // The bounds include the start at the origin; less the 1 m margin, on the grid.
  EXPECT_NEAR(map.origin_x_m, -1.0, 1e-9);
  EXPECT_NEAR(map.origin_y_m, -2.05, 1e-9);  // the leg reaches down to y = -1.02
}

TEST(TruthMapTest, RotatedBoxOverlapIsExact) {
  WorldObject diamond = Box(0.0, 0.0, 1.0, 1.0, 0.0, 1.0, true, M_PI / 4);
  // The diamond's corners are 0.707 m out along the axes.
  EXPECT_TRUE(FootprintOverlapsSquare(diamond, {0.6, -0.05}, {0.65, 0.0}));
  EXPECT_FALSE(FootprintOverlapsSquare(diamond, {0.45, 0.45}, {0.5, 0.5}));  // corner cut off
  EXPECT_TRUE(FootprintOverlapsSquare(diamond, {0.3, 0.3}, {0.35, 0.35}));
}

}  // namespace
}  // namespace omninav::sim
