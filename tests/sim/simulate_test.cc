#include "omninav/sim/simulate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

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

// Every record of a log, in file order.
std::vector<Record> ReadAll(const std::string& dir) {
  io::LogReader reader(dir);
  std::vector<Record> out;
  while (auto r = reader.Next()) out.push_back(std::move(*r));
  return out;
}

TEST(SimulatorFaultsTest, EachPresetDoesWhatItSaysAndLeavesTheRestAlone) {
  TempDir dir;
  SimulatorOptions clean;
  const SimulationResult base =
      SimulateLog(ShortCorridor(), SensorConfig{}, clean, dir / "a", false);
  EXPECT_EQ(base.faults.lrf_scans_dropped, 0);
  EXPECT_EQ(base.faults.stereo_frames_blacked_out, 0);
  EXPECT_FALSE(ApplyFaultPreset("no-such-fault", &clean.faults));

  // LRF outages: whole scans missing, in runs of 5, the count reported; stereo untouched.
  SimulatorOptions o = clean;
  o.faults.lrf_outage_rate = 0.05;
  const SimulationResult lrf = SimulateLog(ShortCorridor(), SensorConfig{}, o, dir / "b", false);
  EXPECT_GT(lrf.faults.lrf_scans_dropped, 0);
  EXPECT_EQ(lrf.laser_records + lrf.faults.lrf_scans_dropped, base.laser_records);
  EXPECT_EQ(lrf.stereo_records, base.stereo_records);
  EXPECT_DOUBLE_EQ(lrf.stereo_match_share, base.stereo_match_share);
  // Every interval is one period, or one more than a whole number of 5-scan outages.
  long missing = 0, gaps = 0;
  double prev = -0.1;  // the scan before the first, at 10 Hz
  for (const Record& r : ReadAll(dir / "b")) {
    if (!std::holds_alternative<LaserRecord>(r)) continue;
    const long skipped = std::lround((RecordTime(r) - prev) / 0.1) - 1;
    if (skipped > 0) {
      EXPECT_EQ(skipped % 5, 0) << "at " << RecordTime(r);
      missing += skipped;
      ++gaps;
    }
    prev = RecordTime(r);
  }
  EXPECT_GT(gaps, 0);
  EXPECT_LE(lrf.faults.lrf_scans_dropped - missing, 4);  // an outage may run past the end

  // Stereo blackouts: frames written, every pixel unmatched; the others as before.
  o = clean;
  ASSERT_TRUE(ApplyFaultPreset("stereo-blackout", &o.faults));
  o.faults.stereo_blackout_rate = 0.1;
  const SimulationResult st = SimulateLog(ShortCorridor(), SensorConfig{}, o, dir / "c", false);
  EXPECT_EQ(st.stereo_records, base.stereo_records);
  EXPECT_GT(st.faults.stereo_frames_blacked_out, 0);
  long blank = 0;
  for (const Record& r : ReadAll(dir / "c")) {
    if (const auto* f = std::get_if<StereoRecord>(&r)) {
      blank += std::all_of(f->disparity.data.begin(), f->disparity.data.end(),
                           [](uint16_t v) { return v == 0; });
    }
  }
  EXPECT_EQ(blank, st.faults.stereo_frames_blacked_out);

  // A stuck wheel: odometry turns where the robot drove straight, only while it lasts.
  o = clean;
  o.noise = false;
  o.faults.stuck_wheel_start_s = 2.0;
  o.faults.stuck_wheel_duration_s = 1.0;
  const SimulationResult wheel = SimulateLog(ShortCorridor(), SensorConfig{}, o, dir / "d", false);
  EXPECT_NEAR(wheel.faults.stuck_wheel_s, 1.0, 0.011);
  // Straight at 0.4 m/s: the right wheel's 0.4 m read as a 0.8 rad turn (track 0.5 m).
  EXPECT_NEAR(wheel.odometry_heading_error_rad, 0.8, 0.1);

  // Jitter: stamps off the 10 Hz grid by about 10 ms, the log still in time order.
  o = clean;
  ASSERT_TRUE(ApplyFaultPreset("jitter", &o.faults));
  SimulateLog(ShortCorridor(), SensorConfig{}, o, dir / "e", false);
  double sum2 = 0.0, worst = 0.0;
  long n = 0;
  for (const Record& r : ReadAll(dir / "e")) {  // the reader checks the order
    if (!std::holds_alternative<LaserRecord>(r)) continue;
    const double t = RecordTime(r);
    const double off = t - std::round(t * 10.0) / 10.0;
    sum2 += off * off;
    worst = std::max(worst, std::fabs(off));
    ++n;
  }
  ASSERT_GT(n, 50);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.003);
  EXPECT_LE(worst, 0.03 + 1e-9);  // clipped at 3 sigma
}

}  // namespace
}  // namespace omninav::sim
