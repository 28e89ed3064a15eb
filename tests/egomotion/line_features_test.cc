#include "omninav/egomotion/line_features.h"

#include <gtest/gtest.h>

#include <cmath>

#include "helpers/test_helpers.h"
#include "omninav/egomotion/estimator.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"

namespace omninav::egomotion {
namespace {

using omninav::testing::Box;

struct ScanPair {
  std::vector<LineFeature> prev, cur;
  LrfConfig lrf;
};

// Scans from the identity and from `b` (so prev_T_cur = b), noise as asked.
ScanPair Scans(const sim::World& world, const Pose2& b, bool noise) {
  const sim::RayCaster caster(world);
  ScanPair s;
  s.lrf.mount = Mount{0.0, 0.0, 0.35, 0.0};
  SimulatorOptions o;
  o.noise = noise;
  sim::LrfSimulator sim(caster, s.lrf, o, 1);
  s.prev = ExtractLines(sim.Scan(0.0, Pose2()), s.lrf);
  s.cur = ExtractLines(sim.Scan(0.1, b), s.lrf);
  return s;
}

// The end of a room: walls at x = 4, y = 3 and y = -3 meeting in corners (a free wall end
// would add points of its end face).
sim::World Corner() {
  sim::World w;
  w.objects = {Box(4.05, 0.0, 0.1, 6.2, 0.0, 2.0), Box(0.0, 3.05, 8.2, 0.1, 0.0, 2.0),
               Box(0.0, -3.05, 8.2, 0.1, 0.0, 2.0)};
  return w;
}

TEST(LineFeaturesTest, ThreeWallsGiveThreeLinesWithTheirEquations) {
  const ScanPair s = Scans(Corner(), Pose2(), false);
  ASSERT_EQ(s.prev.size(), 3u);
  for (const LineFeature& l : s.prev) {
    EXPECT_LT(l.rms_m, 1e-6);
    // x = 4 (rho 4, phi 0), y = 3 (rho 3, phi pi/2) or y = -3 (rho 3, phi -pi/2).
    if (std::fabs(l.phi) < 0.1) {
      EXPECT_NEAR(l.rho, 4.0, 1e-6);
    } else {
      EXPECT_NEAR(std::fabs(l.phi), M_PI / 2, 1e-6);
      EXPECT_NEAR(l.rho, 3.0, 1e-6);
    }
  }
}

TEST(LineFeaturesTest, LinesAloneRecoverTheMotionInARoomCorner) {
  const Pose2 b(0.12, -0.08, 0.05);
  const ScanPair s = Scans(Corner(), b, false);
  const auto pairs = MatchLines(s.prev, s.cur, Pose2());
  ASSERT_EQ(pairs.size(), 3u);
  const auto est = EstimateCombined({}, {}, std::nullopt, s.prev, s.cur, pairs);
  ASSERT_TRUE(est.has_value());
  EXPECT_FALSE(est->degenerate);
  EXPECT_NEAR(est->prev_T_cur.theta, 0.05, 1e-6);
  EXPECT_NEAR(est->prev_T_cur.x, 0.12, 1e-6);
  EXPECT_NEAR(est->prev_T_cur.y, -0.08, 1e-6);
}

TEST(LineFeaturesTest, ExactTranslationAgreesWithTheGridSearch) {
  const Pose2 b(0.2, 0.1, -0.03);
  const ScanPair s = Scans(Corner(), b, true);  // with range noise: a true least-squares case
  const auto pairs = MatchLines(s.prev, s.cur, Pose2());
  const auto est = EstimateCombined({}, {}, std::nullopt, s.prev, s.cur, pairs);
  ASSERT_TRUE(est.has_value());
  const double best = SumSquares({}, {}, s.prev, s.cur, pairs, est->prev_T_cur);
  // The paper's search over the dX-dY space, 5 mm steps around the solution.
  double grid_best = 1e300;
  Eigen::Vector2d grid_arg(1e9, 1e9);
  for (double dx = -0.1; dx <= 0.1 + 1e-9; dx += 0.005) {
    for (double dy = -0.1; dy <= 0.1 + 1e-9; dy += 0.005) {
      const Pose2 m(est->prev_T_cur.x + dx, est->prev_T_cur.y + dy, est->prev_T_cur.theta);
      const double v = SumSquares({}, {}, s.prev, s.cur, pairs, m);
      if (v < grid_best) {
        grid_best = v;
        grid_arg = {dx, dy};
      }
    }
  }
  EXPECT_GE(grid_best, best - 1e-12);  // nothing on the grid beats the exact solution
  EXPECT_LT(grid_arg.norm(), 0.0051);  // and the grid's best is the step around it
  EXPECT_NEAR(est->prev_T_cur.x, 0.2, 0.01);
  EXPECT_NEAR(est->prev_T_cur.y, 0.1, 0.01);
}

TEST(LineFeaturesTest, ACorridorIsDegenerateAlongItsAxis) {
  sim::World corridor;
  corridor.objects = {Box(5.0, -1.05, 20.0, 0.1, 0.0, 2.0), Box(5.0, 1.05, 20.0, 0.1, 0.0, 2.0)};
  const ScanPair s = Scans(corridor, Pose2(0.3, 0.02, 0.0), false);
  const auto pairs = MatchLines(s.prev, s.cur, Pose2());
  ASSERT_EQ(pairs.size(), 2u);
  const auto est = EstimateCombined({}, {}, std::nullopt, s.prev, s.cur, pairs);
  ASSERT_TRUE(est.has_value());
  EXPECT_TRUE(est->degenerate);
  EXPECT_NEAR(std::fabs(est->free_direction.x()), 1.0, 1e-6);  // along x, the corridor
  EXPECT_NEAR(est->prev_T_cur.y, 0.02, 1e-6);                  // across it the motion is known
  EXPECT_NEAR(est->prev_T_cur.x, 0.0, 1e-9);  // along it: left for odometry to fill in
}

// Features of two noisy scans (1 cm range noise) from the identity and from `b`.
std::pair<ScanFeatures, ScanFeatures> NoisyFeatures(const sim::World& world, const Pose2& b,
                                                    uint64_t seed, const EstimatorOptions& o) {
  const sim::RayCaster caster(world);
  LrfConfig lrf;
  lrf.mount = Mount{0.0, 0.0, 0.35, 0.0};
  sim::LrfSimulator sim(caster, lrf, SimulatorOptions{}, seed);
  ScanFeatures prev = ComputeFeatures(sim.Scan(0.0, Pose2()), lrf, o);
  ScanFeatures cur = ComputeFeatures(sim.Scan(0.1, b), lrf, o);
  return {std::move(prev), std::move(cur)};
}

TEST(EstimatorTest, EveryMethodRecoversASmallMotionInARoom) {
  sim::World room = Corner();
  room.objects.push_back(omninav::testing::Cylinder(2.0, 1.0, 0.03, 0.0, 0.7));  // legs
  room.objects.push_back(omninav::testing::Cylinder(2.5, -1.2, 0.03, 0.0, 0.7));
  room.objects.push_back(omninav::testing::Cylinder(1.4, -0.4, 0.03, 0.0, 0.7));
  EstimatorOptions o;
  const auto [prev, cur] = NoisyFeatures(room, Pose2(0.10, 0.04, 0.03), 4, o);
  EXPECT_EQ(prev.distinct.size(), 5u);  // three legs and the two corners of the room
  EXPECT_GE(prev.lines.size(), 3u);     // the legs cut the walls into more runs
  for (Method m : {Method::kFeatures, Method::kIcp, Method::kHybrid}) {
    o.method = m;
    const auto e = EstimateMotion(prev, cur, o);
    ASSERT_TRUE(e.has_value()) << static_cast<int>(m);
    EXPECT_NEAR(e->prev_T_cur.x, 0.10, 0.02) << e->source;
    EXPECT_NEAR(e->prev_T_cur.y, 0.04, 0.02) << e->source;
    EXPECT_NEAR(e->prev_T_cur.theta, 0.03, 0.005) << e->source;
    EXPECT_GT(e->score, 0.9) << e->source;  // mean likelihood of the alignment
  }
}

TEST(EstimatorTest, PairsOfLinesFindALargeStepWithoutAGuess) {
  // 0.6 m and 14 degrees between scans, as in the fhw log: too far for the centre-distance
  // matching of lines from the identity, found by a pair of walls.
  const Pose2 b(0.6, -0.3, 0.25);
  EstimatorOptions o;
  o.method = Method::kHybrid;
  const auto [prev, cur] = NoisyFeatures(Corner(), b, 5, o);
  const auto e = EstimateMotion(prev, cur, o);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->prev_T_cur.x, 0.6, 0.02) << e->source;
  EXPECT_NEAR(e->prev_T_cur.y, -0.3, 0.02) << e->source;
  EXPECT_NEAR(e->prev_T_cur.theta, 0.25, 0.005) << e->source;
  o.line_pair_hypotheses = false;  // the paper's matching alone does not
  o.method = Method::kFeatures;
  const auto paper = EstimateMotion(prev, cur, o);
  EXPECT_TRUE(!paper || (paper->prev_T_cur.translation() - b.translation()).norm() > 0.1);
}

TEST(PointToLineTest, RecoversARotationOnTheSpot) {
  // The look-around of the lab: 0.08 rad between scans about the robot's centre, the LRF
  // 0.2 m ahead of it.
  const sim::RayCaster caster(Corner());
  LrfConfig lrf;
  lrf.mount = Mount{0.2, 0.0, 0.35, 0.0};
  SimulatorOptions exact;
  exact.noise = false;
  sim::LrfSimulator sim(caster, lrf, exact, 1);
  const Points2 prev = ScanToPoints(sim.Scan(0.0, Pose2()), lrf);
  const Points2 cur = ScanToPoints(sim.Scan(0.1, Pose2(0, 0, 0.08)), lrf);
  const Pose2 truth = lrf.mount.planar().inverse() * Pose2(0, 0, 0.08) * lrf.mount.planar();
  const Pose2 m = RefinePointToLine(prev, cur, Pose2());
  EXPECT_NEAR(m.theta, truth.theta, 1e-3);
  EXPECT_NEAR(m.x, truth.x, 0.005);
  EXPECT_NEAR(m.y, truth.y, 0.005);
}

// A wall 10 cm thick: a key in the corridor saw its near face (x = 2, from the origin), a key
// in the room behind it its far face (x = 2.1, from x = 4), and both are in the map. A scan
// from the corridor, started 6 cm too far, has the far face nearest: unoriented, the
// refinement pulls it onto that face; oriented (each normal faces the sensor that saw it),
// the far face is not one the scan can see, and the near face holds it.
TEST(PointToLineTest, TheTwoFacesOfAThinWallAreNotTakenForOneAnother) {
  Points2 points, cur;
  std::vector<Eigen::Vector2d> normals;
  for (int i = -20; i <= 20; ++i) {
    points.emplace_back(2.0, 0.1 * i);  // the near face, facing the corridor (-x)
    normals.emplace_back(-1.0, 0.0);
    cur.emplace_back(2.0, 0.1 * i + 0.05);
  }
  for (int i = -20; i <= 20; ++i) {
    points.emplace_back(2.1, 0.1 * i);  // the far face, facing the room (+x)
    normals.emplace_back(1.0, 0.0);
  }
  for (int i = -20; i <= 20; ++i) {  // a cross wall fixes y
    points.emplace_back(0.1 * i, 2.0);
    normals.emplace_back(0.0, -1.0);
    cur.emplace_back(0.1 * i + 0.05, 2.0);
  }
  const std::vector<char> has(points.size(), 1);
  const LineTarget oriented(points, normals, has, 0.2, true);
  const LineTarget unoriented(points, normals, has, 0.2, false);
  const Pose2 start(0.06, 0.0, 0.0);
  EXPECT_NEAR(RefinePointToLine(oriented, cur, start).x, 0.0, 0.005);
  EXPECT_GT(RefinePointToLine(unoriented, cur, start).x, 0.08) << "the wall does not test it";
}

}  // namespace
}  // namespace omninav::egomotion

