// The beyond-the-paper rules of the mapping, each in a scene where switching it off changes
// the result, and the branch of eq. (3) where an old obstacle conflicts with the line of
// sight (docs/design.md, Mapping).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <functional>

#include "helpers/test_helpers.h"
#include "omninav/mapping/height_tree.h"
#include "omninav/mapping/map_builder.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"

namespace omninav::mapping {
namespace {

using omninav::testing::Box;

constexpr double kRes = 0.05;

sim::World Wall(double x) {
  sim::World w;
  w.objects = {Box(x + 0.05, 0.0, 0.1, 10.0, 0.0, 2.5)};
  return w;
}

StereoRecord StereoFrame(const sim::World& world, const Pose2& pose, bool noise, uint64_t seed,
                         const SensorConfig& sensors = SensorConfig{}) {
  const sim::RayCaster caster(world);
  SimulatorOptions o;
  o.noise = noise;
  sim::StereoSimulator sim(caster, sensors.stereo, o, seed);
  return sim.Frame(0.0, pose);
}

LaserRecord Scan(const sim::World& world, const Pose2& pose,
                 const SensorConfig& sensors = SensorConfig{}) {
  const sim::RayCaster caster(world);
  SimulatorOptions o;
  o.noise = false;
  sim::LrfSimulator sim(caster, sensors.lrf, o, 1);
  return sim.Scan(0.0, pose);
}

// Cells of [x0, x1] x [y0, y1] (cell centres) for which pred holds.
int Count(double x0, double x1, double y0, double y1,
          const std::function<bool(const CellIndex&)>& pred) {
  int n = 0;
  for (double y = y0; y <= y1 + 1e-9; y += kRes)
    for (double x = x0; x <= x1 + 1e-9; x += kRes) n += pred(WorldToCell({x, y}, kRes));
  return n;
}

// The tree's occupied voxels in the strip |y| <= 0.5 farther than `tol` from the wall face.
int VoxelsOffTheWall(const MapBuilder& map, double face, double tol) {
  const HeightOcTree& tree = map.octree();
  int n = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it) || std::fabs(it.getY()) > 0.5) continue;
    n += std::fabs(it.getX() - (face + 0.05)) > 0.05 + tol;
  }
  return n;
}

// stereo_snap_to_range: the pixels of one surface go into the tree at their run's range, so
// noisy frames of a wall leave far fewer voxels off it.
TEST(MappingRulesTest, SnapToRangeKeepsTheWallsVoxelsOnTheWall) {
  const sim::World world = Wall(3.0);
  int off[2], heights_in_front[2];
  for (bool snap : {false, true}) {
    MappingOptions o;
    o.stereo_snap_to_range = snap;
    MapBuilder map(o, SensorConfig{});
    for (int i = 0; i < 10; ++i)
      map.InsertStereo(StereoFrame(world, Pose2(), true, i + 1).disparity, Pose2());
    map.Finish();
    off[snap] = VoxelsOffTheWall(map, 3.0, 0.10);
    heights_in_front[snap] =
        Count(2.0, 2.875, -0.5, 0.5, [&](const CellIndex& c) { return map.cell(c).height.n >= 3; });
  }
  // Measured: 1130 voxels off without the rule, 506 with it; cells in front of the wall with
  // three or more height observations (old obstacles for eq. 3): 83 and 8.
  EXPECT_GT(off[false], 200);
  EXPECT_LT(off[true], off[false] / 2);
  EXPECT_LT(heights_in_front[true], heights_in_front[false] / 4);
}

// lrf_resolves_stereo_range: where the LRF layer has the wall inside the stereo's interval,
// the stereo's O event goes to the LRF's cell (-/+ one) instead of the whole interval.
TEST(MappingRulesTest, TheLrfsRangeNarrowsTheStereosInterval) {
  const sim::World world = Wall(4.0);
  SensorConfig sensors;
  sensors.lrf.beams = 181;
  double in_front[2];
  for (bool rule : {false, true}) {
    MappingOptions o;
    o.lrf_resolves_stereo_range = rule;
    MapBuilder map(o, sensors);
    map.InsertScan(Scan(world, Pose2(), sensors), Pose2());
    ASSERT_EQ(map.LrfClass(WorldToCell({3.975, 0.01}, kRes)), CellClass::kObstacle);
    map.InsertStereo(StereoFrame(world, Pose2(), false, 1, sensors).disparity, Pose2());
    // At 4 m the stereo's interval reaches 3.84 m; the LRF's O cells start at 3.95 m.
    in_front[rule] = map.StereoProbability(WorldToCell({3.875, 0.01}, kRes));
  }
  EXPECT_NEAR(in_front[false], 0.7, 1e-6);
  EXPECT_NEAR(in_front[true], 0.3, 1e-6);
}

