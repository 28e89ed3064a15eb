#include "omninav/mapping/movers.h"

#include <gtest/gtest.h>

#include <functional>

#include "helpers/test_helpers.h"
#include "omninav/mapping/map_builder.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"

namespace omninav::mapping {
namespace {

using omninav::testing::Box;

// A closed room 8 m x 6 m round the robot at the origin (facing +x).
sim::World Room() {
  sim::World w;
  w.name = "room";
  w.objects = {Box(2.0, 3.05, 8.2, 0.1, 0.0, 2.0), Box(2.0, -3.05, 8.2, 0.1, 0.0, 2.0),
               Box(6.05, 0.0, 0.1, 6.2, 0.0, 2.0), Box(-2.05, 0.0, 0.1, 6.2, 0.0, 2.0)};
  return w;
}

sim::Walker Walker(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double start_s,
                   double pause_s) {
  sim::Walker w;
  w.path = {from, to};
  w.speed_mps = 1.0;
  w.start_s = start_s;
  w.pause_s = pause_s;
  return w;
}

// Maps the world at 10 Hz (a stereo frame, then a scan) from t = 0 to `until_s`, the robot at
// `pose(t)`; `after_scan(t)` is called after each scan.
void MapRun(const sim::World& world, MapBuilder* map, double until_s,
            const std::function<Pose2(double)>& pose, const std::function<void(double)>& after_scan,
            uint64_t seed = 1) {
  sim::RayCaster caster(world);
  const SensorConfig sensors;
  const SimulatorOptions noisy;
  sim::LrfSimulator lrf(caster, sensors.lrf, noisy, seed);
  sim::StereoSimulator stereo(caster, sensors.stereo, noisy, seed + 1);
  for (int i = 0; i * 0.1 <= until_s + 1e-9; ++i) {
    const double t = i * 0.1;
    caster.SetTime(t);
    const StereoRecord frame = stereo.Frame(t, pose(t));
    map->InsertStereo(frame.disparity, pose(t), t);
    map->InsertScan(lrf.Scan(t + 0.05, pose(t)), pose(t));
    after_scan(t + 0.05);
  }
}

Pose2 Still(double) { return Pose2(0.0, 0.0, 0.0); }

// Whether the LRF layer holds an obstacle within r of p.
bool LrfObstacleWithin(const MapBuilder& map, const Eigen::Vector2d& p, double r) {
  const double res = map.options().grid.resolution_m;
  const CellIndex c = WorldToCell(p, res);
  const int n = static_cast<int>(r / res) + 1;
  for (int dy = -n; dy <= n; ++dy) {
    for (int dx = -n; dx <= n; ++dx) {
      const CellIndex q{c.x + dx, c.y + dy};
      if ((CellCenter(q, res) - p).norm() <= r && map.LrfClass(q) == CellClass::kObstacle) {
        return true;
      }
    }
  }
  return false;
}

TEST(MoverTrackerTest, AWalkerCrossingIsTrackedAndKeptOutOfTheStaticLayers) {
  sim::World world = Room();
  world.walkers = {Walker({3.0, -2.5}, {3.0, 2.5}, 2.0, 100.0)};
  MapBuilder map(MappingOptions{}, SensorConfig{});
  int obstacle_scans = 0, scans = 0;
  MapRun(world, &map, 7.0, Still, [&](double t) {
    // From 1 m into the walk (y >= -1.5) to its end (t = 7), the walker's footprint holds no
    // LRF obstacle: its returns go into the mover's track, not into the map.
    const Eigen::Vector2d at = world.walkers[0].At(t);
    if (at.y() < -1.5 || at.y() > 2.4) return;
    ++scans;
    obstacle_scans += LrfObstacleWithin(map, at, 0.3);
  });
  EXPECT_GT(scans, 30);
  EXPECT_EQ(obstacle_scans, 0);
  EXPECT_GT(map.counters().lrf_mover_returns, 100);
  ASSERT_EQ(map.movers().Summary().movers, 1);
  ASSERT_EQ(map.movers().tracks().size(), 1u);
  const Mover& m = map.movers().tracks()[0];
  EXPECT_TRUE(m.confirmed);
  // Standing at its end (3, 2.5) since t = 7.
  EXPECT_LT((m.position - Eigen::Vector2d(3.0, 2.5)).norm(), 0.2);
  EXPECT_GT(m.length_m, 3.0);
  // Where it walked is free.
  for (double y = -1.0; y <= 1.5; y += 0.25) EXPECT_TRUE(map.Free(WorldToCell({3.0, y}, 0.05)));
}

TEST(MoverTrackerTest, APersonWhoStoodStillAndWalksAwayLeavesFreeSpace) {
  sim::World world = Room();
  world.walkers = {Walker({3.0, 0.0}, {3.0, 2.5}, 10.0, 100.0)};  // stands 10 s, then goes
  MapBuilder map(MappingOptions{}, SensorConfig{});
  bool obstacle_while_standing = false;
  MapRun(world, &map, 14.5, Still, [&](double t) {
    if (t > 9.0 && t < 10.0) obstacle_while_standing |= !map.Free(WorldToCell({2.8, 0.0}, 0.05));
  });
  // It was in the map while it stood (nothing told it from a static obstacle), and 2 s after
  // leaving (it is off (3, 0) by t = 12.5) the floor it stood on is free again.
  EXPECT_TRUE(obstacle_while_standing);
  for (double y = -0.2; y <= 0.2; y += 0.1) {
    for (double x = 2.8; x <= 3.2; x += 0.1) EXPECT_TRUE(map.Free(WorldToCell({x, y}, 0.05)));
  }
}

TEST(MoverTrackerTest, StaticObjectsPassedByTheRobotAreNeverMovers) {
  sim::World world = Room();
  world.objects.push_back(Box(2.5, 1.0, 0.4, 0.4, 0.0, 0.8));    // a chair-sized box
  world.objects.push_back(Box(2.5, -1.0, 0.6, 0.6, 0.0, 0.25));  // a low box, below the LRF
  world.objects.push_back(Box(4.0, 0.0, 0.3, 0.3, 0.0, 1.5));    // a post ahead
  MapBuilder map(MappingOptions{}, SensorConfig{});
  // The robot drives along y = 0 at 0.4 m/s, turning a little, past the boxes.
  auto drive = [](double t) { return Pose2(0.4 * t - 1.5, 0.1 * std::sin(t), 0.1 * std::cos(t)); };
  MapRun(world, &map, 8.0, drive, [](double) {});
  EXPECT_EQ(map.movers().Summary().movers, 0);
  EXPECT_EQ(map.counters().lrf_mover_returns, 0);
  EXPECT_EQ(map.counters().stereo_mover_points, 0);
}

}  // namespace
}  // namespace omninav::mapping
