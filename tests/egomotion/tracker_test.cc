#include "omninav/egomotion/tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>

#include "helpers/test_helpers.h"
#include "omninav/io/log_reader.h"
#include "omninav/nav/navigate.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"

namespace omninav::egomotion {
namespace {

using omninav::testing::SourcePath;
using omninav::testing::TempDir;

struct Drift {
  double max_heading_error_deg = 0.0;  // over the whole run, against the truth
  double max_position_error_m = 0.0;
  long map_matched = 0;
  double max_sigma_m = 0.0;  // the covariance's largest position sigma over the run
  double end_sigma_m = 0.0;  // ... at the end
  double end_heading_sigma_deg = 0.0;
};

// The tracker (scans alone, no odometry) over a simulated log, against its truth.
Drift TrackLog(const std::string& log, const EstimatorOptions& options) {
  io::ReadOptions read;
  read.load_images = false;
  io::LogReader reader(log, read);
  std::optional<EgoMotionTracker> tracker;
  Pose2 truth;
  Drift d;
  while (auto r = reader.Next()) {
    if (const auto* t = std::get_if<TruthRecord>(&*r)) truth = t->world_T_robot;
    const auto* scan = std::get_if<LaserRecord>(&*r);
    if (!scan) continue;
    if (!tracker) tracker.emplace(reader.sensors().lrf, options, truth);
    const auto e = tracker->AddScan(*scan);
    d.map_matched += e && e->map_matched;
    const Pose2 error = Between(truth, tracker->world_T_robot());
    d.max_heading_error_deg =
        std::max(d.max_heading_error_deg, std::fabs(error.theta) * 180 / M_PI);
    d.max_position_error_m = std::max(d.max_position_error_m, error.translation().norm());
    const Eigen::Matrix3d P = tracker->covariance();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(P.topLeftCorner<2, 2>());
    d.end_sigma_m = std::sqrt(std::max(0.0, es.eigenvalues()(1)));
    d.max_sigma_m = std::max(d.max_sigma_m, d.end_sigma_m);
    d.end_heading_sigma_deg = std::sqrt(std::max(0.0, P(2, 2))) * 180 / M_PI;
  }
  return d;
}

// A bundled world's log (LRF, odometry, truth; no stereo) at `seed`, in `dir`/log.
std::string SimulatedLog(const TempDir& dir, const std::string& world, uint64_t seed) {
  SimulatorOptions sim;
  sim.seed = seed;
  sim::SimulateLog(sim::LoadWorld(SourcePath("data/worlds/" + world + ".yaml")), SensorConfig{},
                   sim, dir / "log", false);
  return dir / "log";
}

Drift TrackLog(const std::string& log, bool local_map) {
  EstimatorOptions options;
  options.local_map.enabled = local_map;
  return TrackLog(log, options);
}

// The lab's room, driven back and forth four times between its door and its far wall
// after a look round: the robot stays in an area it has seen.
class BackAndForthTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    sim::World lab = sim::LoadWorld(SourcePath("data/worlds/lab.yaml"));
    lab.path.clear();
    for (int i = 0; i < 4; ++i) {
      lab.path.emplace_back(4.0, -0.3);
      lab.path.emplace_back(0.5, -0.6);
    }
    SimulatorOptions sim;
    sim.seed = 5;
    sim::SimulateLog(lab, SensorConfig{}, sim, *dir_ / "log", false);
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
};
TempDir* BackAndForthTest::dir_ = nullptr;

// The pose's covariance (for the speed law) is what the local map lets it be too: bounded
// while the robot goes back and forth where it has been, growing step by step without the map.
TEST_F(BackAndForthTest, TheLocalMapKeepsTheHeadingErrorAndTheCovarianceBounded) {
  const Drift with_map = TrackLog(*dir_ / "log", true);
  const Drift scan_to_scan = TrackLog(*dir_ / "log", false);
  std::printf(
      "max heading error: %.3f deg with the local map (%ld scans matched), %.3f deg "
      "scan to scan; max position error %.3f m / %.3f m\n",
      with_map.max_heading_error_deg, with_map.map_matched, scan_to_scan.max_heading_error_deg,
      with_map.max_position_error_m, scan_to_scan.max_position_error_m);
  std::printf(
      "position sigma: at most %.4f m, %.4f m at the end with the local map; %.4f m at the "
      "end scan to scan; heading sigma at the end %.3f / %.3f deg\n",
      with_map.max_sigma_m, with_map.end_sigma_m, scan_to_scan.end_sigma_m,
      with_map.end_heading_sigma_deg, scan_to_scan.end_heading_sigma_deg);
  EXPECT_LT(with_map.max_heading_error_deg, 0.5);
  EXPECT_LT(with_map.max_position_error_m, 0.05);
  EXPECT_GT(with_map.map_matched, 300);
  // Scan to scan, the same log's error grows past what the map allows.
  EXPECT_GT(scan_to_scan.max_heading_error_deg, 2.0 * with_map.max_heading_error_deg);
  EXPECT_GT(with_map.end_sigma_m, 0.0);
  EXPECT_LT(with_map.max_sigma_m, 0.05);
  EXPECT_GT(scan_to_scan.end_sigma_m, 3.0 * with_map.max_sigma_m);
  EXPECT_GT(scan_to_scan.end_heading_sigma_deg, 3.0 * with_map.end_heading_sigma_deg);
}

// match_first_from_features: without odometry the map is matched first from the last
// motion, and a turn that motion did not predict (here 30 degrees, twice the search window)
// puts the scan beyond the map's reach; the features' estimate predicts once more, and the
// map, not the scan-to-scan fallback, gives the pose. Scans of a room with furniture: three
// straight steps of 0.3 m, then a step with the turn.
TEST(TrackerTurnTest, ATurnTheLastMotionDidNotPredictIsMatchedFromTheFeatures) {
  sim::World room;
  using omninav::testing::Box;
  using omninav::testing::Cylinder;
  room.objects = {Box(4.05, 0.0, 0.1, 8.2, 0.0, 2.0), Box(-2.05, 0.0, 0.1, 8.2, 0.0, 2.0),
                  Box(1.0, 4.05, 6.2, 0.1, 0.0, 2.0), Box(1.0, -4.05, 6.2, 0.1, 0.0, 2.0),
                  Box(2.5, 2.0, 0.8, 0.5, 0.0, 1.0),  Box(-0.8, -2.6, 1.0, 0.6, 0.0, 1.0),
                  Cylinder(1.5, -1.0, 0.2, 0.0, 1.0), Cylinder(-1.0, 1.5, 0.03, 0.0, 0.7)};
  const sim::RayCaster caster(room);
  LrfConfig lrf;
  lrf.mount = Mount{0.0, 0.0, 0.35, 0.0};
  const std::vector<Pose2> path = {Pose2(0.0, 0.0, 0.0), Pose2(0.3, 0.0, 0.0), Pose2(0.6, 0.0, 0.0),
                                   Pose2(0.9, 0.0, 0.0), Pose2(1.2, 0.05, 30.0 * M_PI / 180.0)};
  for (const bool retry : {true, false}) {
    SCOPED_TRACE(retry ? "from the features" : "without the retry");
    EstimatorOptions o;
    o.local_map.match_first_from_features = retry;
    sim::LrfSimulator sim(caster, lrf, SimulatorOptions{}, 3);
    EgoMotionTracker tracker(lrf, o, path[0]);
    std::optional<EgoMotionEstimate> e;
    for (size_t i = 0; i < path.size(); ++i) e = tracker.AddScan(sim.Scan(0.1 * i, path[i]));
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->source.rfind("local map from the features", 0) == 0, retry) << e->source;
    const Pose2 error = Between(path.back(), tracker.world_T_robot());
    EXPECT_LT(error.translation().norm(), 0.02);  // the fallback finds the turn too
    EXPECT_LT(std::fabs(error.theta), 0.5 * M_PI / 180.0);
  }
}

