#include "omninav/egomotion/point_alignment.h"

#include <gtest/gtest.h>

#include <pcl/kdtree/kdtree_flann.h>

#include <cmath>
#include <random>

#include "egomotion/exhaustive_search.h"
#include "helpers/test_helpers.h"
#include "omninav/egomotion/icp.h"
#include "omninav/egomotion/scan_features.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"

namespace omninav::egomotion {
namespace {

Points2 Transform(const Pose2& a_T_b, const Points2& b) {
  Points2 out;
  for (const auto& p : b) out.push_back(a_T_b * p);
  return out;
}

TEST(AlignPointsTest, ClosedFormRecoversAKnownMotionExactly) {
  const Points2 prev = {{1.0, 2.0}, {3.0, -1.0}, {-2.0, 0.5}, {4.0, 4.0}, {0.3, -3.0}};
  const Pose2 prev_T_cur(0.35, -0.12, 0.21);
  const Points2 cur = Transform(prev_T_cur.inverse(), prev);
  const auto m = AlignPoints(prev, cur);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(m->x, 0.35, 1e-12);
  EXPECT_NEAR(m->y, -0.12, 1e-12);
  EXPECT_NEAR(m->theta, 0.21, 1e-12);
  // Two pairs are enough, as in the search.
  const auto two = AlignPoints({prev[0], prev[3]}, {cur[0], cur[3]});
  ASSERT_TRUE(two.has_value());
  EXPECT_NEAR(two->theta, 0.21, 1e-12);
  EXPECT_FALSE(AlignPoints({prev[0]}, {cur[0]}).has_value());
}

TEST(AlignPointsTest, LeastSquaresUnderNoise) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  Points2 prev;
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 200; ++i) prev.emplace_back(u(rng), u(rng));
  const Pose2 prev_T_cur(-0.4, 0.25, -0.3);
  Points2 cur = Transform(prev_T_cur.inverse(), prev);
  for (auto& p : cur) p += Eigen::Vector2d(noise(rng), noise(rng));
  const auto m = AlignPoints(prev, cur);
  EXPECT_NEAR(m->x, -0.4, 0.005);
  EXPECT_NEAR(m->y, 0.25, 0.005);
  EXPECT_NEAR(m->theta, -0.3, 0.002);
}

TEST(MatchPointsTest, TwoPairSearchRejectsPlantedFalseCorrespondences) {
  // Ten landmarks seen in both frames, in another order, with three extra points in each
  // frame that have no counterpart (false candidates).
  const Points2 world = {{2.0, 1.0},   {3.5, -0.5}, {1.2, -2.0}, {4.0, 2.5},  {-1.0, 3.0},
                         {-2.5, -1.0}, {0.5, 4.0},  {5.0, -3.0}, {-3.0, 2.0}, {2.2, 3.3}};
  const Pose2 prev_T_cur(0.3, 0.1, 0.15);
  Points2 prev = world;
  prev.push_back({6.0, 6.0});
  prev.push_back({-4.0, -4.0});
  prev.push_back({0.0, -5.0});
  Points2 cur = Transform(prev_T_cur.inverse(), world);
  std::reverse(cur.begin(), cur.end());
  cur.push_back({1.0, 1.0});
  cur.push_back({-5.0, 1.5});
  cur.push_back({3.0, 0.0});
  const auto match = MatchPoints(prev, cur);
  ASSERT_TRUE(match.has_value());
  EXPECT_NEAR(match->prev_T_cur.x, 0.3, 1e-9);
  EXPECT_NEAR(match->prev_T_cur.y, 0.1, 1e-9);
  EXPECT_NEAR(match->prev_T_cur.theta, 0.15, 1e-9);
  ASSERT_EQ(match->pairs.size(), 10u);
  for (const auto& [i, j] : match->pairs) {
    EXPECT_LT(i, 10);
    EXPECT_LT(j, 10);
    EXPECT_EQ(i, 9 - j);  // cur was reversed
  }
}

TEST(MatchPointsTest, TooFewConsistentPointsIsNoMatch) {
  const auto match = MatchPoints({{0, 0}, {1, 0}}, {{5, 5}, {9, 9}});
  EXPECT_FALSE(match.has_value());
}

