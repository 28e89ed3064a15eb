// The mapping issue's scenarios on simulated logs with truth poses: the paper's table and
// blackout curtain (Fig. 11), the low box before a tall wall (Fig. 4), and the accuracy of
// the whole lab map for every visibility mode.

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <map>
#include <memory>

#include "helpers/test_helpers.h"
#include "omninav/core/enum_names.h"
#include "omninav/io/config_io.h"
#include "omninav/io/map_server.h"
#include "omninav/io/record_source.h"
#include "omninav/mapping/log_mapper.h"
#include "omninav/mapping/map_evaluation.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"

namespace omninav::mapping {
namespace {

using omninav::testing::SourcePath;
using omninav::testing::TempDir;

struct Mapped {
  std::unique_ptr<MapBuilder> map;
  MapLogResult run;
  MapAccuracy accuracy;
};

// Simulates `world` once (seed 1) and maps it with truth poses in each visibility mode, the
// other options as `base`.
class Scenario {
 public:
  explicit Scenario(const std::string& world, const MappingOptions& base = MappingOptions{}) {
    const std::string log = dir_ / "log";
    sim::SimulateLog(sim::LoadWorld(SourcePath("data/worlds/" + world + ".yaml")), SensorConfig{},
                     SimulatorOptions{}, log, false);
    const io::GrayMap truth = io::ReadMapServer(log + "/truth/occupancy.yaml");
    for (VisibilityMode mode :
         {VisibilityMode::kOff, VisibilityMode::kRay, VisibilityMode::kCell}) {
      MappingOptions options = base;
      options.visibility = mode;
      auto source = io::OpenLog(log);
      Mapped& m = mapped_[mode];
      m.map = std::make_unique<MapBuilder>(options, source->sensors());
      m.run = MapLog(*source, m.map.get(), MapLogOptions{});
      m.accuracy = EvaluateMap(*m.map, truth, m.run.truth);
    }
  }
  const Mapped& at(VisibilityMode mode) const { return mapped_.at(mode); }

