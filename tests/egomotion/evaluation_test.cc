#include "omninav/egomotion/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "helpers/test_helpers.h"
#include "omninav/io/log_reader.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"

namespace omninav::egomotion {
namespace {

using omninav::testing::ReadText;
using omninav::testing::SourcePath;
using omninav::testing::TempDir;

constexpr double kDeg = M_PI / 180.0;

TEST(EvaluationTest, SummaryPrintsAteAndRpeWithTheBaselinesOnlyWhenTheyRan) {
  EvaluationSummary s;
  s.estimate_figures.ate = AbsoluteTrajectoryError{0.123, Pose2(), 10};
  s.estimate_figures.rpe_1m = RelativePoseError{1.0, 0.021, 0.41 * kDeg, 9};
  s.icp_odometry_figures.ate = AbsoluteTrajectoryError{1.2, Pose2(), 10};
  s.icp_odometry_figures.rpe_1m = RelativePoseError{1.0, 0.03, 0.5 * kDeg, 9};
  s.odometry_figures.ate = AbsoluteTrajectoryError{3.4, Pose2(), 10};
  s.odometry_figures.rpe_1m = RelativePoseError{1.0, 0.05, 1.2 * kDeg, 9};
  s.baselines = true;
  const std::string with = FormatSummary(s);
  EXPECT_NE(with.find("\nATE: 0.123 m (PCL ICP from odometry 1.200 m, odometry alone 3.400 m; 10 "
                      "poses)\n"),
            std::string::npos)
      << with;
  EXPECT_NE(with.find("\nRPE over 1 m: 0.021 m, 0.41 deg (PCL ICP from odometry 0.030 m, 0.50 "
                      "deg; odometry alone 0.050 m, 1.20 deg; 9 pose pairs)\n"),
            std::string::npos)
      << with;
  EXPECT_NE(with.find("\nRPE over 10 m: none (the reference path is shorter)\n"), std::string::npos)
      << with;

  s.baselines = false;  // --no-baselines: the estimate's figures alone
  const std::string without = FormatSummary(s);
  EXPECT_NE(without.find("\nATE: 0.123 m (10 poses)\n"), std::string::npos) << without;
  EXPECT_NE(without.find("\nRPE over 1 m: 0.021 m, 0.41 deg (9 pose pairs)\n"), std::string::npos)
      << without;
  EXPECT_EQ(without.find("PCL ICP from odometry 1.200"), std::string::npos) << without;

  // Without a reference there are no trajectory figures to print.
  EXPECT_EQ(FormatSummary(EvaluationSummary{}).find("ATE"), std::string::npos);
}

// The first metres of the lab, LRF only: ego-motion and the baselines on a short real log.
TEST(EvaluationTest, EvaluateLogMeasuresTheEstimateAndTheBaselinesAgainstTheReference) {
  TempDir dir;
  sim::World lab = sim::LoadWorld(SourcePath("data/worlds/lab.yaml"));
  lab.look_around_rad = 0.0;
  lab.path.resize(4);  // to (5.8, 0): about 6 m
  SensorConfig lrf_only;
  lrf_only.has_stereo = false;
  const sim::SimulationResult sim =
      sim::SimulateLog(lab, lrf_only, SimulatorOptions{}, dir / "log", false);
  ASSERT_GT(sim.path_length_m, 5.5);

  std::filesystem::create_directories(dir / "ego");
  io::LogReader reader(dir / "log");
  const EvaluationSummary s = EvaluateLog(reader, EstimatorOptions{}, dir / "ego");
  ASSERT_TRUE(s.baselines);
  // One pose per scan; RPE over 1 m from every scan more than 1 m before the end.
  ASSERT_TRUE(s.estimate_figures.ate);
  EXPECT_EQ(s.estimate_figures.ate->count, sim.laser_records);
  ASSERT_TRUE(s.estimate_figures.rpe_1m);
  EXPECT_GT(s.estimate_figures.rpe_1m->count, sim.laser_records * 3 / 4);
  EXPECT_FALSE(s.estimate_figures.rpe_10m);  // a 6 m path
  // The scans pin the motion down in the lab: centimetres over the whole path.
  EXPECT_LT(s.estimate_figures.ate->rmse_m, 0.03);
  EXPECT_LT(s.estimate_figures.rpe_1m->mean_translation_m, 0.02);
  EXPECT_LT(s.estimate_figures.rpe_1m->mean_rotation_rad, 0.5 * kDeg);
  // PCL ICP from odometry, accumulated over the same scans, is measured on the same poses.
  ASSERT_TRUE(s.icp_odometry_figures.ate);
  EXPECT_EQ(s.icp_odometry_figures.ate->count, sim.laser_records);
  EXPECT_LT(s.icp_odometry_figures.ate->rmse_m, 0.3);
  // Odometry alone drifts: dead reckoning is off by decimetres after 6 m (1% scale error,
  // 0.004 rad per metre and random walks), its RPE at least the estimate's.
  ASSERT_TRUE(s.odometry_figures.rpe_1m);
  EXPECT_GT(s.odometry_figures.rpe_1m->mean_rotation_rad,
            s.estimate_figures.rpe_1m->mean_rotation_rad);
  // summary.txt holds the lines that FormatSummary prints.
  EXPECT_EQ(ReadText(dir / "ego/summary.txt"), FormatSummary(s));
  EXPECT_NE(ReadText(dir / "ego/summary.txt").find("\nATE: "), std::string::npos);

  // Without the baselines no ICP trajectory is accumulated.
  std::filesystem::create_directories(dir / "ego2");
  io::LogReader again(dir / "log");
  const EvaluationSummary alone = EvaluateLog(again, EstimatorOptions{}, dir / "ego2", {}, false);
  EXPECT_FALSE(alone.icp_odometry_figures.ate);
  EXPECT_NEAR(alone.estimate_figures.ate->rmse_m, s.estimate_figures.ate->rmse_m, 1e-12);
}

// A room's walls, densely sampled, seen from a few poses: each scan the points within 8 m of
// its LRF, in the LRF's frame.
std::vector<Points2> RoomScans(const std::vector<Pose2>& world_T_lrf) {
  Points2 walls;
  for (double u = 0.0; u <= 6.0; u += 0.02) {
    walls.emplace_back(u, 0.0);
    walls.emplace_back(u, 4.0);
    walls.emplace_back(0.0, u * 4.0 / 6.0);
    walls.emplace_back(6.0, u * 4.0 / 6.0);
    walls.emplace_back(2.0 + u / 6.0, 2.5);  // a cupboard's front
  }
  std::vector<Points2> scans;
  for (const Pose2& p : world_T_lrf) {
    const Pose2 inv = p.inverse();
    Points2 s;
    for (const auto& w : walls) s.push_back(inv.rotation() * w + inv.translation());
    scans.push_back(std::move(s));
  }
  return scans;
}

// The true poses put the scans together; poses with one of them 15 cm and 3 degrees off miss
// the truth on the two pairs it is in, and there the truth aligns the scans tighter - and the
// other way round when the roles are swapped.
TEST(EvaluationTest, PairAlignmentTellsWhichTrajectoryPutsTheScansTogether) {
  const std::vector<Pose2> truth = {Pose2(1.0, 1.0, 0.0), Pose2(1.5, 1.1, 0.1),
                                    Pose2(2.0, 1.2, 0.2), Pose2(2.5, 1.2, 0.3)};
  std::vector<Pose2> off = truth;
  off[2] = off[2] * Pose2(0.15, 0.0, 3.0 * kDeg);
  const std::vector<Points2> room = RoomScans(truth);
  std::vector<const Points2*> scans;
  for (const Points2& s : room) scans.push_back(&s);
  const PairAlignment a = ComparePairAlignment(scans, off, truth);
  EXPECT_EQ(a.pairs, 3);
  EXPECT_EQ(a.misses, 2);
  EXPECT_EQ(a.misses_estimate_tighter, 0);
  EXPECT_LT(a.median_reference_m, 0.005);
  const PairAlignment b = ComparePairAlignment(scans, truth, off);
  EXPECT_EQ(b.misses, 2);
  EXPECT_EQ(b.misses_estimate_tighter, 2);
  EXPECT_LT(b.median_estimate_m, 0.005);
}

// Over 1 m windows (poses 0.25 m apart: each with the fourth after it): a pose 3 degrees off
// turns the two windows it ends or starts by 3 degrees, and there the truth aligns the scans
// tighter - the other way round when the roles are swapped.
TEST(EvaluationTest, WindowAlignmentTellsWhichTrajectoryPutsScansAMetreApartTogether) {
  std::vector<Pose2> truth;
  for (int k = 0; k < 12; ++k) truth.emplace_back(0.5 + 0.25 * k, 1.0 + 0.05 * k, 0.02 * k);
  std::vector<Pose2> off = truth;
  off[6] = off[6] * Pose2(0.0, 0.0, 3.0 * kDeg);
  const std::vector<Points2> room = RoomScans(truth);
  std::vector<const Points2*> scans;
  for (const Points2& s : room) scans.push_back(&s);
  const PairAlignment a = CompareWindowAlignment(scans, off, truth, 1.0, 0.5 * kDeg);
  EXPECT_EQ(a.pairs, 8);
  EXPECT_EQ(a.misses, 2);
  EXPECT_EQ(a.misses_estimate_tighter, 0);
  const PairAlignment b = CompareWindowAlignment(scans, truth, off, 1.0, 0.5 * kDeg);
  EXPECT_EQ(b.misses, 2);
  EXPECT_EQ(b.misses_estimate_tighter, 2);
  EXPECT_LT(b.median_estimate_m, 0.005);
}

}  // namespace
}  // namespace omninav::egomotion