TEST(ScanFeaturesTest, LegsInFrontOfAWallAreDistinctivePoints) {
  sim::World world;
  world.objects = {omninav::testing::Box(4.05, 0.0, 0.1, 10.0, 0.0, 2.0)};
  // Legs of 3 cm radius within 2.5 m: at least one 1-degree beam hits each.
  const Points2 legs = {{1.5, 0.4}, {2.0, -0.6}, {2.2, 1.1}, {1.8, -1.5}};
  for (const auto& l : legs) {
    world.objects.push_back(omninav::testing::Cylinder(l.x(), l.y(), 0.03, 0, 0.7));
  }
  const sim::RayCaster caster(world);
  LrfConfig lrf;
  lrf.mount = Mount{0.0, 0.0, 0.35, 0.0};
  SimulatorOptions noisy;
  noisy.lrf_dropout = 0.0;
  sim::LrfSimulator sim(caster, lrf, noisy, 1);
  const Points2 features = ExtractPointFeatures(sim.Scan(0.0, Pose2()), lrf);
  ASSERT_EQ(features.size(), legs.size());
  for (const auto& leg : legs) {
    double best = 1e9;
    for (const auto& f : features) best = std::min(best, (f - leg).norm());
    EXPECT_LT(best, 0.04);  // the centroid of the returns lies on the leg's near side
  }
}

TEST(IcpTest, PclIcpRecoversASmallMotionBetweenSimulatedScans) {
  // A room corner with a pillar: enough structure for ICP in both directions.
  sim::World world;
  world.objects = {omninav::testing::Box(4.05, 0.0, 0.1, 8.0, 0.0, 2.0),
                   omninav::testing::Box(0.0, 3.05, 8.0, 0.1, 0.0, 2.0),
                   omninav::testing::Cylinder(2.0, -1.0, 0.2, 0.0, 2.0)};
  const sim::RayCaster caster(world);
  LrfConfig lrf;
  lrf.mount = Mount{0.0, 0.0, 0.35, 0.0};
  SimulatorOptions exact;
  exact.noise = false;
  sim::LrfSimulator sim(caster, lrf, exact, 1);
  const Pose2 a(0.0, 0.0, 0.0);
  const Pose2 b(0.15, 0.05, 0.04);  // prev_T_cur = b (a is the identity)
  const Points2 prev = ScanToPoints(sim.Scan(0.0, a), lrf);
  const Points2 cur = ScanToPoints(sim.Scan(0.1, b), lrf);
  const IcpResult r = IcpAlign(prev, cur, Pose2(), IcpOptions{});
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.prev_T_cur.x, 0.15, 0.01);
  EXPECT_NEAR(r.prev_T_cur.y, 0.05, 0.01);
  EXPECT_NEAR(r.prev_T_cur.theta, 0.04, 0.005);
  EXPECT_LT(r.fitness, 0.001);
}

TEST(IcpTest, TheExhaustiveSearchFindsWhatPclsKdTreeFinds) {
  // A scan-sized cloud on the plane, queried near and far: the same nearest points, at the
  // same single-precision distances, as KdTreeFLANN (what ICP would search with by default).
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-8.0f, 8.0f);
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i = 0; i < 361; ++i) cloud->push_back(pcl::PointXYZ(u(rng), u(rng), 0.0f));
  pcl::KdTreeFLANN<pcl::PointXYZ> flann;
  flann.setInputCloud(cloud);
  ExhaustiveSearch exhaustive;
  exhaustive.setInputCloud(cloud);
  pcl::Indices want, got;
  std::vector<float> want_d2, got_d2;
  for (int q = 0; q < 2000; ++q) {
    const pcl::PointXYZ p(1.5f * u(rng), 1.5f * u(rng), 0.0f);
    for (int k : {1, 4}) {
      ASSERT_EQ(flann.nearestKSearch(p, k, want, want_d2), k);
      ASSERT_EQ(exhaustive.nearestKSearch(p, k, got, got_d2), k);
      EXPECT_EQ(got, want) << "query " << q << " k " << k;
      EXPECT_EQ(got_d2, want_d2) << "query " << q << " k " << k;
    }
  }
}

}  // namespace
}  // namespace omninav::egomotion
