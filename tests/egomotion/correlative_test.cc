#include "omninav/egomotion/correlative.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "egomotion/nearest_points.h"
#include "helpers/test_helpers.h"
#include "omninav/egomotion/estimator.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"
#include "omninav/sim/world_io.h"

namespace omninav::egomotion {
namespace {

using omninav::testing::Box;
using omninav::testing::Cylinder;

// A room with furniture: enough structure that every motion is observable.
sim::World Room() {
  sim::World w;
  w.objects = {Box(4.05, 0.0, 0.1, 8.2, 0.0, 2.0), Box(-2.05, 0.0, 0.1, 8.2, 0.0, 2.0),
               Box(1.0, 4.05, 6.2, 0.1, 0.0, 2.0), Box(1.0, -4.05, 6.2, 0.1, 0.0, 2.0),
               Box(2.5, 2.0, 0.8, 0.5, 0.0, 1.0),  Box(-0.8, -2.6, 1.0, 0.6, 0.0, 1.0),
               Cylinder(1.5, -1.0, 0.2, 0.0, 1.0), Cylinder(-1.0, 1.5, 0.03, 0.0, 0.7)};
  return w;
}

// Noisy scans (1 cm) from `a` and from `b`, with their features.
std::pair<ScanFeatures, ScanFeatures> Features(const sim::World& world, const Pose2& a,
                                               const Pose2& b, const EstimatorOptions& o) {
  const sim::RayCaster caster(world);
  LrfConfig lrf;
  lrf.mount = Mount{0.0, 0.0, 0.35, 0.0};
  sim::LrfSimulator sim(caster, lrf, SimulatorOptions{}, 3);
  ScanFeatures prev = ComputeFeatures(sim.Scan(0.0, a), lrf, o);
  ScanFeatures cur = ComputeFeatures(sim.Scan(0.1, b), lrf, o);
  return {std::move(prev), std::move(cur)};
}

TEST(NearestPointsTest, AgreesWithABruteForceSearch) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  Points2 points(400);
  for (auto& p : points) p = {u(rng), u(rng)};
  const double radius = 0.3;
  const NearestPoints index(points, radius);
  int found = 0;
  for (int q = 0; q < 1000; ++q) {
    const Eigen::Vector2d x(u(rng), u(rng));
    int best = -1;
    double best_d2 = radius * radius;
    for (size_t i = 0; i < points.size(); ++i) {
      const double d2 = (points[i] - x).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = static_cast<int>(i);
      }
    }
    double d2 = 0.0;
    ASSERT_EQ(index.Nearest(x, &d2), best) << q;
    if (best >= 0) {
      EXPECT_DOUBLE_EQ(d2, best_d2);
      ++found;
    }
  }
  EXPECT_GT(found, 300);  // the radius is large enough for the test to mean something
}

