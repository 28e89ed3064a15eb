#include "omninav/planning/two_arc_planner.h"

#include <gtest/gtest.h>

#include <cmath>

namespace omninav::planning {
namespace {

// A 10 m x 10 m free-space map at 5 cm round the origin, all free, with walls drawn in.
FreeSpaceGrid OpenMap() { return FreeSpaceGrid(200, 200, 0.05, {-5.0, -5.0}, Space::kFree); }
void Wall(FreeSpaceGrid* m, double x0, double y0, double x1, double y1) {
  for (int iy = 0; iy < m->height; ++iy) {
    for (int ix = 0; ix < m->width; ++ix) {
      const Eigen::Vector2d c = m->Center(ix, iy);
      const double x = c.x(), y = c.y();
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1) m->cell(ix, iy) = Space::kOccupied;
    }
  }
}

TEST(ClearanceMapTest, DistancesToAWallAndToTheUnknown) {
  FreeSpaceGrid m = OpenMap();
  Wall(&m, 2.0, -5.0, 2.1, 5.0);
  for (int ix = 0; ix < 200; ++ix) m.cell(ix, 199) = Space::kUnknown;  // top row
  const ClearanceMap c(m);
  EXPECT_NEAR(c.Clearance({0.0, 0.0}), 2.0, 0.06);  // to the wall's first cell centre
  EXPECT_NEAR(c.Clearance({1.5, 0.0}), 0.5, 0.04);
  EXPECT_EQ(c.Clearance({2.05, 0.0}), 0.0);
  EXPECT_NEAR(c.ToUnknown({0.0, 4.0}), 0.95, 0.06);
  EXPECT_EQ(c.Clearance({9.0, 0.0}), 0.0);  // off the map
}

TEST(SampleArcsTest, AQuarterCircleEndsWhereGeometrySays) {
  const auto s = SampleArcs(Pose2(), Arc{1.0, M_PI / 2}, Arc{0.0, 1.0}, 0.05);
  const Pose2 corner = SampleArcs(Pose2(), Arc{1.0, M_PI / 2}, Arc{}, 0.05).back();
  EXPECT_NEAR(corner.x, 1.0, 1e-9);
  EXPECT_NEAR(corner.y, 1.0, 1e-9);
  EXPECT_NEAR(corner.theta, M_PI / 2, 1e-9);
  EXPECT_NEAR(s.back().x, 1.0, 1e-9);  // then 1 m straight on, north
  EXPECT_NEAR(s.back().y, 2.0, 1e-9);
}

// Drives the robot with the planner and the speed law for `seconds` (perfect motion).
struct Drive {
  Pose2 pose;
  double v = 0.0;
  double min_clearance = 1e9;
  bool stuck = false;
};
// With `route`, the planner's distance left is the route field's (the map does not change).
Drive DriveTowards(const FreeSpaceGrid& m, Pose2 pose, const Eigen::Vector2d& goal, double seconds,
                   bool route = false) {
  const ClearanceMap c(m);
  const RobotLimits robot;
  const RouteField field(m, goal, RouteCostsOf(robot, PlannerOptions{}));
  Drive d;
  d.pose = pose;
  const double dt = 0.1;
  for (double t = 0; t < seconds; t += dt) {
    d.min_clearance = std::min(d.min_clearance, c.Clearance(d.pose.translation()));
    if ((d.pose.translation() - goal).norm() < 0.3) break;
    const auto path = PlanTwoArcs(c, route ? &field : nullptr, d.pose, goal, robot);
    if (!path) {
      d.stuck = true;
      d.v = 0.0;
      break;
    }
    SpeedInputs in;
    in.free_distance_m = FreeDistance(c, *path, robot);
    in.curvature_per_m = path->first.curvature_per_m;
    in.current_speed_mps = d.v;
    in.dt_s = dt;
    const Command cmd = SpeedCommand(in, robot);
    d.v = cmd.v_mps;
    // Unicycle step.
    const double th = d.pose.theta + cmd.omega_radps * dt;
    d.pose = Pose2(d.pose.x + cmd.v_mps * dt * std::cos(d.pose.theta + cmd.omega_radps * dt / 2),
                   d.pose.y + cmd.v_mps * dt * std::sin(d.pose.theta + cmd.omega_radps * dt / 2),
                   NormalizeAngle(th));
  }
  return d;
}

TEST(PlannerTest, AWallAheadStopsTheRobotBeforeIt) {
  // A dead end: a corridor 1.2 m wide closed 2.5 m ahead, the goal behind the end wall.
  FreeSpaceGrid m = OpenMap();
  Wall(&m, -5.0, 0.6, 5.0, 0.7);
  Wall(&m, -5.0, -0.7, 5.0, -0.6);
  Wall(&m, 2.5, -5.0, 2.6, 5.0);
  const Drive d = DriveTowards(m, Pose2(0.0, 0.0, 0.0), {4.0, 0.0}, 20.0);
  EXPECT_LT(d.v, 0.02);                            // stopped
  EXPECT_GT(d.pose.x, 1.5);                        // having come close
  EXPECT_LT(d.pose.x, 2.5 - 0.30);                 // but not into the wall
  EXPECT_GE(d.min_clearance, 0.30 + 0.10 - 0.05);  // footprint and margin kept all the way
}

TEST(PlannerTest, AGapInAWallIsPassedThrough) {
  // A wall across at x = 1.5 with a 1.2 m gap at y = 1.0 .. 2.2; the goal beyond it.
  FreeSpaceGrid m = OpenMap();
  Wall(&m, 1.5, -5.0, 1.6, 1.0);
  Wall(&m, 1.5, 2.2, 1.6, 5.0);
  const Drive d = DriveTowards(m, Pose2(0.0, 0.0, 0.0), {3.5, 0.0}, 40.0);
  EXPECT_FALSE(d.stuck);
  EXPECT_LT((d.pose.translation() - Eigen::Vector2d(3.5, 0.0)).norm(), 0.3);
  EXPECT_GE(d.min_clearance, 0.30 + 0.10 - 0.05);
}

TEST(PlannerTest, NoGapNoAdmissiblePath) {
  // Boxed in: 0.9 m wide and 0.9 m long, too tight for any path of the minimum length.
  FreeSpaceGrid m = OpenMap();
  Wall(&m, -0.55, -0.55, 0.55, -0.45);
  Wall(&m, -0.55, 0.45, 0.55, 0.55);
  Wall(&m, -0.55, -0.55, -0.45, 0.55);
  Wall(&m, 0.45, -0.55, 0.55, 0.55);
  const ClearanceMap c(m);
  EXPECT_FALSE(PlanTwoArcs(c, nullptr, Pose2(), {3.0, 0.0}, RobotLimits{}).has_value());
}

// A cul-de-sac open towards the robot, the goal behind its end wall (issue 17): by the straight
// distance the best the robot can do is drive in and stop before the end wall; by the route
// field it drives round the cul-de-sac to the goal.
TEST(PlannerTest, TheRouteFieldLeadsRoundACulDeSac) {
  FreeSpaceGrid m = OpenMap();
  Wall(&m, 2.0, -1.5, 2.1, 1.5);  // the end wall
  Wall(&m, 0.5, 1.4, 2.1, 1.5);   // the arms
  Wall(&m, 0.5, -1.5, 2.1, -1.4);
  const Eigen::Vector2d goal(3.5, 0.0);
  const Drive straight = DriveTowards(m, Pose2(0.0, 0.0, 0.0), goal, 40.0);
  EXPECT_GT((straight.pose.translation() - goal).norm(), 1.0) << "in the cul-de-sac";
  const Drive routed = DriveTowards(m, Pose2(0.0, 0.0, 0.0), goal, 40.0, true);
  EXPECT_FALSE(routed.stuck) << "at " << routed.pose.x << ", " << routed.pose.y << ", "
                             << routed.pose.theta;
  EXPECT_LT((routed.pose.translation() - goal).norm(), 0.3);
  EXPECT_GE(routed.min_clearance, 0.30 + 0.10 - 0.05);
}

// The route's length: round a wall (its end widened by the footprint), and through
// never-observed and undecided cells at their stated costs.
TEST(RouteFieldTest, LengthsRoundAWallAndThroughUnknownCells) {
  FreeSpaceGrid m = OpenMap();
  Wall(&m, 1.0, -5.0, 1.05, 1.0);  // a wall from the map's edge to y = 1
  const RouteField field(m, {2.0, 0.0}, {0.4, 2.0, 4.0, 0.0, 0.5});  // no cost near obstacles
  // Round the wall's end at (1.025, 1.0 + 0.4): at least 2 x sqrt(1.025^2 + 1.4^2) = 3.47 m,
  // the 8-connected steps at most 8% longer, and the way bends round the footprint's circle.
  EXPECT_GT(field.Cost({0.0, 0.0}), 3.47 - 0.05);
  EXPECT_LT(field.Cost({0.0, 0.0}), 3.47 * 1.08 + 0.15);  // and round the footprint's circle
  EXPECT_NEAR(field.Cost({3.0, 0.0}), 1.0, 0.06);
  EXPECT_FALSE(std::isfinite(field.Cost({1.0, 0.0})));  // in the wall's footprint
  const auto lead = field.LeadFrom({0.0, 0.0}, 0.5);
  ASSERT_TRUE(lead.has_value());
  EXPECT_GT(std::sin(lead->bearing_rad), 0.5);  // towards the wall's end
  EXPECT_NEAR(lead->cost_m, field.Cost({0.0, 0.0}), 0.1);

  const FreeSpaceGrid unknown(200, 200, 0.05, {-5.0, -5.0}, Space::kUnknown);
  const RouteField through(unknown, {2.0, 0.0}, {0.4, 2.0, 4.0, 0.0, 0.5});
  EXPECT_NEAR(through.Cost({-2.0, 0.0}), 2.0 * 4.0, 0.1);
  EXPECT_NEAR(through.Cost({2.0, 3.0}), 2.0 * 3.0, 0.1);
  // Observed but undecided cells are passable too, dearer than never-observed ones; an obstacle's
  // are not.
  const FreeSpaceGrid undecided(200, 200, 0.05, {-5.0, -5.0}, Space::kUndecided);
  const RouteField seen(undecided, {2.0, 0.0}, {0.4, 2.0, 4.0, 0.0, 0.5});
  EXPECT_NEAR(seen.Cost({-2.0, 0.0}), 4.0 * 4.0, 0.2);
  const FreeSpaceGrid occupied(200, 200, 0.05, {-5.0, -5.0}, Space::kOccupied);
  const RouteField blocked(occupied, {2.0, 0.0}, {0.4, 2.0, 4.0, 0.0, 0.5});
  EXPECT_FALSE(std::isfinite(blocked.Cost({-2.0, 0.0})));
}

TEST(SpeedTest, TheStoppingLawAndTheLimits) {
  const RobotLimits robot;  // 0.6 m/s, a_dec 0.5 m/s^2, a 0.5 m/s^2, 1 rad/s
  SpeedOptions instant;
  instant.latency_s = 0.0;
  SpeedInputs in;
  in.current_speed_mps = 0.6;
  in.free_distance_m = 0.16;  // v^2 <= 2 * 0.5 * 0.16: 0.4 m/s
  EXPECT_NEAR(SpeedCommand(in, robot, instant).v_mps, 0.4, 1e-9);
  in.free_distance_m = 5.0;
  EXPECT_NEAR(SpeedCommand(in, robot, instant).v_mps, 0.6, 1e-9);  // the speed limit
  in.current_speed_mps = 0.0;
  EXPECT_NEAR(SpeedCommand(in, robot, instant).v_mps, 0.05, 1e-9);  // 0.5 m/s^2 over 0.1 s
  in.current_speed_mps = 0.6;
  in.unknown_distance_m = 0.3;
  EXPECT_NEAR(SpeedCommand(in, robot, instant).v_mps, 0.3, 1e-9);  // near undecided cells
  in.unknown_distance_m = 1e9;
  in.curvature_per_m = 2.0;  // 0.6 m/s would turn at 1.2 rad/s: both scaled to 1 rad/s
  const Command c = SpeedCommand(in, robot, instant);
  EXPECT_NEAR(c.omega_radps, 1.0, 1e-9);
  EXPECT_NEAR(c.v_mps, 0.5, 1e-9);
  in.free_distance_m = 0.0;
  EXPECT_EQ(SpeedCommand(in, robot, instant).v_mps, 0.0);
}

// The law of [12]: the robot, reacting a cycle late, stops within the free distance; the pose's
// along-track sigma shortens it, and its lateral sigma grows the footprint checked along the
// path, so that a gap the footprint barely passes is approached slowly.
TEST(SpeedTest, LatencyAndThePosesSpreadSlowTheRobot) {
  const RobotLimits robot;
  SpeedOptions law;  // latency 0.1 s, 2 sigma
  SpeedInputs in;
  in.current_speed_mps = 0.6;
  in.free_distance_m = 0.16;  // v 0.1 + v^2 / 1 = 0.16: v = 0.5 (sqrt(0.01 + 0.64) - 0.1)
  const double reacting = 0.5 * (std::sqrt(0.01 + 0.64) - 0.1);
  EXPECT_NEAR(SpeedCommand(in, robot, law).v_mps, reacting, 1e-9);
  in.free_distance_m = 0.26;
  in.spread.along_sigma_m = 0.05;  // 0.26 - 2 x 0.05 = 0.16 left
  EXPECT_NEAR(SpeedCommand(in, robot, law).v_mps, reacting, 1e-9);

  // A straight path through a 0.92 m gap 1 m ahead, which the footprint (radius and margin,
  // 0.8 m) passes with a few cm to spare on each side: with an exact pose, or one whose
  // 2 sigma the margin (0.1 m) covers, it is free to its end; with a lateral sigma of 8 cm
  // (2 sigma: 16 cm, 6 cm beyond the margin) the grown footprint meets the walls at the gap.
  FreeSpaceGrid m = OpenMap();
  Wall(&m, 1.0, 0.46, 1.5, 5.0);
  Wall(&m, 1.0, -5.0, 1.5, -0.46);
  const ClearanceMap c(m);
  PlannedPath straight;
  straight.first = Arc{0.0, 1.8};
  straight.samples = SampleArcs(Pose2(), straight.first, Arc{}, 0.05);
  EXPECT_GE(FreeDistance(c, straight, robot, PoseSpread{}, law.sigma_k), 1.79);
  PoseSpread covered;
  covered.lateral_sigma_m = 0.05;
  EXPECT_GE(FreeDistance(c, straight, robot, covered, law.sigma_k), 1.79);
  PoseSpread unsure;
  unsure.lateral_sigma_m = 0.08;
  const double d = FreeDistance(c, straight, robot, unsure, law.sigma_k);
  EXPECT_LT(d, 1.0);
  EXPECT_GT(d, 0.6);
  // A heading sigma alone grows the footprint with the distance ahead.
  PoseSpread turned;
  turned.heading_sigma_rad = 0.08;  // 8 cm across at 1 m
  EXPECT_LT(FreeDistance(c, straight, robot, turned, law.sigma_k), 1.0);
}

}  // namespace
}  // namespace omninav::planning
