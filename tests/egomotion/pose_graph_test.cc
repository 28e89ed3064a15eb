#include "omninav/egomotion/pose_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "helpers/test_helpers.h"
#include "omninav/egomotion/estimator.h"
#include "omninav/egomotion/log_tracker.h"
#include "omninav/io/log_reader.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"

namespace omninav::egomotion {
namespace {

using omninav::testing::SourcePath;
using omninav::testing::TempDir;

// The bundled office loop (rooms along a corridor ring, back to the start), tracked from
// its scans alone.
class OfficeLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const sim::World loop = sim::LoadWorld(SourcePath("data/worlds/office_loop.yaml"));
    SimulatorOptions noisy;
    noisy.seed = 2;
    sim::SimulateLog(loop, SensorConfig{}, noisy, *dir_ / "noisy", false);
    SimulatorOptions exact;
    exact.noise = false;
    sim::SimulateLog(loop, SensorConfig{}, exact, *dir_ / "exact", false);
  }
  static void TearDownTestSuite() { delete dir_; }

  static LogTrackResult Track(const std::string& log, bool local_map) {
    io::ReadOptions read;
    read.load_images = false;
    io::LogReader reader(log, read);
    LogTrackOptions options;
    options.estimator.local_map.enabled = local_map;
    return TrackLog(reader, options);
  }
  // The largest position error over the trajectory, and the error at its end.
  static std::pair<double, double> Errors(const Trajectory& poses, const Trajectory& truth) {
    double worst = 0.0, end = 0.0;
    for (const StampedPose& p : poses.poses()) {
      const auto t = truth.At(p.time_s);
      if (!t) continue;
      end = (t->translation() - p.pose.translation()).norm();
      worst = std::max(worst, end);
    }
    return {worst, end};
  }
  // The noisy log's scans that have a true pose, and their LRF's true poses.
  struct TrueScans {
    LrfConfig lrf;
    std::vector<LaserRecord> scans;
    std::vector<Pose2> world_T_lrf;
  };
  static TrueScans ReadTrueScans() {
    io::ReadOptions read;
    read.load_images = false;
    io::LogReader reader(*dir_ / "noisy", read);
    TrueScans s{reader.sensors().lrf, {}, {}};
    Trajectory truth;
    std::vector<LaserRecord> scans;
    while (auto record = reader.Next()) {
      if (const auto* t = std::get_if<TruthRecord>(&*record)) {
        truth.Add(t->time_s, t->world_T_robot);
      }
      if (auto* scan = std::get_if<LaserRecord>(&*record)) scans.push_back(std::move(*scan));
    }
    for (LaserRecord& scan : scans) {
      const auto t = truth.At(scan.time_s);
      if (!t) continue;
      s.world_T_lrf.push_back(*t * s.lrf.mount.planar());
      s.scans.push_back(std::move(scan));
    }
    return s;
  }
  // The largest position error (m) and heading error (deg) of the graph's poses.
  static std::pair<double, double> WorstError(const std::vector<Pose2>& reference,
                                              const PoseGraph& graph) {
    double worst_m = 0.0, worst_rad = 0.0;
    for (size_t i = 0; i < reference.size(); ++i) {
      const Pose2 error = Between(reference[i], graph.poses()[i]);
      worst_m = std::max(worst_m, error.translation().norm());
      worst_rad = std::max(worst_rad, std::fabs(error.theta));
    }
    return {worst_m, worst_rad * 180.0 / M_PI};
  }
  static TempDir* dir_;
};
TempDir* OfficeLoopTest::dir_ = nullptr;