// Through the lab's door into its plain corridor the key scans fix the motion along the
// corridor only weakly. There, matched first from the last motion, the match slid back along
// the corridor and the slide became the next prediction (the bundled lab, seed 4, keys as they
// are: 10 m off at the end of 17 m, a 6.6% false-free map): the corridor's points were paired
// with the far faces of its walls that keys had seen from the rooms beside it. With oriented
// targets (each surface paired only from the side it was seen) it no longer slides, even
// without the two guards added against it then (match_first_min_conditioning, and keys
// averaged per cell).
TEST(TrackerCorridorTest, AMatchFromTheLastMotionDoesNotSlideAlongTheCorridor) {
  TempDir dir;
  const std::string log = SimulatedLog(dir, "lab", 4);
  EstimatorOptions unguarded;
  unguarded.local_map.target_cell_m = 0.0;
  unguarded.local_map.match_first_min_conditioning = 0.0;
  const Drift d = TrackLog(log, unguarded);
  std::printf("max position error %.3f m without the guards\n", d.max_position_error_m);
  EXPECT_LT(d.max_position_error_m, 0.1);
}

// degenerate_search_from_features: the corridor's walls fix nothing along it, and with the
// scans alone the correlative search's best there was the score's noise - a quarter of a
// metre forward now and then while the robot moved 1.5 cm a scan (navigate, seed 7, --odom
// none: 5 m ahead of the truth after 3 m). Refined from the features' estimate instead, the
// end wall 29 m away decides. The log: the first 20 s of the closed loop as it drives.
TEST(TrackerCorridorTest, ADegenerateSearchDoesNotRunAheadAlongTheCorridor) {
  TempDir dir;
  const sim::World corridor = sim::LoadWorld(SourcePath("data/worlds/corridor.yaml"));
  nav::NavOptions nav = nav::NavOptionsFrom(Config{});
  nav.goal = *corridor.goal;
  nav.seed = nav.simulator.seed = 7;
  nav.egomotion.odometry = OdometryUse::kNone;
  nav.time_limit_s = 20.0;
  // Driven as it was when the case was found: at half speed (the speed law halved it while
  // ego-motion was degenerate).
  nav.limits.max_speed_mps = 0.3;
  nav.record_dir = dir / "log";
  nav::Navigate(corridor, SensorConfig{}, nav);
  EstimatorOptions without;
  without.degenerate_search_from_features = false;
  const Drift with_rule = TrackLog(dir / "log", EstimatorOptions{});
  const Drift without_rule = TrackLog(dir / "log", without);
  std::printf("max position error %.3f m (the search's result kept: %.3f m)\n",
              with_rule.max_position_error_m, without_rule.max_position_error_m);
  // 0.61 m at most on this log (7.6 m without the rule).
  EXPECT_LT(with_rule.max_position_error_m, 1.0);
  EXPECT_GT(without_rule.max_position_error_m, 2.0) << "the log does not test the rule";
}

