#include "omninav/nav/navigate.h"

#include <gtest/gtest.h>

#include "helpers/test_helpers.h"
#include "omninav/io/record_source.h"
#include "omninav/sim/world_io.h"

namespace omninav::nav {
namespace {

using omninav::testing::Box;
using omninav::testing::Cylinder;
using omninav::testing::SourcePath;
using omninav::testing::TempDir;

TEST(DistanceToObstaclesTest, BoxesCylindersAndWhatIsAboveTheRobot) {
  sim::World w;
  w.objects = {Box(2.0, 0.0, 1.0, 1.0, 0.0, 1.0), Cylinder(0.0, 3.0, 0.5, 0.0, 1.0),
               Box(0.0, -2.0, 1.0, 1.0, 1.5, 2.0)};  // the last one above a 1.1 m robot
  EXPECT_NEAR(DistanceToObstacles(w, {0.0, 0.0}, 1.1), 1.5, 1e-9);
  EXPECT_NEAR(DistanceToObstacles(w, {0.0, 2.0}, 1.1), 0.5, 1e-9);
  EXPECT_EQ(DistanceToObstacles(w, {2.0, 0.2}, 1.1), 0.0);           // inside the box
  EXPECT_NEAR(DistanceToObstacles(w, {0.0, -2.0}, 2.5), 0.0, 1e-9);  // a taller robot hits it
}

TEST(NavigateTest, LowBeforeTallReachesTheGoalWithoutTouchingTheLowBox) {
  const sim::World world = sim::LoadWorld(SourcePath("data/worlds/low_before_tall.yaml"));
  ASSERT_TRUE(world.goal.has_value());
  NavOptions o;
  o.goal = *world.goal;
  o.seed = 2;
  o.simulator.seed = 2;
  TempDir dir;
  o.record_dir = dir / "run";
  const NavResult r = Navigate(world, SensorConfig{}, o);
  EXPECT_EQ(r.outcome, "reached");
  EXPECT_LE((r.final_xy - o.goal).norm(), 0.3);
  EXPECT_GT(r.min_clearance_m, 0.0);
  EXPECT_GT(r.path_length_m, (o.goal - world.start.translation()).norm() - 0.3);
  EXPECT_GT(r.cycles, 50);
  // The run is a log v1 that the readers accept, with as many scans as cycles.
  auto source = io::OpenLog(dir / "run");
  long scans = 0;
  while (auto rec = source->Next()) scans += std::holds_alternative<LaserRecord>(*rec);
  EXPECT_EQ(scans, r.cycles);
}

TEST(NavigateTest, AGoalInsideAWallIsUnreachable) {
  sim::World world;
  world.name = "box";
  world.objects = {Box(0.0, 2.05, 4.2, 0.1, 0.0, 2.0), Box(0.0, -2.05, 4.2, 0.1, 0.0, 2.0),
                   Box(2.05, 0.0, 0.1, 4.2, 0.0, 2.0), Box(-2.05, 0.0, 0.1, 4.2, 0.0, 2.0)};
  NavOptions o;
  o.goal = {6.0, 0.0};  // outside the closed room
  o.look_around_timeout_s = 8.0;
  o.time_limit_s = 60.0;
  const NavResult r = Navigate(world, SensorConfig{}, o);
  EXPECT_EQ(r.outcome, "unreachable");
  EXPECT_GT(r.min_clearance_m, 0.0);
  EXPECT_LT(r.final_xy.x(), 2.0);
}

}  // namespace
}  // namespace omninav::nav