TEST_F(OfficeLoopTest, TheLoopIsClosedAndTheEndErrorFallsBelowFiveCentimetres) {
  // Scan to scan online (no local map), so that the loop has drift to close.
  const LogTrackResult r = Track(*dir_ / "noisy", false);
  const auto [online_worst, online_end] = Errors(r.online, r.truth);
  const auto [worst, end] = Errors(r.optimised, r.truth);
  std::printf(
      "closures %ld found, %ld accepted; end error %.3f m online, %.3f m optimised "
      "(worst %.3f / %.3f m)\n",
      r.graph.closures_found, r.graph.closures_accepted, online_end, end, online_worst, worst);
  EXPECT_GT(r.graph.closures_accepted, 5);
  EXPECT_TRUE(r.graph.converged);
  EXPECT_LT(end, 0.05);
  EXPECT_GT(online_end, 2.0 * end);  // the closure did it, not the online estimate
  EXPECT_LT(r.graph.cost_after, r.graph.cost_before);
}

TEST_F(OfficeLoopTest, ANoiseFreeLogOptimisesToTheTruthWithinOneCentimetre) {
  const LogTrackResult r = Track(*dir_ / "exact", true);
  const auto [worst, end] = Errors(r.optimised, r.truth);
  std::printf("noise-free: worst position error %.4f m, at the end %.4f m; closures %ld accepted\n",
              worst, end, r.graph.closures_accepted);
  EXPECT_LT(worst, 0.01);
}

// The office loop's scans at their true poses, except that one link (a robot spinning
// among people, say) turned the chain after it by 60 degrees, the fifth of 11 links that
// matched poorly: the doubt episode's global closures find the turn, agree on it, the turn is
// placed at the right link (not spread over the doubtful ones, not at a later one), and the
// optimised poses fall back on the truth.
TEST_F(OfficeLoopTest, AWrongTurnAtADoubtfulLinkIsUndoneByGlobalClosures) {
  const TrueScans s = ReadTrueScans();
  const EstimatorOptions estimator;
  auto run = [&](double doubt_score) {
    PoseGraphOptions o;
    o.doubt_score = doubt_score;
    o.global_min_agreeing = 8;  // the episode stays open past the turn
    PoseGraph graph(o, estimator.correlative, estimator.point_to_line);
    std::optional<Pose2> turn;  // about the doubtful link's scan
    for (size_t i = 0; i < s.scans.size(); ++i) {
      const Pose2& reference = s.world_T_lrf[i];
      const bool doubtful = i + 1 >= 300 && i + 1 <= 310;
      if (i + 1 == 304) {
        turn = reference * Pose2(0.0, 0.0, 60.0 * M_PI / 180.0) * reference.inverse();
      }
      const Pose2 online = turn ? *turn * reference : reference;
      graph.AddScan(ComputeFeatures(s.scans[i], s.lrf, estimator), online, doubtful ? 0.2 : 0.8);
    }
    graph.Optimise();
    const auto [worst_m, worst_deg] = WorstError(s.world_T_lrf, graph);
    return std::make_tuple(worst_m, worst_deg, graph.summary());
  };
  const auto [worst_m, worst_deg, summary] = run(PoseGraphOptions{}.doubt_score);
  const auto [unresolved_m, unresolved_deg, plain] = run(0.0);  // no link is doubtful
  std::printf(
      "worst error %.3f m, %.2f deg (%ld episodes, %ld resolved, %ld closures inconsistent); "
      "%.3f m, %.1f deg without\n",
      worst_m, worst_deg, summary.doubt_episodes, summary.episodes_resolved,
      summary.closures_inconsistent, unresolved_m, unresolved_deg);
  EXPECT_EQ(summary.episodes_resolved, summary.doubt_episodes);
  EXPECT_LT(worst_m, 0.10);
  EXPECT_LT(worst_deg, 2.0);
  EXPECT_GT(unresolved_m, 3.0);
}

