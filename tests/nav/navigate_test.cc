#include "omninav/nav/navigate.h"

#include <gtest/gtest.h>

#include "helpers/test_helpers.h"
#include "omninav/io/record_source.h"
#include "omninav/sim/world_io.h"

namespace omninav::nav {

// For gtest's messages: the outcome's name.
void PrintTo(NavOutcome outcome, std::ostream* os) { *os << NameOf(outcome); }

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
  EXPECT_EQ(r.outcome, NavOutcome::kReached);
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
  EXPECT_EQ(r.outcome, NavOutcome::kUnreachable);
  EXPECT_GT(r.min_clearance_m, 0.0);
  EXPECT_LT(r.final_xy.x(), 2.0);
}

// The goal behind the low box of low_before_tall, the paper's visibility rule (`ray`): the
// gap between box and wall is painted by the box's wide stereo intervals seen from afar, and
// it opens only as later views from elsewhere clear them. The robot, circling near it,
// makes no progress for a while; the map near the goal does, and that is progress too
// (NavigationOptions::map_progress_m2). Seed 19 is one whose map opens the gap only after
// the robot's 30 s without progress.
TEST(NavigateTest, WhileTheMapOpensTheWayToTheGoalTheRobotKeepsTrying) {
  const sim::World world = sim::LoadWorld(SourcePath("data/worlds/low_before_tall.yaml"));
  NavOutcome outcome[2];
  for (const bool map_progress : {true, false}) {
    NavOptions o;
    o.goal = {4.9, 0.0};
    o.seed = o.simulator.seed = 19;
    o.mapping.visibility = VisibilityMode::kRay;
    if (!map_progress) o.map_progress_m2 = 1e6;  // the map never counts
    o.time_limit_s = 120.0;
    outcome[map_progress] = Navigate(world, SensorConfig{}, o).outcome;
  }
  EXPECT_EQ(outcome[true], NavOutcome::kReached);
  EXPECT_EQ(outcome[false], NavOutcome::kUnreachable);
}

// A cul-de-sac open towards the robot, the goal behind its end wall (issue 17): the straight
// distance leads the robot in, to stand before the end wall; RouteUse::kWhenStuck hands it to
// the route field once it has made no progress for route_after_s, and the route leads it out
// and round.
TEST(NavigateTest, StuckInACulDeSacTheRobotFollowsTheRouteOut) {
  sim::World world;
  world.name = "cul-de-sac";
  // The cul-de-sac (inside x -0.6 .. 2.0, y -1.2 .. 1.2), the robot in it facing its end, in
  // a room 9 m x 7 m.
  world.objects = {Box(2.05, 0.0, 0.1, 2.5, 0.0, 2.0),   Box(0.75, 1.25, 2.7, 0.1, 0.0, 2.0),
                   Box(0.75, -1.25, 2.7, 0.1, 0.0, 2.0), Box(1.0, 3.5, 9.0, 0.1, 0.0, 2.0),
                   Box(1.0, -3.5, 9.0, 0.1, 0.0, 2.0),   Box(-3.5, 0.0, 0.1, 7.0, 0.0, 2.0),
                   Box(5.5, 0.0, 0.1, 7.0, 0.0, 2.0)};
  world.start = Pose2(1.0, 0.0, 0.0);
  NavOptions o;
  o.goal = {3.5, 0.0};
  o.time_limit_s = 120.0;
  o.planner.route = RouteUse::kOff;
  const NavResult straight = Navigate(world, SensorConfig{}, o);
  EXPECT_NE(straight.outcome, NavOutcome::kReached);
  EXPECT_LT(straight.final_xy.x(), 2.0);   // still in the cul-de-sac
  o.planner.route = RouteUse::kWhenStuck;  // the default
  const NavResult routed = Navigate(world, SensorConfig{}, o);
  EXPECT_EQ(routed.outcome, NavOutcome::kReached);
  EXPECT_GT(routed.min_clearance_m, 0.0);
  std::printf("straight: %s at (%.2f, %.2f); routed when stuck: %s after %.1f s\n",
              omninav::NameOf(straight.outcome), straight.final_xy.x(), straight.final_xy.y(),
              omninav::NameOf(routed.outcome), routed.time_s);
}

// A corridor 2.4 m wide with a door on each side at x = 3.5 (alcoves behind): a person
// crosses from the south alcove to the north one as the robot comes by, and stays there.
sim::World CrossingCorridor() {
  sim::World w;
  w.name = "crossing";
  for (double y : {-1.25, 1.25}) {
    w.objects.push_back(Box(0.9, y, 4.2, 0.1, 0.0, 2.0));  // x -1.2 .. 3.0
    w.objects.push_back(Box(7.0, y, 6.0, 0.1, 0.0, 2.0));  // x 4.0 .. 10.0
    const double out = y > 0 ? 1.0 : -1.0;
    w.objects.push_back(Box(2.95, y + out * 1.0, 0.1, 2.0, 0.0, 2.0));  // the alcove's sides
    w.objects.push_back(Box(4.05, y + out * 1.0, 0.1, 2.0, 0.0, 2.0));
    w.objects.push_back(Box(3.5, y + out * 2.05, 1.2, 0.1, 0.0, 2.0));  // and its back
  }
  w.objects.push_back(Box(-1.25, 0.0, 0.1, 2.6, 0.0, 2.0));
  w.objects.push_back(Box(10.05, 0.0, 0.1, 2.6, 0.0, 2.0));
  sim::Walker walker;
  walker.path = {{3.5, -2.6}, {3.5, 2.6}};
  walker.speed_mps = 0.6;
  walker.pause_s = 1000.0;
  walker.start_s = 3.0;
  w.walkers = {walker};
  w.start = Pose2(0.0, 0.0, 0.0);
  return w;
}

TEST(NavigateTest, APersonCrossingInFrontMakesTheRobotWaitThenPass) {
  const sim::World world = CrossingCorridor();
  NavOptions o;
  o.goal = {8.0, 0.0};
  o.time_limit_s = 90.0;
  const NavResult r = Navigate(world, SensorConfig{}, o);
  EXPECT_EQ(r.outcome, NavOutcome::kReached);
  ASSERT_TRUE(r.min_walker_clearance_m.has_value());
  EXPECT_GT(*r.min_walker_clearance_m, 0.0);  // never touched the person
  EXPECT_GE(r.movers, 1);
  EXPECT_GT(r.cycles_slowed_by_mover, 5);
  std::printf("reached after %.1f s, %ld cycles slowed by a mover, walker clearance %.2f m\n",
              r.time_s, r.cycles_slowed_by_mover, *r.min_walker_clearance_m);
}

}  // namespace
}  // namespace omninav::nav