// The field at a cell is the largest of the points' kernels there (a kernel spans 3 sigma
// each way, the likelihood rounded to 0..255): points sharing a cell, near and far, as a
// local map's keys give them.
TEST(LikelihoodGridTest, TheFieldIsTheLargestKernelOfThePoints) {
  CorrelativeOptions o;
  o.resolution_m = 0.05;
  o.sigma_m = 0.1;
  o.max_range_m = 100.0;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0), jitter(-0.02, 0.02);
  // The lowest point fixes the grid's lattice: the kernel and one more cell from the grid's
  // corner (on a cell's edge itself, it is left out of the comparison: it lies far from the
  // others).
  const double low = -3.0;
  Points2 points = {Eigen::Vector2d(low, low)};
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector2d p(u(rng), u(rng));
    for (int k = 0; k < 3; ++k) points.push_back(p + Eigen::Vector2d(jitter(rng), jitter(rng)));
  }
  const LikelihoodGrid grid(points, o);
  // ceil(3 sigma / resolution), as the grid computes it: 7 cells here (3 * 0.1 / 0.05 rounds up).
  const int kernel = static_cast<int>(std::ceil(3.0 * o.sigma_m / o.resolution_m));
  const double origin = low - (kernel + 1) * o.resolution_m;
  auto cell = [&](double v) { return static_cast<int>(std::floor((v - origin) / o.resolution_m)); };
  int nonzero = 0;
  for (int cx = 20; cx < 120; ++cx) {
    for (int cy = 20; cy < 120; ++cy) {
      long expected = 0;
      for (size_t i = 1; i < points.size(); ++i) {
        const Eigen::Vector2d& p = points[i];
        const int dx = cx - cell(p.x()), dy = cy - cell(p.y());
        if (std::abs(dx) > kernel || std::abs(dy) > kernel) continue;
        const double d2 = (dx * dx + dy * dy) * o.resolution_m * o.resolution_m;
        expected =
            std::max(expected, std::lround(255.0 * std::exp(-d2 / (2.0 * o.sigma_m * o.sigma_m))));
      }
      // A probe at the cell's centre reads the cell alone.
      const Eigen::Vector2d centre =
          Eigen::Vector2d::Constant(origin) + o.resolution_m * Eigen::Vector2d(cx + 0.5, cy + 0.5);
      const double got = grid.Score({centre}, Pose2()) * 255.0;
      ASSERT_NEAR(got, static_cast<double>(expected), 1e-6) << "cell " << cx << ", " << cy;
      nonzero += expected > 0;
    }
  }
  EXPECT_GT(nonzero, 1000);
}

TEST(CorrelativeTest, BranchAndBoundFindsTheExhaustiveOptimum) {
  EstimatorOptions o;
  const Pose2 b(0.23, -0.17, 0.09);
  const auto [prev, cur] = Features(Room(), Pose2(), b, o);
  const LikelihoodGrid& grid = *prev.grid;
  const double window_m = 0.4, window_rad = 8.0 * M_PI / 180.0;
  const auto found = CorrelativeMatch(grid, cur.sparse, Pose2(), 0.0, window_m, window_rad);
  ASSERT_TRUE(found.has_value());
  // Every lattice pose of the window, each scored by a search of a window of one pose.
  const double res = grid.options().resolution_m, step = grid.options().angular_step_rad;
  const int n = static_cast<int>(std::ceil(window_m / res));
  const int k = static_cast<int>(std::floor(window_rad / step));
  double best = -1.0;
  Pose2 best_pose;
  for (int r = -k; r <= k; ++r) {
    for (int x = -n; x <= n; ++x) {
      for (int y = -n; y <= n; ++y) {
        const Pose2 m(x * res, y * res, r * step);
        const auto one = CorrelativeMatch(grid, cur.sparse, m, 0.0, 0.0, 0.0);
        if (one && one->score > best) {
          best = one->score;
          best_pose = m;
        }
      }
    }
  }
  EXPECT_NEAR(found->score, best, 1e-9);
  EXPECT_LT(found->nodes, (2 * n + 1) * (2 * n + 1) * (2 * k + 1) / 4);  // it prunes
  // And the optimum lies within a cell and an angular step of the motion.
  EXPECT_NEAR(found->prev_T_cur.x, b.x, res);
  EXPECT_NEAR(found->prev_T_cur.y, b.y, res);
  EXPECT_NEAR(found->prev_T_cur.theta, b.theta, step);
  EXPECT_NEAR(best_pose.theta, found->prev_T_cur.theta, step + 1e-9);
}