// The office loop's scans, with an online heading that drifts by 0.01 degrees a scan (12.6
// degrees round the loop), in submaps of 200 scans (7.5 m; fhw's 40 scans span 33 m). A
// closure matched in a submap's far end is a fit to the points of the scans that saw what it
// matched; tied to the submap's first scan alone, it carries the drift between the two (up
// to 2 degrees) into the graph: 0.294 m / 2.30 deg worst (0.172 m / 1.29 deg tied to them).
TEST_F(OfficeLoopTest, AClosureIsTiedToTheScansThatSawWhatItMatched) {
  const TrueScans s = ReadTrueScans();
  const EstimatorOptions estimator;
  PoseGraphOptions o;
  o.submap_scans = 200;
  PoseGraph graph(o, estimator.correlative, estimator.point_to_line);
  Pose2 online = s.world_T_lrf.front();
  double online_m = 0.0;
  for (size_t i = 0; i < s.scans.size(); ++i) {
    if (i > 0) {
      online = online * Between(s.world_T_lrf[i - 1], s.world_T_lrf[i]) *
               Pose2(0.0, 0.0, 0.01 * M_PI / 180.0);
    }
    online_m = std::max(online_m, (online.translation() - s.world_T_lrf[i].translation()).norm());
    graph.AddScan(ComputeFeatures(s.scans[i], s.lrf, estimator), online);
  }
  graph.Optimise();
  const auto [worst_m, worst_deg] = WorstError(s.world_T_lrf, graph);
  std::printf(
      "drifting online heading (worst %.2f m off): optimised worst %.3f m, %.2f deg; closures "
      "%ld accepted, %ld rejected\n",
      online_m, worst_m, worst_deg, graph.summary().closures_accepted,
      graph.summary().closures_rejected);
  EXPECT_GT(graph.summary().closures_accepted, 10);
  EXPECT_LT(worst_m, 0.23);
  EXPECT_LT(worst_deg, 1.8);
}

// A room of 14 m by 7-10 m with six boxes, as points 5 cm apart, and what a 180-degree LRF
// sees of them from a pose (no occlusion: enough for a likelihood field).
class TurnRoom {
 public:
  TurnRoom() {
    Edge({-7, -5}, {7, -5});
    Edge({7, -5}, {7, 5});
    Edge({7, 5}, {-7, 2});  // slanted: the room looks different from either end
    Edge({-7, 2}, {-7, -5});
    for (const Eigen::Vector2d& c :
         {Eigen::Vector2d(3.0, 2.0), Eigen::Vector2d(4.5, -3.0), Eigen::Vector2d(-2.0, 2.5),
          Eigen::Vector2d(-5.0, -1.5), Eigen::Vector2d(1.0, -4.0), Eigen::Vector2d(-4.0, 1.0)}) {
      const Eigen::Vector2d a = c + Eigen::Vector2d(-0.3, -0.2), b = c + Eigen::Vector2d(0.3, 0.2);
      Edge(a, {b.x(), a.y()});
      Edge({b.x(), a.y()}, b);
      Edge(b, {a.x(), b.y()});
      Edge({a.x(), b.y()}, a);
    }
  }
  Points2 Scan(const Pose2& world_T_lrf) const {
    Points2 scan;
    const Pose2 lrf_T_world = world_T_lrf.inverse();
    for (const auto& w : points_) {
      const Eigen::Vector2d p = lrf_T_world.rotation() * w + lrf_T_world.translation();
      if (p.x() > 0.0 && p.norm() < 8.0) scan.push_back(p);
    }
    std::sort(scan.begin(), scan.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x());  // in beam order
    });
    return scan;
  }

 private:
  void Edge(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int n = static_cast<int>((b - a).norm() / 0.05);
    for (int i = 0; i < n; ++i) points_.push_back(a + (b - a) * (static_cast<double>(i) / n));
  }
  Points2 points_;
};