// target_cell_m: round the office loop's corners each key scan sees the walls from a pose a
// little off, and the union of their points is a band a few centimetres thick; its nearest
// points jitter the refinement while turning, and the jitter goes into the next keys.
// Averaged per 3 cm cell and normal direction, a wall is one line again (seed 2, scans alone:
// 0.31 deg at worst round the loop, 0.48 deg without).
TEST(TrackerOfficeTest, AveragedKeysKeepThePoseRoundTheLoopsCorners) {
  TempDir dir;
  const std::string log = SimulatedLog(dir, "office_loop", 2);
  EstimatorOptions without;
  without.local_map.target_cell_m = 0.0;
  const Drift averaged = TrackLog(log, EstimatorOptions{});
  const Drift as_they_are = TrackLog(log, without);
  std::printf("max heading error %.3f deg, position %.3f m (keys as they are: %.3f deg, %.3f m)\n",
              averaged.max_heading_error_deg, averaged.max_position_error_m,
              as_they_are.max_heading_error_deg, as_they_are.max_position_error_m);
  EXPECT_LT(averaged.max_position_error_m, 0.05);
  EXPECT_GT(as_they_are.max_heading_error_deg, 1.3 * averaged.max_heading_error_deg)
      << "the log does not test the averaging";
}

// At the start of a turn round the office loop's first corner the scan sees the next
// corridor's inner wall, whose far face the keys had seen through the rooms' doors 10 cm
// behind it; paired with that face, the refinement pulled the heading 0.5 degree in one scan,
// and the keys kept it (seed 2, scans alone: 1.05 deg at worst round the loop, 4 cm off
// along the next corridor). Oriented targets pair a point only with surfaces facing the
// scan's sensor (PointToLineTest.TheTwoFacesOfAThinWallAreNotTakenForOneAnother).
TEST(TrackerOfficeTest, AWallsFarFaceDoesNotPullTheHeadingWhereATurnStarts) {
  TempDir dir;
  const Drift d = TrackLog(SimulatedLog(dir, "office_loop", 2), EstimatorOptions{});
  std::printf("max heading error %.3f deg, position %.3f m\n", d.max_heading_error_deg,
              d.max_position_error_m);
  EXPECT_LT(d.max_heading_error_deg, 0.45);
  EXPECT_LT(d.max_position_error_m, 0.04);
}

}  // namespace
}  // namespace omninav::egomotion