TEST(CorrelativeTest, TheHybridRecoversAStepTooLargeForIcp) {
  // 1.2 m and 35 degrees between scans (fhw's largest steps): ICP from identity falls into a
  // wrong minimum, the search does not.
  const Pose2 b(1.2, 0.4, 35.0 * M_PI / 180.0);
  EstimatorOptions o;
  const auto [prev, cur] = Features(Room(), Pose2(), b, o);
  const auto e = EstimateMotion(prev, cur, o);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->prev_T_cur.x, b.x, 0.02) << e->source;
  EXPECT_NEAR(e->prev_T_cur.y, b.y, 0.02) << e->source;
  EXPECT_NEAR(e->prev_T_cur.theta, b.theta, 0.005) << e->source;
  EXPECT_GT(e->score, 0.6);  // a step this large shows much of the room anew
  o.method = Method::kIcp;
  const auto icp = EstimateMotion(prev, cur, o);
  ASSERT_TRUE(icp.has_value());
  EXPECT_GT((icp->prev_T_cur.translation() - b.translation()).norm(), 0.1);
  EXPECT_LT(icp->score, e->score);
}

TEST(FusionTest, OdometryFillsTheDirectionACorridorLeavesFree) {
  // Walls 100 m long: no end in the LRF's range, the motion along them is unobservable.
  sim::World corridor;
  corridor.objects = {Box(0.0, -1.05, 100.0, 0.1, 0.0, 2.0), Box(0.0, 1.05, 100.0, 0.1, 0.0, 2.0)};
  const Pose2 b(0.30, 0.02, 0.01);
  EstimatorOptions o;
  const auto [prev, cur] = Features(corridor, Pose2(), b, o);
  const auto alone = EstimateMotion(prev, cur, o);
  ASSERT_TRUE(alone.has_value());
  EXPECT_TRUE(alone->degenerate) << alone->source;
  EXPECT_FALSE(alone->odometry_filled);
  EXPECT_NEAR(alone->prev_T_cur.y, b.y, 0.01);  // across the corridor the scans decide
  // Odometry 4 cm long and 0.3 degrees off: along the corridor it decides.
  const Pose2 odometry(0.34, 0.0, 0.01 + 0.005);
  o.odometry = OdometryUse::kFuse;
  const auto fused = EstimateMotion(prev, cur, o, odometry);
  ASSERT_TRUE(fused.has_value());
  EXPECT_TRUE(fused->degenerate);
  EXPECT_TRUE(fused->odometry_filled) << fused->source;
  EXPECT_NEAR(fused->prev_T_cur.x, odometry.x, 0.01) << fused->source;
  EXPECT_NEAR(fused->prev_T_cur.y, b.y, 0.01);
  EXPECT_NEAR(fused->prev_T_cur.theta, b.theta, 0.003);  // the walls fix the heading
  // kFill (build's default): odometry's step along the free direction and nothing else of
  // it - a sideways step and a heading 1 degree off leave the scans' estimate as it is.
  o.odometry = OdometryUse::kFill;
  const auto filled = EstimateMotion(prev, cur, o, Pose2(0.34, 0.05, 0.01 + 0.0175));
  ASSERT_TRUE(filled.has_value());
  EXPECT_TRUE(filled->odometry_filled) << filled->source;
  EXPECT_NEAR(filled->prev_T_cur.x, 0.34, 0.01) << filled->source;
  EXPECT_NEAR(filled->prev_T_cur.y, alone->prev_T_cur.y, 0.002);
  EXPECT_NEAR(filled->prev_T_cur.theta, alone->prev_T_cur.theta, 0.001);
  // With the option off, the same odometry is not used.
  o.odometry = OdometryUse::kNone;
  const auto ignored = EstimateMotion(prev, cur, o, odometry);
  ASSERT_TRUE(ignored.has_value());
  EXPECT_FALSE(ignored->odometry_filled);
}