// A robot drives east to (1, 0), turns on the spot to face west in steps of 20 degrees (scans
// 0-9), then drives west (scans 10-19). The chain missed 60 degrees of the turn at scan 6.
// Facing west, the scans see what the points before the doubt (seen driving east) do not:
// only the corrected scans from the split on locate them.
TEST(LocateTurnTest, TheTurnIsWhereTheScansFacingTheUnseenSideMatchTheCorrectedOnes) {
  const TurnRoom room;
  Points2 before;
  for (int j = 0; j < 10; ++j) {
    const Pose2 pose(-1.0 + 0.2 * j, 0.0, 0.0);
    for (const auto& p : room.Scan(pose))
      before.push_back(pose.rotation() * p + pose.translation());
  }
  const Pose2 at(1.0, 0.0, 0.0);
  const Pose2 missed = at * Pose2(0.0, 0.0, -M_PI / 3.0) * at.inverse();  // about (1, 0)
  std::vector<Points2> scans;
  std::vector<Pose2> online, corrected;
  for (int i = 0; i < 20; ++i) {
    const Pose2 truth =
        i < 10 ? Pose2(1.0, 0.0, i * 20.0 * M_PI / 180.0) : Pose2(1.0 - 0.3 * (i - 9), 0.0, M_PI);
    scans.push_back(room.Scan(truth));
    online.push_back(i < 6 ? truth : missed * truth);
    corrected.push_back(missed.inverse() * online.back());
  }
  CorrelativeOptions grid;
  grid.max_range_m = 1e6;
  const PoseGraphOptions o;
  auto locate = [&](const std::vector<Points2>& s) {
    std::vector<const Points2*> p;
    for (const auto& scan : s) p.push_back(&scan);
    return LocateTurn(before, p, online, corrected, 10, grid, o.closure_min_score,
                      o.closure_window_m, o.closure_window_rad);
  };
  const TurnSpan span = locate(scans);
  EXPECT_EQ(span.last_before, 5);
  EXPECT_EQ(span.first_after, 6);
  // A scan that matches nothing (people all round) decides nothing.
  scans[5].clear();
  const TurnSpan blind = locate(scans);
  EXPECT_EQ(blind.last_before, 4);
  EXPECT_EQ(blind.first_after, 6);
}

