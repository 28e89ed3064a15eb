#include "omninav/egomotion/tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "helpers/test_helpers.h"
#include "omninav/io/log_reader.h"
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
};

// The tracker (scans alone, no odometry) over a simulated log, against its truth.
Drift TrackLog(const std::string& log, bool local_map) {
  io::ReadOptions read;
  read.load_images = false;
  io::LogReader reader(log, read);
  EstimatorOptions options;
  options.local_map.enabled = local_map;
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
  }
  return d;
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

TEST_F(BackAndForthTest, TheLocalMapKeepsTheHeadingErrorBounded) {
  const Drift with_map = TrackLog(*dir_ / "log", true);
  const Drift scan_to_scan = TrackLog(*dir_ / "log", false);
  std::printf(
      "max heading error: %.3f deg with the local map (%ld scans matched), %.3f deg "
      "scan to scan; max position error %.3f m / %.3f m\n",
      with_map.max_heading_error_deg, with_map.map_matched, scan_to_scan.max_heading_error_deg,
      with_map.max_position_error_m, scan_to_scan.max_position_error_m);
  EXPECT_LT(with_map.max_heading_error_deg, 0.5);
  EXPECT_LT(with_map.max_position_error_m, 0.05);
  EXPECT_GT(with_map.map_matched, 300);
  // Scan to scan, the same log's error grows past what the map allows.
  EXPECT_GT(scan_to_scan.max_heading_error_deg, 2.0 * with_map.max_heading_error_deg);
}

}  // namespace
}  // namespace omninav::egomotion