// fusion_height_check: in front of a wall the stereo's blurred intervals say obstacle where
// the LRF sees free space; the wall's material crosses the LRF's plane, so with the rule
// those cells are free, and the wall itself stays an obstacle either way.
// With fusion_min_views 3 (the default) a cell needs three such views: the blur here has a
// view or two per cell (ten frames from one pose), and stays.
TEST(MappingRulesTest, TheLrfFreesTheStereosBlurOfASurfaceItSees) {
  const sim::World world = Wall(3.0);
  int free_in_front[3], free_wall[3];
  for (int rule : {0, 1, 2}) {  // off, on with one view, on with the default three
    MappingOptions o;
    o.fusion_height_check = rule > 0;
    o.lrf_resolves_stereo_range = false;  // the blur stays over the stereo's interval
    o.stereo_free_sight_height_m = 0.0;   // the paper's free space up to the interval
    if (rule == 1) o.fusion_min_views = 1;
    MapBuilder map(o, SensorConfig{});
    for (int i = 0; i < 10; ++i) {
      map.InsertScan(Scan(world, Pose2()), Pose2());
      map.InsertStereo(StereoFrame(world, Pose2(), true, i + 1).disparity, Pose2());
    }
    auto is_free = [&](const CellIndex& c) { return map.Free(c); };
    free_in_front[rule] = Count(2.80, 2.925, -0.2, 0.2, is_free);
    free_wall[rule] = Count(3.025, 3.025, -0.2, 0.2, is_free);
  }
  EXPECT_GT(free_in_front[1], free_in_front[0]);
  EXPECT_EQ(free_in_front[2], free_in_front[0]);
  for (int rule : {0, 1, 2}) EXPECT_EQ(free_wall[rule], 0);
}

// fusion_surface_radius_m: a glass panel the LRF looks through is seen by the stereo (its
// print, its reflections) down to the floor, across the LRF's plane, in every view (noise-free
// frames); the height check alone would take the LRF's word and free it. The blur the check is
// for lies near a surface the LRF sees; the panel is 1 m from the wall behind it, the nearest,
// and stays blocked.
TEST(MappingRulesTest, AGlassPanelTheLrfLooksThroughStaysBlocked) {
  constexpr double kGlass = 2.025;
  sim::World world = Wall(3.0);
  sim::WorldObject glass = Box(kGlass, 0.0, 0.05, 1.5, 0.0, 2.0);
  glass.lrf_visible = false;
  world.objects.push_back(glass);
  int free_glass[2], free_in_front[2];
  for (bool rule : {false, true}) {
    MappingOptions o;  // the default radius, 0.3 m, with the height check on
    o.fusion_height_check = true;
    if (!rule) o.fusion_surface_radius_m = 0.0;
    MapBuilder map(o, SensorConfig{});
    for (int i = 0; i < 10; ++i) {
      const Pose2 pose(0.0, 0.1 * (i % 3 - 1), 0.0);
      map.InsertScan(Scan(world, pose), pose);
      map.InsertStereo(StereoFrame(world, pose, false, i + 1).disparity, pose);
    }
    ASSERT_EQ(map.LrfClass(WorldToCell({kGlass, 0.01}, kRes)), CellClass::kFree);
    ASSERT_EQ(map.StereoClass(WorldToCell({kGlass, 0.01}, kRes)), CellClass::kObstacle);
    auto is_free = [&](const CellIndex& c) { return map.Free(c); };
    free_glass[rule] = Count(kGlass, kGlass, -0.5, 0.5, is_free);  // 21 cells
    free_in_front[rule] = Count(0.5, 1.7, -0.2, 0.2, is_free);
  }
  EXPECT_GE(free_glass[false], 10) << "the scene does not test the rule";
  EXPECT_EQ(free_glass[true], 0);
  EXPECT_EQ(free_in_front[true], free_in_front[false]);  // the free space before it is kept
}

// Eq. (3) in `ray` mode, the conflict branch: a low box seen from afar and a box behind it
// seen often are old obstacles; when the box behind is gone and the wall beyond is seen, the
// box's remains are not below the new line of sight - a conflict, which (measured often
// enough: visibility_conflict_heights) makes the ray update free space after all, so the
// remains fade. Without the branch the whole ray would keep them.
TEST(MappingRulesTest, AnOldObstacleAboveTheLineOfSightLetsTheRayClear) {
  sim::World before = Wall(3.5);
  before.objects.push_back(Box(1.55, 0.0, 0.1, 0.6, 0.0, 0.3));  // low box
  before.objects.push_back(Box(2.5, 0.0, 0.2, 0.6, 0.0, 0.6));   // the box that goes
  sim::World after = Wall(3.5);
  after.objects.push_back(before.objects[0]);
  double remains[2];
  for (int conflict : {7, 65535}) {
    MappingOptions o;
    o.visibility = VisibilityMode::kRay;
    o.visibility_conflict_heights = conflict;
    MapBuilder map(o, SensorConfig{});
    const Pose2 far(-2.0, 0.0, 0.0);
    for (int i = 0; i < 5; ++i) map.InsertStereo(StereoFrame(before, far, false, 1).disparity, far);
    for (int i = 0; i < 8; ++i)
      map.InsertStereo(StereoFrame(before, Pose2(), false, 1).disparity, Pose2());
    const CellIndex box = WorldToCell({2.425, 0.01}, kRes);
    ASSERT_GE(map.cell(box).height.n, 7);
    ASSERT_EQ(map.StereoClass(box), CellClass::kObstacle);
    ASSERT_EQ(map.StereoClass(WorldToCell({1.525, 0.01}, kRes)), CellClass::kObstacle);
    const double p0 = map.StereoProbability(box);
    map.InsertStereo(StereoFrame(after, Pose2(), false, 1).disparity, Pose2());
    remains[conflict == 7] = map.StereoProbability(box) - p0;
  }
  EXPECT_LT(remains[true], -0.01);         // the free update went through (from the clamp)
  EXPECT_NEAR(remains[false], 0.0, 1e-9);  // the ray was skipped
}

}  // namespace
}  // namespace omninav::mapping
