#include "omninav/mapping/map_builder.h"
#include "omninav/mapping/column_layout.h"
#include "omninav/mapping/height_tree.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>

#include "helpers/test_helpers.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"
#include "omninav/stereo/omni_stereo_model.h"

namespace omninav::mapping {
namespace {

using omninav::testing::Box;

// One LRF beam straight ahead from the centre of cell (0, 0).
SensorConfig OneBeam() {
  SensorConfig s;
  s.has_stereo = false;
  s.lrf.mount = Mount{0.0, 0.0, 0.35, 0.0};
  s.lrf.angle_min_rad = 0.0;
  s.lrf.beams = 1;
  return s;
}

TEST(MapBuilderTest, OneLrfReturnMarksFreeThenOccupiedThenNothing) {
  MapBuilder map(MappingOptions{}, OneBeam());
  map.InsertScan(LaserRecord{0.0, {1.0}}, Pose2(0.025, 0.025, 0.0));
  // Cell k along x has its mid-point at 0.05 k from the sensor: free before R - 0.05 = 0.95,
  // occupied in [0.95, 1.05], untouched behind.
  for (int k = 0; k <= 18; ++k) {
    EXPECT_NEAR(map.LrfProbability({k, 0}), 0.1, 1e-6) << k;
    EXPECT_EQ(map.LrfClass({k, 0}), CellClass::kFree) << k;  // 0.1 < 0.2 in one scan
  }
  for (int k = 19; k <= 21; ++k) EXPECT_NEAR(map.LrfProbability({k, 0}), 0.9, 1e-6) << k;
  EXPECT_EQ(map.cell({22, 0}).lrf.count, 0);
  EXPECT_EQ(map.cell({5, 1}).lrf.count, 0);  // beside the beam
  // LRF-only: the free-space map is the LRF's.
  EXPECT_TRUE(map.Free({10, 0}));
  EXPECT_FALSE(map.Free({20, 0}));
  EXPECT_FALSE(map.Observed({22, 0}));
}

// octree_lrf_hits: the LRF's return is a hit in the tree at the scan plane (0.35 m), with no
// view for the height statistics; a return beyond lrf_max_range_m, which only clears, is none.
TEST(MapBuilderTest, AnLrfReturnIsAHitInTheTreeAtTheScanPlane) {
  for (bool hits : {true, false}) {
    MappingOptions o;
    o.octree_lrf_hits = hits;
    o.lrf_max_range_m = 2.0;
    MapBuilder map(o, OneBeam());
    map.InsertScan(LaserRecord{0.0, {1.0}}, Pose2(0.025, 0.025, 0.0));
    const HeightNode* node = map.octree().search(1.025, 0.025, 0.35);
    EXPECT_EQ(node != nullptr && map.octree().isNodeOccupied(node), hits);
    EXPECT_EQ(map.cell({20, 0}).height.n, 0);
    EXPECT_NEAR(map.LrfProbability({20, 0}), 0.9, 1e-6);  // the layer as without the tree
    map.InsertScan(LaserRecord{0.1, {3.0}}, Pose2(0.025, 0.025, 0.0));
    EXPECT_EQ(map.octree().search(3.025, 0.025, 0.35), nullptr);  // beyond lrf_max_range_m
    EXPECT_EQ(map.counters().lrf_voxels_inserted, hits ? 1 : 0);
  }
}

TEST(MapBuilderTest, NoReturnCountsWithoutChangingProbability) {
  MappingOptions o;
  o.no_return_range_m = 1.0;
  MapBuilder map(o, OneBeam());
  map.InsertScan(LaserRecord{0.0, {0.0}}, Pose2(0.025, 0.025, 0.0));
  map.InsertScan(LaserRecord{0.1, {NAN}}, Pose2(0.025, 0.025, 0.0));
  EXPECT_EQ(map.cell({10, 0}).lrf.count, 2);
  EXPECT_DOUBLE_EQ(map.LrfProbability({10, 0}), 0.5);
  EXPECT_EQ(map.LrfClass({10, 0}), CellClass::kUndecidedWithObservation);  // 2 > 1
  EXPECT_EQ(map.cell({25, 0}).lrf.count, 0);  // beyond no_return_range_m
}

// A noise-free stereo frame of a wall whose face is at x = 3 m.
class StereoWallTest : public ::testing::Test {
 protected:
  StereoWallTest() {
    world_.objects = {Box(3.05, 0.0, 0.1, 10.0, 0.0, 2.5)};
    sensors_.lrf.beams = 181;
  }
  StereoRecord Frame() {
    const sim::RayCaster caster(world_);
    SimulatorOptions exact;
    exact.noise = false;
    sim::StereoSimulator sim(caster, sensors_.stereo, exact, 1);
    return sim.Frame(0.0, Pose2(0.0, 0.0, 0.0));
  }
  sim::World world_;
  SensorConfig sensors_;
};

// The paper's free space (stereo_free_sight_height_m off).
MappingOptions PaperFreeSpace() {
  MappingOptions o;
  o.stereo_free_sight_height_m = 0.0;
  return o;
}

TEST_F(StereoWallTest, FreeBeforeTheIntervalOccupiedInIt) {
  MapBuilder map(PaperFreeSpace(), sensors_);
  map.InsertStereo(Frame().disparity, Pose2(0.0, 0.0, 0.0));
  // d = 15 / 3 = 5 px from many rows: R = 3 m, interval from 5 -/+ 2 * 0.3 / sqrt(16) px:
  // [15 / 5.15, 15 / 4.85] = [2.913, 3.093].
  EXPECT_NEAR(map.StereoProbability(WorldToCell({1.5, 0.01}, 0.05)), 0.3, 1e-6);
  EXPECT_NEAR(map.StereoProbability(WorldToCell({2.875, 0.01}, 0.05)), 0.3, 1e-6);
  EXPECT_NEAR(map.StereoProbability(WorldToCell({2.975, 0.01}, 0.05)), 0.7, 1e-6);
  EXPECT_NEAR(map.StereoProbability(WorldToCell({3.025, 0.01}, 0.05)), 0.7, 1e-6);
  EXPECT_EQ(map.cell(WorldToCell({3.125, 0.01}, 0.05)).stereo.hits, 0);
  // Looking backwards the floor is seen from 2.45 m on (floor evidence): free out to the
  // near end of the farthest floor point's interval, counted beyond.
  EXPECT_NEAR(map.StereoProbability(WorldToCell({-2.0, 0.01}, 0.05)), 0.3, 1e-6);
}

// Beyond the paper (stereo_free_sight_height_m 0.15, the default): the lowest row looks down
// 22 degrees, so from 1 m up no line of sight passes 0.15 m or lower nearer than 2.08 m. A
// cell there is counted but not shown free (not even counted with stereo_count_uncovered
// off, as image-pair logs have it); one at 2.875 m, where the floor and the wall's foot are
// seen, is free.
TEST_F(StereoWallTest, ALineOfSightShowsFreeOnlyTheHeightsItPasses) {
  MapBuilder map(MappingOptions{}, sensors_);
  map.InsertStereo(Frame().disparity, Pose2(0.0, 0.0, 0.0));
  MappingOptions uncounted;
  uncounted.stereo_count_uncovered = false;
  MapBuilder map_uncounted(uncounted, sensors_);
  map_uncounted.InsertStereo(Frame().disparity, Pose2(0.0, 0.0, 0.0));
  for (double x : {1.5, 2.0}) {
    const CellIndex c = WorldToCell({x, 0.01}, 0.05);
    EXPECT_NEAR(map.StereoProbability(c), 0.5, 1e-6) << x;
    EXPECT_EQ(map.cell(c).stereo.count, 1) << x;
    EXPECT_EQ(map_uncounted.cell(c).stereo.count, 0) << x;
  }
  for (double x : {2.175, 2.875}) {
    EXPECT_NEAR(map.StereoProbability(WorldToCell({x, 0.01}, 0.05)), 0.3, 1e-6) << x;
  }
  EXPECT_NEAR(map.StereoProbability(WorldToCell({2.975, 0.01}, 0.05)), 0.7, 1e-6);
}

// Beyond the paper (stereo_free_sight_gap_rows): at 2.5 one row missing between the lines
// of sight at a cell is bridged (a pixel the matcher lost), two are not; at 1.5, what
// image-pair logs take from stereo_matcher.free_sight_gap_rows, none is (a thin table top
// seen edge-on from afar: the rows the matcher could not match may be all there is of it).
TEST_F(StereoWallTest, MissingRowsAreBridgedUpToTheGapAllowance) {
  const CellIndex cell = WorldToCell({2.875, 0.01}, 0.05);
  for (double gap : {2.5, 1.5}) {
    MappingOptions options;
    options.stereo_free_sight_gap_rows = gap;
    for (int missing : {0, 1, 2}) {
      StereoRecord frame = Frame();
      for (int r = 27; r < 27 + missing; ++r) {
        for (int c = 0; c < frame.disparity.width; ++c) frame.disparity.at(r, c) = 0;
      }
      MapBuilder map(options, sensors_);
      map.InsertStereo(frame.disparity, Pose2(0.0, 0.0, 0.0));
      const bool bridged = missing + 1 <= gap;
      EXPECT_NEAR(map.StereoProbability(cell), bridged ? 0.3 : 0.5, 1e-6) << gap << " " << missing;
    }
  }
}

// Beyond the paper (stereo_thin_obstacle_m): at 2.875 m neighbouring rows' lines of sight are
// 2.875 / 60 = 4.8 cm apart, so a 2 cm board between two of them is unseen in 58% of the
// heights: the free event there counts round(16 x 2 / 4.8) = 7 of 16 levels (P 0.5 - 7/16 x
// 0.2 = 0.4125 after one frame, not the paper's 0.3). Nearer, at 2.175 m (3.6 cm apart), 9
// levels; lines closer than the board is thin count fully.
TEST_F(StereoWallTest, AFreeEventWhereTheLinesAreFartherApartThanAThinObstacleIsWeaker) {
  for (double thin : {0.0, 0.02, 0.1}) {
    MappingOptions options;
    options.stereo_thin_obstacle_m = thin;
    MapBuilder map(options, sensors_);
    map.InsertStereo(Frame().disparity, Pose2(0.0, 0.0, 0.0));
    const double far = map.StereoProbability(WorldToCell({2.875, 0.01}, 0.05));
    const double near = map.StereoProbability(WorldToCell({2.175, 0.01}, 0.05));
    if (thin == 0.02) {
      EXPECT_NEAR(far, 0.5 - 7.0 / 16 * 0.2, 1e-6);
      EXPECT_NEAR(near, 0.5 - 9.0 / 16 * 0.2, 1e-6);
    } else {
      EXPECT_NEAR(far, 0.3, 1e-6) << thin;
      EXPECT_NEAR(near, 0.3, 1e-6) << thin;
    }
  }
}

// A column the matcher matched nothing of counts its wedge as observed without a
// measurement only with stereo_count_uncovered (the disparity logs' default); image-pair logs
// have it off: such a column is a failure in that direction (a thin top before a plain wall),
// and counted, the fusion would take the LRF's word for it.
TEST_F(StereoWallTest, AColumnWithNoMatchCountsOnlyWithCountUncovered) {
  StereoRecord frame = Frame();
  for (int c = -10; c <= 10; ++c) {
    const int col = (c + frame.disparity.width) % frame.disparity.width;
    for (int r = 0; r < frame.disparity.height; ++r) frame.disparity.at(r, col) = 0;
  }
  for (bool counted : {true, false}) {
    MappingOptions options;
    options.stereo_count_uncovered = counted;
    MapBuilder map(options, sensors_);
    map.InsertStereo(frame.disparity, Pose2(0.0, 0.0, 0.0));
    for (double x : {1.5, 2.875}) {
      const CellIndex c = WorldToCell({x, 0.01}, 0.05);
      EXPECT_NEAR(map.StereoProbability(c), 0.5, 1e-6) << counted << " " << x;
      EXPECT_EQ(map.cell(c).stereo.count, counted ? 1 : 0) << counted << " " << x;
    }
  }
}

TEST_F(StereoWallTest, HeightStatisticsComeFromTheOctomapColumn) {
  MapBuilder map(MappingOptions{}, sensors_);
  map.InsertStereo(Frame().disparity, Pose2(0.0, 0.0, 0.0));
  map.Finish();
  const CellIndex wall = WorldToCell({3.025, 0.01}, 0.05);
  const HeightStats& h = map.cell(wall).height;
  ASSERT_EQ(h.n, 1);
  // The highest obstacle pixel below the robot's 1.1 m: row 23 at 1.075 m (voxel [1.05, 1.1]).
  EXPECT_NEAR(h.mean_m, 1.075, 1e-6);
  // Every cell with heights agrees with its OctoMap column: one view, counted at the
  // highest occupied voxel.
  const HeightOcTree& tree = map.octree();
  int checked = 0;
  const CellBox b = map.ExploredBounds();
  for (int y = b.min.y; y <= b.max.y; ++y) {
    for (int x = b.min.x; x <= b.max.x; ++x) {
      const HeightStats& hs = map.cell({x, y}).height;
      if (hs.n == 0) continue;
      double highest = -1e9;
      for (double z = 0.025; z < 1.1; z += 0.05) {
        const HeightNode* node = tree.search((x + 0.5) * 0.05, (y + 0.5) * 0.05, z);
        if (node != nullptr && tree.isNodeOccupied(node)) highest = std::max(highest, z);
      }
      EXPECT_NEAR(hs.mean_m, highest, 1e-4) << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

// The tree is the store: an obstacle seen in one frame and looked through in the next
// five leaves the tree (its voxels free), the height statistics and the stereo layer.
TEST_F(StereoWallTest, APhantomLookedThroughLeavesTheTreeAndTheStatistics) {
  MapBuilder map(PaperFreeSpace(), sensors_);  // the phantom's cell is at 1.5 m
  sim::World with_phantom = world_;
  with_phantom.objects.push_back(Box(1.5, 0.0, 0.1, 0.4, 0.2, 0.6));
  const sim::RayCaster caster(with_phantom);
  SimulatorOptions exact;
  exact.noise = false;
  sim::StereoSimulator sim(caster, sensors_.stereo, exact, 1);
  map.InsertStereo(sim.Frame(0.0, Pose2()).disparity, Pose2());
  const CellIndex phantom = WorldToCell({1.475, 0.01}, 0.05);
  auto occupied_voxels = [&] {
    int n = 0;
    for (double z = 0.225; z < 0.6; z += 0.05) {
      const octomap::OcTreeNode* node = map.octree().search(1.475, 0.025, z);
      n += node != nullptr && map.octree().isNodeOccupied(node);
    }
    return n;
  };
  ASSERT_GT(occupied_voxels(), 3);
  ASSERT_EQ(map.cell(phantom).height.n, 1);
  ASSERT_GT(map.StereoProbability(phantom), 0.5);  // one O event
  for (int i = 0; i < 5; ++i) map.InsertStereo(Frame().disparity, Pose2());
  EXPECT_EQ(occupied_voxels(), 0);
  EXPECT_GT(map.counters().voxels_looked_through, 0);
  EXPECT_EQ(map.cell(phantom).height.n, 0);
  EXPECT_LT(map.StereoProbability(phantom), 0.5);
  // The wall behind stays in the tree.
  const octomap::OcTreeNode* wall = map.octree().search(3.025, 0.025, 0.525);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(map.octree().isNodeOccupied(wall));
}

// Eq. (3) in 3D, level by level: the columns at 0.5 and 1.5 m in front of the wall are looked
// through at exactly the levels whose height band one of the camera's lines of sight (one a
// row, each to the wall or the floor) passes within the cell, and behind the wall at none.
// The robot is made 2 m tall, so that its columns reach above the highest line. The levels
// passed by the highest line alone, and those above it where the near column's many lines
// all pass below, are where a search that steps past the lines below a band several at a
// time has to stop exactly.
TEST_F(StereoWallTest, EveryLevelALineOfSightPassesIsLookedThrough) {
  sensors_.robot.height_m = 2.0;
  MapBuilder map(PaperFreeSpace(), sensors_);
  const ColumnLayout& layout = map.columns();
  const double res = 0.05, behind = 3.275;
  const float start = 1.0f;  // occupied, clear of the clamping bounds
  for (double at : {0.525, 1.475, behind}) {
    for (int l = 0; l < layout.levels(); ++l) map.SetVoxel(at, 0.025, layout.LevelZ(l), start);
  }
  map.InsertStereo(Frame().disparity, Pose2());
  const stereo::OmniStereoModel model(sensors_.stereo);
  const double H = sensors_.stereo.mount.z;
  for (const double t0 : {0.5, 1.45}) {
    const double t1 = t0 + res, x = t0 + 0.5 * res;
    // How many rows' lines have their slope within level l's [lo, hi] at the cell, widened
    // by `margin` (the map's slopes are the points', in floats).
    auto rows_passing = [&](int l, double margin) {
      const double a = layout.LevelZ(l) - 0.5 * res - H, b = a + res;
      const double lo = std::min(a / t0, a / t1) - margin, hi = std::max(b / t0, b / t1) + margin;
      int n = 0;
      for (int r = 0; r < sensors_.stereo.height; ++r) {
        n += model.RowSlope(r) >= lo && model.RowSlope(r) <= hi;
      }
      return n;
    };
    int passed = 0, by_one = 0, above = 0;
    for (int l = 0; l < layout.levels(); ++l) {
      const bool missed = map.octree().search(x, 0.025, layout.LevelZ(l))->getLogOdds() < start;
      if (rows_passing(l, -1e-4) > 0) {
        EXPECT_TRUE(missed) << x << " m, level " << l;
        ++passed;
        by_one += rows_passing(l, 1e-4) == 1;
      } else if (rows_passing(l, 1e-4) == 0) {
        EXPECT_FALSE(missed) << x << " m, level " << l;
        above += layout.LevelZ(l) > H;
      }
    }
    EXPECT_GE(passed, t0 < 1.0 ? 8 : 25) << x;
    EXPECT_GE(above, 8) << x;
    if (t0 > 1.0) {
      EXPECT_GE(by_one, 1);
    }
  }
  for (int l = 0; l < layout.levels(); ++l) {
    EXPECT_EQ(map.octree().search(behind, 0.025, layout.LevelZ(l))->getLogOdds(), start) << l;
  }
}

// A voxel at the tree's clamping minimum that is looked through, or at its maximum that is
// hit, stays where it is (the map leaves those updates out); one moved off its bound by an
// edit is updated again, as OctoMap's updateNodeLogOdds would.
TEST_F(StereoWallTest, ClampedVoxelsStayAndUnclampedOnesAreUpdated) {
  MapBuilder map(MappingOptions{}, sensors_);
  const HeightOcTree& bounds = map.octree();
  const float lo = bounds.getClampingThresMinLog(), hi = bounds.getClampingThresMaxLog();
  const float miss = bounds.getProbMissLog(), hit = bounds.getProbHitLog();
  auto log_odds = [&](double x, double z) {
    return map.octree().search(x, 0.025, z)->getLogOdds();
  };
  const StereoRecord frame = Frame();
  map.InsertStereo(frame.disparity, Pose2());
  // In front of the wall at 3 m, where the lines of sight pass; and the wall itself.
  const double x = 1.475, z = 0.425, wall_x = 3.025, wall_z = 0.525;
  ASSERT_NE(map.octree().search(wall_x, 0.025, wall_z), nullptr);
  map.SetVoxel(x, 0.025, z, lo);
  map.SetVoxel(wall_x, 0.025, wall_z, hi);
  map.InsertStereo(frame.disparity, Pose2());
  EXPECT_EQ(log_odds(x, z), lo);
  EXPECT_EQ(log_odds(wall_x, wall_z), hi);
  map.SetVoxel(x, 0.025, z, lo + 1.0f);
  map.SetVoxel(wall_x, 0.025, wall_z, hi - 2.0f);
  map.InsertStereo(frame.disparity, Pose2());
  EXPECT_EQ(log_odds(x, z), std::max(lo, (lo + 1.0f) + miss));
  EXPECT_EQ(log_odds(wall_x, wall_z), std::min(hi, (hi - 2.0f) + hit));
  EXPECT_LT(log_odds(x, z), lo + 1.0f);
  EXPECT_GT(log_odds(wall_x, wall_z), hi - 2.0f);
}

// Sec. III's statistics over frames: noisy views of a table top from several places give,
// at its cells, a mean at the top voxel and a spread within two voxels.
TEST(HeightStatisticsTest, FramesOfATableGiveAMeanAtItsTop) {
  sim::World world;
  world.objects = {Box(2.4, 0.0, 0.8, 1.2, 0.55, 0.75)};  // a table top with a 20 cm skirt
  const sim::RayCaster caster(world);
  const SensorConfig sensors;
  sim::StereoSimulator sim(caster, sensors.stereo, SimulatorOptions{}, 3);
  MapBuilder map(MappingOptions{}, sensors);
  for (int i = 0; i < 12; ++i) {
    const Pose2 pose(0.05 * i, 0.02 * (i % 3), 0.0);
    map.InsertStereo(sim.Frame(0.1 * i, pose).disparity, pose);
  }
  int cells = 0;
  for (double y = -0.4; y <= 0.4; y += 0.05) {
    const HeightStats& h = map.cell(WorldToCell({2.025, y}, 0.05)).height;
    if (h.n < 3) continue;
    ++cells;
    EXPECT_NEAR(h.mean_m, 0.725, 0.05) << y;  // the top voxel [0.70, 0.75], not the skirt
    EXPECT_LT(h.sigma(), 0.10) << y;
  }
  EXPECT_GT(cells, 8);
}

// The statistics follow the tree: clearing a column's voxels in the tree drops its heights;
// one voxel occupied again brings the column's views back.
TEST_F(StereoWallTest, ClearingAColumnInTheTreeDropsItsHeights) {
  MapBuilder edited(MappingOptions{}, sensors_), untouched(MappingOptions{}, sensors_);
  const StereoRecord frame = Frame();
  edited.InsertStereo(frame.disparity, Pose2());
  untouched.InsertStereo(frame.disparity, Pose2());
  const CellIndex wall = WorldToCell({3.025, 0.01}, 0.05);
  ASSERT_EQ(edited.cell(wall).height.n, 1);
  for (double z = 0.075; z < 1.1; z += 0.05) edited.SetVoxel(3.025, 0.025, z, -2.0f);
  EXPECT_EQ(edited.cell(wall).height.n, 0);
  EXPECT_EQ(untouched.cell(wall).height.n, 1);
  edited.SetVoxel(3.025, 0.025, 0.525, 2.0f);
  EXPECT_EQ(edited.cell(wall).height.n, 1);
  EXPECT_NEAR(edited.cell(wall).height.mean_m, 1.075, 1e-6);  // the view, where it was counted
}

}  // namespace
}  // namespace omninav::mapping

namespace omninav::mapping {
namespace {

TEST_F(StereoWallTest, WindowModeForgetsWhatLiesOutside) {
  MapBuilder map(MappingOptions{}, sensors_);
  const StereoRecord frame = Frame();
  map.InsertStereo(frame.disparity, Pose2(0.0, 0.0, 0.0));
  const size_t before = map.MemoryBytes();
  const size_t voxels_before = map.octree().getNumLeafNodes();
  ASSERT_GT(before, 0u);
  // Keep a 1 m square at the origin: the wall at 3 m and most of the floor go.
  map.ForgetOutside({{-10, -10}, {10, 10}});
  EXPECT_LT(map.MemoryBytes(), before / 4);
  EXPECT_EQ(map.cell(WorldToCell({3.025, 0.01}, 0.05)).height.n, 0);
  EXPECT_LT(map.octree().getNumLeafNodes(), voxels_before / 10);
  EXPECT_EQ(map.octree().search(3.025, 0.025, 0.525), nullptr);
}

}  // namespace
}  // namespace omninav::mapping