 private:
  TempDir dir_;
  std::map<VisibilityMode, Mapped> mapped_;
};

const Scenario& Lab() {
  static const Scenario* lab = new Scenario("lab");
  return *lab;
}
// The paper's free space (stereo_free_sight_height_m off): eq. (3) alone keeps the low box.
MappingOptions PaperFreeSpace() {
  MappingOptions o;
  o.stereo_free_sight_height_m = 0.0;
  return o;
}
const Scenario& LowBeforeTall() {
  static const Scenario* s = new Scenario("low_before_tall", PaperFreeSpace());
  return *s;
}

// Share of the cells of [x0, x1] x [y0, y1] (cell centres) for which `pred` holds.
double Share(double x0, double x1, double y0, double y1,
             const std::function<bool(const CellIndex&)>& pred) {
  int n = 0, yes = 0;
  for (double y = y0 + 0.025; y < y1; y += 0.05) {
    for (double x = x0 + 0.025; x < x1; x += 0.05) {
      const CellIndex c = WorldToCell({x, y}, 0.05);
      ++n;
      yes += pred(c);
    }
  }
  return n ? static_cast<double>(yes) / n : 0.0;
}

TEST(ScenarioTest, TableTopForStereoLegsForTheLrfAndNoFreeSpaceUnderIt) {
  const MapBuilder& map = *Lab().at(VisibilityMode::kCell).map;
  // Table A: top 1.2 x 0.8 m at (2.0, 1.8), 0.68-0.72 m high, legs 0.55/0.35 m from the centre.
  const double x0 = 1.4, x1 = 2.6, y0 = 1.4, y1 = 2.2;
  auto near_leg = [](const CellIndex& c) {
    const Eigen::Vector2d p = CellCenter(c, 0.05);
    for (double lx : {1.45, 2.55})
      for (double ly : {1.45, 2.15})
        if ((p - Eigen::Vector2d(lx, ly)).norm() < 0.1) return true;
    return false;
  };
  const double lrf_off_legs = Share(x0, x1, y0, y1, [&](const CellIndex& c) {
    return !near_leg(c) && map.LrfClass(c) == CellClass::kObstacle;
  });
  int legs_seen = 0;
  for (double lx : {1.45, 2.55}) {
    for (double ly : {1.45, 2.15}) {
      legs_seen += Share(lx - 0.05, lx + 0.05, ly - 0.05, ly + 0.05, [&](const CellIndex& c) {
                     return map.LrfClass(c) == CellClass::kObstacle;
                   }) > 0.0;
    }
  }
  const double stereo_top = Share(x0, x1, y0, y1, [&](const CellIndex& c) {
    return map.StereoClass(c) == CellClass::kObstacle;
  });
  const double not_free = Share(x0, x1, y0, y1, [&](const CellIndex& c) { return !map.Free(c); });
  std::printf(
      "table: LRF obstacle off the legs %.1f%%, legs seen by the LRF %d/4, stereo "
      "obstacle %.1f%% of the top, free-space map not free %.1f%%\n",
      100 * lrf_off_legs, legs_seen, 100 * stereo_top, 100 * not_free);
  EXPECT_LT(lrf_off_legs, 0.05);  // the LRF sees under the top
  EXPECT_GE(legs_seen, 3);
  EXPECT_GT(stereo_top, 0.5);
  EXPECT_GE(not_free, 0.95);
}

TEST(ScenarioTest, BlackoutCurtainIsUndecidedForStereoAndAnObstacleForTheLrf) {
  const MapBuilder& map = *Lab().at(VisibilityMode::kCell).map;
  // The textureless partition at x in [5.0, 5.05] m, y from 0.5 to 3.0 m.
  const double x0 = 5.0, x1 = 5.05, y0 = 0.6, y1 = 2.9;
  // Along its length, row by row of its two cells: stereo leaves a cell of the row undecided
  // with observation, the LRF sees one as an obstacle, the free-space map has no gap.
  auto per_row = [&](const std::function<bool(const CellIndex&)>& pred) {
    return Share(x0, x0 + 0.05, y0, y1, [&](const CellIndex& c) {
      return pred(c) || pred({c.x + 1, c.y});
    });
  };
  const double stereo_undecided = per_row([&](const CellIndex& c) {
    return map.StereoClass(c) == CellClass::kUndecidedWithObservation;
  });
  const double stereo_free = Share(
      x0, x1, y0, y1, [&](const CellIndex& c) { return map.StereoClass(c) == CellClass::kFree; });
  const double lrf_rows =
      per_row([&](const CellIndex& c) { return map.LrfClass(c) == CellClass::kObstacle; });
  const double not_free = per_row([&](const CellIndex& c) { return !map.Free(c); });
  std::printf(
      "curtain (rows along its length): stereo undecided with observation %.1f%%, LRF "
      "obstacle %.1f%%, free-space map not free %.1f%%; stereo free cells %.1f%%\n",
      100 * stereo_undecided, 100 * lrf_rows, 100 * not_free, 100 * stereo_free);
  EXPECT_GT(stereo_undecided, 0.9);
  EXPECT_GE(lrf_rows, 0.95);
  EXPECT_GE(not_free, 0.95);
}

TEST(ScenarioTest, LowBoxIsErasedWithoutTheVisibilityCheckAndKeptWithIt) {
  // The 0.3 m box at x in [3.8, 4.2], y in [-0.5, 0.5], below the LRF's plane.
  const double x0 = 3.8, x1 = 4.2, y0 = -0.5, y1 = 0.5;
  std::map<VisibilityMode, double> stereo_obstacle, not_free;
  for (VisibilityMode mode : {VisibilityMode::kOff, VisibilityMode::kRay, VisibilityMode::kCell}) {
    const MapBuilder& map = *LowBeforeTall().at(mode).map;
    stereo_obstacle[mode] = Share(x0, x1, y0, y1, [&](const CellIndex& c) {
      return map.StereoClass(c) == CellClass::kObstacle;
    });
    not_free[mode] = Share(x0, x1, y0, y1, [&](const CellIndex& c) { return !map.Free(c); });
    std::printf("low box, visibility %-4s: stereo obstacle %.1f%%, not free %.1f%%\n", NameOf(mode),
                100 * stereo_obstacle[mode], 100 * not_free[mode]);
  }
  // Fig. 4: without the check the box fades from the stereo map once it leaves the view.
  EXPECT_LT(stereo_obstacle[VisibilityMode::kOff], 0.05);
  EXPECT_LT(not_free[VisibilityMode::kOff], 0.05);
  // With the check, by ray (the paper) or by cell, it stays.
  for (VisibilityMode mode : {VisibilityMode::kRay, VisibilityMode::kCell}) {
    EXPECT_GT(stereo_obstacle[mode], 0.95) << NameOf(mode);
    EXPECT_GT(not_free[mode], 0.95) << NameOf(mode);
  }
  // Beyond the paper, without eq. (3): the lines of sight over the box to the wall pass above
  // the box, so they do not show its cells free (stereo_free_sight_height_m, the default).
  MappingOptions sight_rule;
  sight_rule.visibility = VisibilityMode::kOff;
  const Scenario kept("low_before_tall", sight_rule);
  const MapBuilder& map = *kept.at(VisibilityMode::kOff).map;
  EXPECT_GT(Share(x0, x1, y0, y1,
                  [&](const CellIndex& c) { return map.StereoClass(c) == CellClass::kObstacle; }),
            0.95);
}

// The stereo layer's events read the tree: the same log mapped twice, the box's columns
// cleared in one tree once the box has left the view; from there on eq. (3) has no
// heights to keep the box by, and the views over it erase it (with the paper's free space:
// the sight rule would keep it without heights).
TEST(ScenarioTest, TheBoxClearedInTheTreeIsErasedByTheNextViews) {
  TempDir dir;
  const std::string log = dir / "log";
  sim::SimulateLog(sim::LoadWorld(SourcePath("data/worlds/low_before_tall.yaml")), SensorConfig{},
                   SimulatorOptions{}, log, false);
  auto box_share = [](const MapBuilder& map) {
    return Share(3.8, 4.2, -0.5, 0.5,
                 [&](const CellIndex& c) { return map.StereoClass(c) == CellClass::kObstacle; });
  };
  std::unique_ptr<io::RecordSource> source = io::OpenLog(log);
  MapBuilder untouched(PaperFreeSpace(), source->sensors());
  const MapLogResult whole = MapLog(*source, &untouched, MapLogOptions{});
  // The time the robot passes x = 2.3 m (1.5 m before the box: out of the view, from 1.7 m).
  double t_edit = 0.0;
  for (const StampedPose& s : whole.truth.poses()) {
    if (s.pose.translation().x() >= 2.3) {
      t_edit = s.time_s;
      break;
    }
  }
  ASSERT_GT(t_edit, 0.0);
  MapBuilder edited(PaperFreeSpace(), source->sensors());
  MapLogOptions before, after;
  before.to_s = t_edit;
  after.from_s = std::nextafter(t_edit, 1e300);
  MapLog(*io::OpenLog(log), &edited, before);
  const double box_before = box_share(edited);
  for (double y = -0.475; y < 0.5; y += 0.05)
    for (double x = 3.825; x < 4.2; x += 0.05)
      for (double z = 0.075; z < 1.1; z += 0.05) edited.SetVoxel(x, y, z, -2.0f);
  MapLog(*io::OpenLog(log), &edited, after);
  std::printf(
      "low box, stereo obstacle share: %.1f%% when cleared, %.1f%% at the end as mapped, "
      "%.1f%% at the end with the tree cleared\n",
      100 * box_before, 100 * box_share(untouched), 100 * box_share(edited));
  EXPECT_GT(box_before, 0.95);
  EXPECT_GT(box_share(untouched), 0.95);
  EXPECT_LT(box_share(edited), 0.5);
}

TEST(ScenarioTest, LabMapAccuracyForEveryVisibilityMode) {
  for (VisibilityMode mode : {VisibilityMode::kOff, VisibilityMode::kRay, VisibilityMode::kCell}) {
    const MapAccuracy& a = Lab().at(mode).accuracy;
    std::printf(
        "lab, visibility %-4s: false-free %.3f%% (%ld of %ld truth-occupied observed), "
        "coverage %.2f%% (%ld of %ld truth-free near the path)\n",
        NameOf(mode), 100 * a.false_free_share(), a.false_free, a.truth_occupied_observed,
        100 * a.free_coverage(), a.free_near_path, a.truth_free_near_path);
    EXPECT_GT(a.truth_occupied_observed, 2000);
    EXPECT_GT(a.truth_free_near_path, 20000);
  }
  const MapAccuracy& def = Lab().at(MappingOptions{}.visibility).accuracy;
  EXPECT_LE(def.false_free_share(), 0.01);  // the targets
  EXPECT_GE(def.free_coverage(), 0.85);
}

}  // namespace
}  // namespace omninav::mapping