TEST(FusionTest, OdometryOfAStuckWheelIsRejected) {
  // A stuck left wheel reads half the distance and a turn: 4.6 degrees off on a 4 cm step.
  const Pose2 b(0.04, 0.0, 0.0);
  EstimatorOptions o;
  o.odometry = OdometryUse::kFuse;
  const auto [prev, cur] = Features(Room(), Pose2(), b, o);
  const Pose2 good(0.045, 0.0, 0.003), stuck(0.02, 0.0, 0.08);
  const auto with_good = EstimateMotion(prev, cur, o, good);
  ASSERT_TRUE(with_good.has_value());
  EXPECT_FALSE(with_good->odometry_rejected) << with_good->source;
  const auto with_stuck = EstimateMotion(prev, cur, o, stuck);
  ASSERT_TRUE(with_stuck.has_value());
  EXPECT_TRUE(with_stuck->odometry_rejected) << with_stuck->source;
  EXPECT_NEAR(with_stuck->prev_T_cur.x, b.x, 0.01);
  EXPECT_NEAR(with_stuck->prev_T_cur.theta, b.theta, 0.003);  // not dragged towards 0.08
}

}  // namespace
}  // namespace omninav::egomotion

namespace omninav::egomotion {
namespace {

// The distance from a world point to the nearest object's outline (box sides, cylinder
// surface) among the objects the LRF plane (z = 0.35 m) cuts.
double DistanceToObjects(const sim::World& world, const Eigen::Vector2d& p, int* cylinder) {
  double best = 1e9;
  *cylinder = -1;
  for (size_t i = 0; i < world.objects.size(); ++i) {
    const sim::WorldObject& o = world.objects[i];
    if (o.z_min_m > 0.35 || o.z_max_m < 0.35) continue;
    double d;
    if (o.type == sim::WorldObject::Type::kCylinder) {
      d = std::fabs((p - o.center).norm() - o.radius_m);
    } else {
      const std::vector<Eigen::Vector2d> c = sim::BoxCorners(o);
      d = 1e9;
      for (size_t k = 0; k < c.size(); ++k) {
        const Eigen::Vector2d a = c[k], b = c[(k + 1) % c.size()];
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        d = std::min(d, (a + t * (b - a) - p).norm());
      }
    }
    if (d < best) {
      best = d;
      *cylinder = o.type == sim::WorldObject::Type::kCylinder ? static_cast<int>(i) : -1;
    }
  }
  return best;
}

TEST(BundledWorldFeaturesTest, LegsAndWallsOfTheLabAreWhereTheSimulatorPutThem) {
  const sim::World lab = sim::LoadWorld(omninav::testing::SourcePath("data/worlds/lab.yaml"));
  const sim::RayCaster caster(lab);
  LrfConfig lrf;
  lrf.mount = Mount{0.2, 0.0, 0.35, 0.0};
  sim::LrfSimulator sim(caster, lrf, SimulatorOptions{}, 2);
  // In the room between the tables, facing table A's legs and chair A's (north-west).
  const Pose2 world_T_robot(3.2, 0.2, 2.3);
  const Pose2 world_T_lrf = world_T_robot * lrf.mount.planar();
  const EstimatorOptions o;
  const ScanFeatures f = ComputeFeatures(sim.Scan(0.0, world_T_robot), lrf, o);
  ASSERT_GE(f.distinct.size(), 6u);
  std::set<int> legs;
  int on_legs = 0;
  for (const auto& p : f.distinct) {
    int cylinder = -1;
    // A leg's centroid of returns lies on its near face, within its 2 cm radius of the axis;
    // a corner on the walls' outline.
    EXPECT_LT(DistanceToObjects(lab, world_T_lrf * p, &cylinder), 0.03);
    if (cylinder >= 0) {
      legs.insert(cylinder);
      ++on_legs;
    }
  }
  EXPECT_GE(on_legs, 6);  // 7 of the legs in view stand clear of what is behind them
  EXPECT_EQ(static_cast<int>(legs.size()), on_legs);  // each on its own leg, none twice
  ASSERT_GE(f.lines.size(), 4u);
  for (const LineFeature& l : f.lines) {
    int cylinder = -1;
    EXPECT_LT(DistanceToObjects(lab, world_T_lrf * l.center, &cylinder), 0.03);
    EXPECT_EQ(cylinder, -1) << "a line on a leg";
    EXPECT_LT(l.rms_m, 0.02);
  }
}

}  // namespace
}  // namespace omninav::egomotion