namespace omninav::egomotion {
namespace {

TEST(CornerTest, TheRoomsTwoCornersWhereItsWallsMeet) {
  // Inner faces x = 4 and y = +-3: corners at (4, 3) and (4, -3), seen from 0.3 m off centre.
  const ScanPair s = Scans(Corner(), Pose2(0.3, 0.2, 0.1), true);
  const Points2 corners = ExtractCorners(s.cur);
  ASSERT_EQ(corners.size(), 2u);
  const Pose2 world_T_lrf(0.3, 0.2, 0.1);
  for (const auto& c : corners) {
    const Eigen::Vector2d w = world_T_lrf * c;
    EXPECT_NEAR(w.x(), 4.0, 0.02);
    EXPECT_NEAR(std::fabs(w.y()), 3.0, 0.02);
  }
  EXPECT_GT((corners[0] - corners[1]).norm(), 5.0);  // one at each end of the far wall
}

TEST(CornerTest, AnOcclusionEdgeIsNoCorner) {
  // A wall end standing in front of a farther wall: the near wall's end is a range jump.
  sim::World w;
  w.objects = {Box(4.05, 0.0, 0.1, 10.0, 0.0, 2.0), Box(2.0, 1.5, 0.1, 3.0, 0.0, 2.0)};
  const ScanPair s = Scans(w, Pose2(), false);
  EXPECT_GE(s.prev.size(), 2u);
  EXPECT_TRUE(ExtractCorners(s.prev).empty());
}

}  // namespace
}  // namespace omninav::egomotion
