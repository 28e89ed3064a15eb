#include "omninav/sim/simulate.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "helpers/test_helpers.h"
#include "omninav/core/errors.h"
#include "omninav/io/log_reader.h"
#include "omninav/io/map_server.h"
#include "omninav/sim/world_io.h"

namespace fs = std::filesystem;

namespace omninav::sim {
namespace {

using omninav::testing::ReadText;
using omninav::testing::SourcePath;
using omninav::testing::TempDir;

World ShortCorridor() {
  World w = LoadWorld(SourcePath("data/worlds/corridor.yaml"));
  w.path = {{3.0, 0.0}};
  return w;
}

TEST(SimulateTest, WritesALogV1WithRatesTruthAndGroundTruthMap) {
  TempDir dir;
  const SimulationResult r =
      SimulateLog(ShortCorridor(), SensorConfig{}, SimulatorOptions{}, dir / "log", false);
  EXPECT_NEAR(r.path_length_m, 3.0, 0.15);
  EXPECT_GT(r.duration_s, 3.0 / 0.4);
  EXPECT_GT(r.stereo_match_share, 0.3);

  io::LogReader reader(dir / "log");  // checks time order and every record
  long counts[4] = {0, 0, 0, 0};
  double first_stereo = -1.0;
  while (auto rec = reader.Next()) {
    ++counts[rec->index()];
    if (first_stereo < 0 && std::holds_alternative<StereoRecord>(*rec)) {
      first_stereo = RecordTime(*rec);
    }
  }
  EXPECT_EQ(counts[0], r.odom_records);
  EXPECT_EQ(counts[1], r.laser_records);
  EXPECT_EQ(counts[2], r.stereo_records);
  EXPECT_EQ(counts[3], counts[0]);  // TRUTH beside every ODOM
  EXPECT_NEAR(counts[0] / r.duration_s, 50.0, 1.0);
  EXPECT_NEAR(counts[1] / r.duration_s, 10.0, 0.5);
  EXPECT_NEAR(counts[2] / r.duration_s, 10.0, 0.5);
  EXPECT_NEAR(first_stereo, 0.05, 1e-9);  // not synchronous with the LRF

  const io::GrayMap truth = io::ReadMapServer(dir / "log/truth/occupancy.yaml");
  auto at = [&](double x, double y) {
    return truth.cell(static_cast<int>((x - truth.origin_x_m) / truth.resolution_m),
                      static_cast<int>((y - truth.origin_y_m) / truth.resolution_m));
  };
  EXPECT_EQ(at(5.0, 1.0), io::GrayMap::kOccupied);  // north wall
  EXPECT_EQ(at(5.0, 0.0), io::GrayMap::kFree);      // corridor floor
}

TEST(SimulateTest, SameSeedSameLogOtherSeedOtherNoise) {
  TempDir dir;
  SimulatorOptions a;
  a.seed = 11;
  SimulateLog(ShortCorridor(), SensorConfig{}, a, dir / "a", false);
  SimulateLog(ShortCorridor(), SensorConfig{}, a, dir / "b", false);
  SimulatorOptions c = a;
  c.seed = 12;
  SimulateLog(ShortCorridor(), SensorConfig{}, c, dir / "c", false);
  EXPECT_EQ(ReadText(dir / "a/log.tsv"), ReadText(dir / "b/log.tsv"));
  EXPECT_EQ(ReadText(dir / "a/stereo/000010.png"), ReadText(dir / "b/stereo/000010.png"));
  EXPECT_NE(ReadText(dir / "a/log.tsv"), ReadText(dir / "c/log.tsv"));
}

TEST(SimulateTest, RefusesAnExistingOutputAndLeavesItUntouched) {
  TempDir dir;
  fs::create_directory(dir / "log");
  omninav::testing::WriteText(dir / "log/keep.txt", "mine");
  EXPECT_THROW(SimulateLog(ShortCorridor(), SensorConfig{}, SimulatorOptions{}, dir / "log", false),
               IoError);
  EXPECT_EQ(ReadText(dir / "log/keep.txt"), "mine");
}

TEST(SimulateTest, AnInterruptedRunLeavesNothingBehind) {
  TempDir dir;
  EXPECT_THROW(
      SimulateLog(ShortCorridor(), SensorConfig{}, SimulatorOptions{}, dir / "log", false, "",
                  [](double t) {
                    if (t > 1.0) throw Interrupted();
                  }),
      Interrupted);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(SimulateTest, AWorldWithoutPathIsBadInput) {
  TempDir dir;
  World w = ShortCorridor();
  w.path.clear();
  EXPECT_THROW(SimulateLog(w, SensorConfig{}, SimulatorOptions{}, dir / "log", false), InputError);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(SimulateTest, OdometryDriftsVisiblyOverTheLabPath) {
  TempDir dir;
  SensorConfig lrf_only;
  lrf_only.has_stereo = false;  // faster; odometry does not depend on the cameras
  const SimulationResult r = SimulateLog(LoadWorld(SourcePath("data/worlds/lab.yaml")), lrf_only,
                                         SimulatorOptions{}, dir / "lab", false);
  EXPECT_GT(r.path_length_m, 15.0);
  EXPECT_GT(r.odometry_error_m, 0.02 * r.path_length_m);
  EXPECT_LT(r.odometry_error_m, 0.15 * r.path_length_m);
}

TEST(SimulateTest, LookAroundTurnsOnceOnTheSpotBeforeThePath) {
  TempDir dir;
  World w = ShortCorridor();
  w.look_around_rad = 2 * M_PI;
  SimulatorOptions exact;
  exact.noise = false;
  const SimulationResult r = SimulateLog(w, SensorConfig{}, exact, dir / "log", false);
  io::LogReader reader(dir / "log");
  double turned = 0.0, last_theta = 0.0, moved_at = -1.0;
  bool first = true;
  while (auto rec = reader.Next()) {
    const auto* t = std::get_if<TruthRecord>(&*rec);
    if (t == nullptr) continue;
    if (!first) turned += std::fabs(NormalizeAngle(t->world_T_robot.theta - last_theta));
    first = false;
    last_theta = t->world_T_robot.theta;
    if (moved_at < 0 && t->world_T_robot.translation().norm() > 0.01) moved_at = t->time_s;
  }
  // 2 pi at 0.8 rad/s: about 7.85 s on the spot, then the 3 m of the path.
  EXPECT_NEAR(moved_at, 2 * M_PI / 0.8, 0.5);
  EXPECT_GT(turned, 2 * M_PI - 0.05);
  EXPECT_NEAR(r.path_length_m, 3.0, 0.15);
}

}  // namespace
}  // namespace omninav::sim
