// Issue 16: a log of rendered image pairs, matched by OpenCV's SGBM as `build` does
// (pipeline::ReadOptionsFor), mapped with truth poses.

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

#include "helpers/test_helpers.h"
#include "omninav/io/record_source.h"
#include "omninav/mapping/log_mapper.h"
#include "omninav/pipeline/log_input.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"

namespace omninav::pipeline {
namespace {

using omninav::testing::SourcePath;
using omninav::testing::TempDir;

int Count(double x0, double x1, double y0, double y1,
          const std::function<bool(const mapping::CellIndex&)>& pred) {
  int n = 0;
  for (double y = y0 + 0.025; y < y1; y += 0.05) {
    for (double x = x0 + 0.025; x < x1; x += 0.05) n += pred(mapping::WorldToCell({x, y}, 0.05));
  }
  return n;
}

// The cells of low_before_tall's low box (8 x 20) that a log's map, with truth poses, makes
// stereo obstacle and free: [0] without stereo_free_sight_height_m, [1] with it.
struct BoxCells {
  int obstacle[2] = {0, 0}, free[2] = {0, 0};
  int stereo_frames = 0;
};
BoxCells MapLowBox(const std::string& log) {
  BoxCells cells;
  for (bool rule : {false, true}) {
    Config config;
    if (!rule) config.mapping.stereo_free_sight_height_m = 0.0;
    auto source = io::OpenLog(log, ReadOptionsFor(config));
    const SensorConfig sensors = MappingSensors(source->sensors(), config);
    EXPECT_EQ(sensors.stereo.input, StereoInput::kImages);
    EXPECT_EQ(sensors.stereo.disparity_sigma_px, config.matcher.disparity_sigma_px);
    mapping::MapBuilder map(MappingOptionsFor(source->sensors(), config), sensors);
    cells.stereo_frames = mapping::MapLog(*source, &map, mapping::MapLogOptions{}).stereo_frames;
    cells.obstacle[rule] = Count(3.8, 4.2, -0.5, 0.5, [&](const mapping::CellIndex& c) {
      return map.StereoClass(c) == mapping::CellClass::kObstacle;
    });
    cells.free[rule] =
        Count(3.8, 4.2, -0.5, 0.5, [&](const mapping::CellIndex& c) { return map.Free(c); });
  }
  return cells;
}

// The low box of low_before_tall (0.4 x 1.0 m, 0.3 m tall) before the tall wall. Near it, the
// matcher loses it: its bottom rows' matches lie outside the upper camera's view, and the
// box's slanted top and thin face are ambiguous. The columns then see only the wall behind,
// whose lines of sight pass above the box: they must not clear it
// (stereo_free_sight_height_m). Without the rule most of the box is freed.
TEST(StereoImagesTest, TheLowBoxSurvivesTheMatcherLosingItNearby) {
  TempDir dir;
  SimulatorOptions sim;
  sim.stereo = StereoInput::kImages;
  sim::SimulateLog(sim::LoadWorld(SourcePath("data/worlds/low_before_tall.yaml")), SensorConfig{},
                   sim, dir / "log", false);
  const BoxCells box = MapLowBox(dir / "log");
  EXPECT_GT(box.stereo_frames, 100);
  const int* obstacle = box.obstacle;
  const int* free = box.free;
  // 8 x 20 cells; the two its south edge row's matches miss most often may go.
  EXPECT_GE(obstacle[true], 152) << "at least 95% stereo obstacle";
  EXPECT_LE(free[true], 2);
  EXPECT_GT(free[false], 40) << "without the rule the matcher's losses free the box";
  std::printf("low box: %d / 160 cells stereo obstacle, %d free (without the rule: %d, %d)\n",
              obstacle[true], free[true], obstacle[false], free[false]);
}

// A wall of horizontal slats (`texture: repetitive`: stripes that repeat along the vertical
// epipolar lines) 2 m beside the robot's path: SGBM's wrong matches on it are the matcher's
// repetitive-texture error (bench/stereo_eval). The matcher's filters - uniqueness ratio,
// left-right check, speckle filter - keep them from putting obstacles in the free space in
// front of the wall: at most 1% of the strip's cells (the stated rate; measured: none).
// Without the three filters the wrong matches put 482 cells there.
TEST(StereoImagesTest, ARepetitiveWallsWrongMatchesPutNoObstaclesInFrontOfIt) {
  TempDir dir;
  sim::World world;
  world.objects = {omninav::testing::Box(3.0, 2.05, 10.0, 0.1, 0.0, 2.5)};
  world.objects[0].repetitive = true;
  world.path = {Eigen::Vector2d(5.0, 0.0)};
  SimulatorOptions sim;
  sim.stereo = StereoInput::kImages;
  sim::SimulateLog(world, SensorConfig{}, sim, dir / "log", false);
  int phantoms[2], wall[2];
  for (bool filters : {false, true}) {
    Config config;
    if (!filters) {
      config.matcher.uniqueness_ratio = 0;
      config.matcher.disp12_max_diff = -1;
      config.matcher.speckle_window = 0;
    }
    auto source = io::OpenLog(dir / "log", ReadOptionsFor(config));
    mapping::MapBuilder map(MappingOptionsFor(source->sensors(), config),
                            MappingSensors(source->sensors(), config));
    const mapping::MapLogResult run = mapping::MapLog(*source, &map, mapping::MapLogOptions{});
    EXPECT_GT(run.stereo_frames, 50);
    auto obstacle = [&](const mapping::CellIndex& c) {
      return map.StereoClass(c) == mapping::CellClass::kObstacle;
    };
    phantoms[filters] = Count(0.0, 5.0, 0.5, 1.7, obstacle);  // 100 x 24 cells in front
    wall[filters] = Count(0.0, 5.0, 2.0, 2.1, obstacle);      // the wall's 100 x 2 cells
  }
  std::printf(
      "in front of the repetitive wall: %d of 2400 cells stereo obstacle (without the "
      "filters %d); the wall %d of 200 (%d)\n",
      phantoms[true], phantoms[false], wall[true], wall[false]);
  EXPECT_LE(phantoms[true], 24) << "at most 1% of the strip";
  EXPECT_GT(phantoms[false], 2 * phantoms[true] + 24) << "the scene does not test the filters";
}

// Plain floor (a `floor:` region, `textured: false`) over the 1.8 m before the low box: the
// matcher finds nothing on it, so no floor pixel's line of sight comes down in front of the
// box, and once the box leaves the cameras' view its columns see only the tall wall behind,
// whose lines pass above the box. The box must stay: 95% of its cells stereo obstacle, at
// most 2 free (measured 158 and 2). With stereo_free_sight_height_m off, 62 of its 160 cells
// are freed (with the disparity model instead of the matcher, either that rule or the
// visibility check alone keeps it).
TEST(StereoImagesTest, PlainFloorBeforeTheLowBoxDoesNotFreeIt) {
  TempDir dir;
  sim::World world = sim::LoadWorld(SourcePath("data/worlds/low_before_tall.yaml"));
  sim::FloorRegion plain;
  plain.center = {2.9, 0.0};
  plain.size = {1.8, 2.0};
  world.floor.push_back(plain);
  SimulatorOptions sim;
  sim.stereo = StereoInput::kImages;
  sim::SimulateLog(world, SensorConfig{}, sim, dir / "log", false);
  const BoxCells box = MapLowBox(dir / "log");
  const int* obstacle = box.obstacle;
  const int* free = box.free;
  std::printf(
      "low box behind plain floor: %d / 160 stereo obstacle, %d free (without the "
      "rule: %d, %d)\n",
      obstacle[true], free[true], obstacle[false], free[false]);
  EXPECT_GE(obstacle[true], 152);
  EXPECT_LE(free[true], 2);
  EXPECT_GT(free[false], 40) << "the scene does not test the rule";
}

// The cells of [x0, x1] x [y0, y1] that a log's fused map, with truth poses and `config`,
// shows free.
int FreeCells(const std::string& log, const Config& config, double x0, double x1, double y0,
              double y1) {
  auto source = io::OpenLog(log, ReadOptionsFor(config));
  mapping::MapBuilder map(MappingOptionsFor(source->sensors(), config),
                          MappingSensors(source->sensors(), config));
  mapping::MapLog(*source, &map, mapping::MapLogOptions{});
  return Count(x0, x1, y0, y1, [&](const mapping::CellIndex& c) { return map.Free(c); });
}

// A table (top 1.2 x 0.8 m, 0.68-0.72 m, on four thin legs) 1.4 m beside the path, a textured
// wall 0.8 m behind it. From the path the cameras see the top at a grazing angle, in two to
// five rows that SGBM cannot match and fills with the wall's disparity; the LRF sees only
// the legs. Those lines of sight would show the table free. With the sweep's checks of the
// matcher's answers few of its 384 cells are free; without them 58 (with the default
// thin-obstacle weighing, 0.01 m, which weakens the far views' free events as well). (The
// columns' gap rule, which these lines would also defeat, has its own test:
// StereoWallTest.MissingRowsAreBridgedUpToTheGapAllowance.)
TEST(StereoImagesTest, ATableTopSeenEdgeOnIsNotFreed) {
  TempDir dir;
  sim::World world;
  world.objects = {omninav::testing::Box(3.0, 3.05, 8.0, 0.1, 0.0, 2.5),
                   omninav::testing::Box(3.0, 1.8, 1.2, 0.8, 0.68, 0.72)};
  for (double x : {2.43, 3.57}) {
    for (double y : {1.43, 2.17})
      world.objects.push_back(omninav::testing::Box(x, y, 0.04, 0.04, 0.0, 0.68));
  }
  world.path = {{6.0, 0.0}};
  SimulatorOptions sim;
  sim.stereo = StereoInput::kImages;
  sim::SimulateLog(world, SensorConfig{}, sim, dir / "log", false);
  const Config defaults;
  Config unchecked;
  unchecked.matcher.sweep_min_match_ncc = -1.0;
  unchecked.matcher.sweep_veto_margin = -1.0;
  auto table = [&](const Config& c) { return FreeCells(dir / "log", c, 2.4, 3.6, 1.4, 2.2); };
  const int free = table(defaults), free_unchecked = table(unchecked);
  std::printf("table top: %d of 384 cells free (the matcher's answers unchecked: %d)\n", free,
              free_unchecked);
  constexpr int kBound = 8;
  EXPECT_LE(free, kBound);
  EXPECT_GT(free_unchecked, 4 * kBound) << "the scene does not test the checks";
}

}  // namespace
}  // namespace omninav::pipeline
