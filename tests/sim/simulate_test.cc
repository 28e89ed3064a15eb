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

// The true poses of a log, in time order.
std::vector<Pose2> TruthPoses(const std::string& dir) {
  io::LogReader reader(dir);
  std::vector<Pose2> out;
  while (auto r = reader.Next()) {
    if (const auto* t = std::get_if<TruthRecord>(&*r)) out.push_back(t->world_T_robot);
  }
  return out;
}

TEST(SimulateTest, ALoopPathIsDrivenInFullThroughEveryWaypointInOrder) {
  // The bundled loop ends where it starts: the follower used to take its end for reached at
  // once and wrote a log of 0.0 s.
  TempDir dir;
  World w = LoadWorld(SourcePath("data/worlds/office_loop.yaml"));
  w.look_around_rad = 0.0;  // the path alone
  ASSERT_LT((w.path.back() - w.start.translation()).norm(), 1e-9);
  double length = (w.path.front() - w.start.translation()).norm();
  for (size_t k = 1; k < w.path.size(); ++k) length += (w.path[k] - w.path[k - 1]).norm();
  ASSERT_NEAR(length, 48.0, 1e-9);
  SensorConfig lrf_only;
  lrf_only.has_stereo = false;
  const SimulationResult r = SimulateLog(w, lrf_only, SimulatorOptions{}, dir / "log", false);
  // Pure pursuit cuts each of the four corners by some 0.25 m and turns there at 0.8 rad/s.
  EXPECT_NEAR(r.path_length_m, length, 1.5);
  EXPECT_NEAR(r.duration_s, length / 0.4, 6.0);

  // Through every waypoint in order, within what the 0.6 m lookahead cuts at a corner.
  const std::vector<Pose2> truth = TruthPoses(dir / "log");
  ASSERT_EQ(static_cast<long>(truth.size()), r.truth_records);
  size_t from = 0;
  for (size_t k = 0; k < w.path.size(); ++k) {
    size_t nearest = from;
    for (size_t i = from; i < truth.size(); ++i) {
      if ((truth[i].translation() - w.path[k]).norm() <
          (truth[nearest].translation() - w.path[k]).norm()) {
        nearest = i;
      }
      // The first approach counts, not a later pass (the start is passed at the end again).
      if ((truth[i].translation() - w.path[k]).norm() > 2.0 &&
          (truth[nearest].translation() - w.path[k]).norm() < 0.3) {
        break;
      }
    }
    EXPECT_LT((truth[nearest].translation() - w.path[k]).norm(), 0.3) << "waypoint " << k;
    EXPECT_GT(nearest, from) << "waypoint " << k;
    from = nearest;
  }
  // It ends at the last waypoint, the start, heading about as it started (east).
  EXPECT_LT((truth.back().translation() - w.start.translation()).norm(), 0.11);
  EXPECT_LT(std::fabs(NormalizeAngle(truth.back().theta - w.start.theta)), 0.2);
}

TEST(SimulateTest, AnOutAndBackPathGoesOutFirst) {
  // A loop through one waypoint: out 3 m along the corridor and back to the start.
  TempDir dir;
  World w = ShortCorridor();
  w.path = {{3.0, 0.0}, {0.0, 0.0}};
  const SimulationResult r = SimulateLog(w, SensorConfig{}, SimulatorOptions{}, dir / "log", false);
  const std::vector<Pose2> truth = TruthPoses(dir / "log");
  double farthest = 0.0;
  for (const Pose2& p : truth) farthest = std::max(farthest, p.x);
  EXPECT_GT(farthest, 2.3);  // turned round within the lookahead (0.6 m) of the far end
  EXPECT_NEAR(r.path_length_m, 2.0 * farthest, 0.1);
  EXPECT_LT(truth.back().translation().norm(), 0.11);
}

TEST(SimulateTest, APathThatYieldsNoMotionIsRefusedNamingTheWorldFile) {
  TempDir dir;
  const std::string file = SourcePath("data/worlds/office_loop.yaml");
  World w = LoadWorld(file);
  const std::string expected[] = {
      "every waypoint is within goal_tolerance_m (0.1 m) of robot.start (2, 0)",
      "its farthest waypoint is 0.41 m away, within what the follower cuts (lookahead_m 0.6 m)"};
  const std::vector<std::vector<Eigen::Vector2d>> paths = {
      {{2.0, 0.0}, {2.05, 0.0}, {2.0, 0.0}},    // every waypoint at the start
      {{2.3, 0.2}, {2.4, -0.1}, {2.05, 0.0}}};  // a loop smaller than the lookahead
  for (size_t c = 0; c < paths.size(); ++c) {
    w.path = paths[c];
    try {
      SimulateLog(w, SensorConfig{}, SimulatorOptions{}, dir / "log", false);
      ADD_FAILURE() << "path " << c << " was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(what.find(file + ": robot.path yields no motion: "), 0u) << what;
      EXPECT_NE(what.find(expected[c]), std::string::npos) << what;
    }
    EXPECT_TRUE(fs::is_empty(dir.path()));  // no log directory, not even a staging one
  }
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