// The turn a doubt episode's correction undoes is shared by the span's doubtful links, or by
// all of its links when the scans flagged none.
TEST(LocateTurnTest, TheMissedTurnIsSharedByTheSpansDoubtfulLinks) {
  const std::vector<bool> doubtful = {false, true, true, false, true, false, false};
  EXPECT_EQ(TurnLinks(doubtful, TurnSpan{0, 4}), (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(TurnLinks(doubtful, TurnSpan{2, 3}), (std::vector<int>{3}));
  EXPECT_EQ(TurnLinks(doubtful, TurnSpan{4, 6}), (std::vector<int>{5, 6}));
  EXPECT_EQ(TurnLinks(doubtful, TurnSpan{-1, 1}), (std::vector<int>{1}));
}

// The room driven east (45 scans), a turn on the spot to face west (9 scans, their links
// doubtful), west (30 scans), a turn back east and east past the start (the far search finds
// the closures that resolve the doubt episode). At scan 50 the chain missed 60 degrees of the
// turn, and the wrong match also moved the robot 0.3 m (scans 51 and 52 see nothing but
// people). The turn is undone, and the wrong step, whose direction is as unknown as the turn,
// does not pull the scans round it off.
TEST(PoseGraphTest, AMissedTurnOnTheSpotIsUndoneAndItsWrongStepMovesNothing) {
  const TurnRoom room;
  const double deg = M_PI / 180.0;
  std::vector<Pose2> truth;
  for (int j = 0; j < 45; ++j) truth.emplace_back(-1.0 + 0.05 * j, 0.0, 0.0);
  for (int j = 1; j <= 9; ++j) truth.emplace_back(1.2, 0.0, j * 20.0 * deg);
  for (int j = 1; j <= 30; ++j) truth.emplace_back(1.2 - 0.1 * j, 0.0, M_PI);
  for (int j = 1; j <= 9; ++j) truth.emplace_back(-1.8, 0.0, M_PI - j * 20.0 * deg);
  for (int j = 1; j <= 60; ++j) truth.emplace_back(-1.8 + 0.1 * j, 0.0, 0.0);
  const size_t turn = 50;
  const Pose2 missed = truth[turn - 1] * Pose2(0.3, 0.0, -60.0 * deg) * truth[turn - 1].inverse();
  const EstimatorOptions estimator;
  PoseGraphOptions o;
  o.global_min_agreeing = 8;  // the episode stays open past the turn
  PoseGraph graph(o, estimator.correlative, estimator.point_to_line);
  for (size_t i = 0; i < truth.size(); ++i) {
    ScanFeatures f;
    if (i != turn + 1 && i != turn + 2) f.points = room.Scan(truth[i]);
    f.sparse = ThinPoints(f.points, estimator.correlative);
    const bool doubtful = i >= 45 && i <= 53;
    graph.AddScan(f, i >= turn ? missed * truth[i] : truth[i], doubtful ? 0.2 : 0.8);
  }
  graph.Optimise();
  double worst_m = 0.0, worst_deg = 0.0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const Pose2 e = Between(truth[i], graph.poses()[i]);
    worst_m = std::max(worst_m, e.translation().norm());
    worst_deg = std::max(worst_deg, std::fabs(e.theta) / deg);
  }
  std::printf("worst error %.3f m, %.2f deg (%ld episodes, %ld resolved)\n", worst_m, worst_deg,
              graph.summary().doubt_episodes, graph.summary().episodes_resolved);
  EXPECT_EQ(graph.summary().episodes_resolved, 1);
  EXPECT_LT(worst_m, 0.05);
  EXPECT_LT(worst_deg, 2.0);
}

// A long corridor ring of featureless walls: nodes 0..99 along x (0.2 m apart) and a
// closure offered between node 0's submap and node 60 that puts it 2 m off along the
// corridor, beside a right one between the same submap and node 50.
TEST(PoseGraphTest, AWrongClosureInAFeaturelessCorridorIsRejected) {
  PoseGraphOptions o;
  o.submap_scans = 10;
  PoseGraph graph(o, CorrelativeOptions{}, PointToLineOptions{});
  const ScanFeatures empty;  // no returns: the graph finds no closure of its own
  for (int i = 0; i < 100; ++i) graph.AddScan(empty, Pose2(0.2 * i, 0.0, 0.0));
  LoopClosure right;
  right.submap = 0;
  right.scan = 50;
  right.anchor_T_scan = Pose2(10.0, 0.0, 0.0);
  graph.AddClosure(right);
  LoopClosure wrong = right;
  wrong.scan = 60;
  wrong.anchor_T_scan = Pose2(10.0, 0.0, 0.0);  // truly 12 m: the corridor looks the same
  graph.AddClosure(wrong);
  graph.Optimise();
  ASSERT_EQ(graph.closures().size(), 2u);
  EXPECT_TRUE(graph.closures()[0].accepted);
  EXPECT_FALSE(graph.closures()[1].accepted) << "chi2 " << graph.closures()[1].chi2;
  EXPECT_EQ(graph.summary().closures_rejected, 1);
  EXPECT_NEAR(graph.poses()[60].x, 12.0, 0.01);  // the chain stands
}

// A graph Ceres cannot solve (a closure that is not a number): no usable solution, and the
// online poses stand (`omninav build` then stops with exit 2).
TEST(PoseGraphTest, AnUnsolvableGraphSaysSoAndKeepsTheOnlinePoses) {
  PoseGraph graph(PoseGraphOptions{}, CorrelativeOptions{}, PointToLineOptions{});
  const ScanFeatures empty;
  for (int i = 0; i < 50; ++i) graph.AddScan(empty, Pose2(0.1 * i, 0.0, 0.0));
  LoopClosure broken;
  broken.submap = 0;
  broken.scan = 45;
  broken.anchor_T_scan = Pose2(std::nan(""), 0.0, 0.0);
  graph.AddClosure(broken);
  graph.Optimise();
  EXPECT_FALSE(graph.summary().usable);
  EXPECT_FALSE(graph.summary().converged);
  EXPECT_FALSE(graph.summary().solver_report.empty());
  EXPECT_DOUBLE_EQ(graph.poses()[45].x, 4.5);
}

}  // namespace
}  // namespace omninav::egomotion
