#include "omninav/sim/sensor_simulators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "helpers/test_helpers.h"
#include "omninav/sim/path_follower.h"
#include "omninav/stereo/omni_stereo_model.h"

namespace omninav::sim {
namespace {

using omninav::testing::Box;

// A wall whose near face is at x = 3 m, 10 m wide and 2.5 m high.
World WallWorld(bool textured = true) {
  World w;
  w.objects = {Box(3.05, 0.0, 0.1, 10.0, 0.0, 2.5, textured)};
  return w;
}

SimulatorOptions NoNoise() {
  SimulatorOptions o;
  o.noise = false;
  return o;
}

TEST(LrfSimulatorTest, KnownWallGivesTheExactRangeWithNoiseOff) {
  const World world = WallWorld();
  const RayCaster caster(world);
  const LrfConfig lrf;  // mounted 0.2 m ahead of the centre
  LrfSimulator sim(caster, lrf, NoNoise(), 1);
  const LaserRecord scan = sim.Scan(0.0, Pose2(0, 0, 0));
  ASSERT_EQ(scan.ranges_m.size(), 181u);
  EXPECT_NEAR(scan.ranges_m[90], 2.8, 1e-9);                               // straight ahead
  EXPECT_NEAR(scan.ranges_m[120], 2.8 / std::cos(30 * M_PI / 180), 1e-9);  // 30 deg left
  EXPECT_DOUBLE_EQ(scan.ranges_m[0], lrf.range_max_m);  // -90 deg: along the wall, no return
}

TEST(LrfSimulatorTest, NoiseHasTheConfiguredSigma) {
  const World world = WallWorld();
  const RayCaster caster(world);
  LrfConfig lrf;
  lrf.range_sigma_m = 0.02;
  LrfSimulator sim(caster, lrf, SimulatorOptions{}, 7);
  std::vector<double> r;
  for (int i = 0; i < 2000; ++i) {
    const double range = sim.Scan(0.1 * i, Pose2(0, 0, 0)).ranges_m[90];
    if (lrf.IsReturn(range)) r.push_back(range);
  }
  ASSERT_GT(r.size(), 1950u);  // dropout 0.2%
  const double mean = std::accumulate(r.begin(), r.end(), 0.0) / r.size();
  double var = 0.0;
  for (double x : r) var += (x - mean) * (x - mean);
  const double sigma = std::sqrt(var / (r.size() - 1));
  EXPECT_NEAR(mean, 2.8, 3 * 0.02 / std::sqrt(r.size()));
  EXPECT_NEAR(sigma, 0.02, 0.002);
}

// A glass panel (lrf: false) 1 m ahead of the wall: the LRF reads the wall through it; a
// black box (lrf_return: 0.3) there instead returns about 30% of the beams meeting it.
TEST(LrfSimulatorTest, GlassIsLookedThroughAndADarkSurfaceReturnsAShare) {
  World world = WallWorld();
  world.objects.push_back(Box(2.0, 0.0, 0.05, 2.0, 0.0, 2.0, true));
  world.objects.back().lrf_visible = false;
  const LrfConfig lrf;
  {
    const RayCaster caster(world);
    LrfSimulator sim(caster, lrf, NoNoise(), 1);
    EXPECT_NEAR(sim.Scan(0.0, Pose2()).ranges_m[90], 2.8, 1e-9);  // the wall, not the glass
  }
  world.objects.back().lrf_visible = true;
  world.objects.back().lrf_return = 0.3;
  const RayCaster caster(world);
  LrfSimulator sim(caster, lrf, NoNoise(), 1);
  int returned = 0, scans = 200;
  for (int i = 0; i < scans; ++i) {
    const double range = sim.Scan(0.1 * i, Pose2()).ranges_m[90];
    if (lrf.IsReturn(range)) {
      ++returned;
      EXPECT_NEAR(range, 1.775, 1e-9);  // the box's near face
    }
  }
  EXPECT_NEAR(returned / double(scans), 0.3, 0.1);
}

// A walker crossing 2 m ahead: the LRF sees it where it is at each scan's time.
TEST(LrfSimulatorTest, AWalkerIsSeenWhereItIsAtTheScansTime) {
  World world;
  Walker w;
  w.path = {{2.0, -3.0}, {2.0, 3.0}};
  w.speed_mps = 1.0;
  world.walkers.push_back(w);
  RayCaster caster(world);
  const LrfConfig lrf;  // 0.2 m ahead of the centre; beam 90 straight ahead
  LrfSimulator sim(caster, lrf, NoNoise(), 1);
  caster.SetTime(0.0);  // at (2, -3): not ahead
  EXPECT_DOUBLE_EQ(sim.Scan(0.0, Pose2()).ranges_m[90], lrf.range_max_m);
  caster.SetTime(3.0);  // at (2, 0): its near side 2 - 0.25 m ahead of the centre
  EXPECT_NEAR(sim.Scan(3.0, Pose2()).ranges_m[90], 2.0 - 0.25 - 0.2, 1e-9);
  caster.SetTime(6.0);  // at the far end (2, 3)
  EXPECT_DOUBLE_EQ(sim.Scan(6.0, Pose2()).ranges_m[90], lrf.range_max_m);
}

TEST(StereoSimulatorTest, KnownWallGivesTheExactDisparityWithNoiseOff) {
  const World world = WallWorld();
  const RayCaster caster(world);
  const StereoConfig st;  // f*b = 15 px*m, so rho = 3 m gives d = 5 px
  StereoSimulator sim(caster, st, NoNoise(), 1);
  const StereoRecord frame = sim.Frame(0.0, Pose2(0, 0, 0));
  // Column 0 looks along +x. Rows 0..44 see the wall (z = 1 + 3 * (24.5 - r) / 60 in
  // [0, 2.5]); rows 45.. see the floor nearer than the wall.
  for (int row = 0; row <= 44; ++row) EXPECT_EQ(frame.disparity.at(row, 0), 5 * 256) << row;
  const double floor_rho = 1.0 / ((45 - 24.5) / 60.0);
  EXPECT_EQ(frame.disparity.at(45, 0), std::lround(15.0 / floor_rho * 256));
  // Column 30 looks 30 degrees left: rho = 3 / cos(30 deg).
  EXPECT_EQ(frame.disparity.at(20, 30), std::lround(15.0 * std::cos(M_PI / 6) / 3.0 * 256));
  // Column 180 looks backwards at nothing but the floor, beyond 2.45 m.
  EXPECT_EQ(frame.disparity.at(0, 180), 0);  // up into the void: no match
  EXPECT_GT(frame.disparity.at(49, 180), 0);
}

TEST(StereoSimulatorTest, DisparityNoiseHasTheConfiguredSigma) {
  const World world = WallWorld();
  const RayCaster caster(world);
  const StereoConfig st;
  StereoSimulator sim(caster, st, SimulatorOptions{}, 3);
  std::vector<double> d;
  int dropped = 0;
  int total = 0;
  for (int i = 0; i < 50; ++i) {
    const StereoRecord frame = sim.Frame(0.1 * i, Pose2(0, 0, 0));
    for (int row = 0; row <= 44; ++row) {
      ++total;
      const uint16_t v = frame.disparity.at(row, 0);
      if (v == 0) {
        ++dropped;
      } else if (std::fabs(v / 256.0 - 5.0) < 2.0) {  // leave out the rare outliers
        d.push_back(v / 256.0);
      }
    }
  }
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / d.size();
  double var = 0.0;
  for (double x : d) var += (x - mean) * (x - mean);
  EXPECT_NEAR(mean, 5.0, 0.05);
  EXPECT_NEAR(std::sqrt(var / (d.size() - 1)), 0.3, 0.03);
  EXPECT_NEAR(static_cast<double>(dropped) / total, 0.10, 0.03);  // stereo_dropout
}

TEST(StereoSimulatorTest, TexturelessSurfacesGiveNoDisparity) {
  const World world = WallWorld(false);
  const RayCaster caster(world);
  StereoSimulator sim(caster, StereoConfig{}, SimulatorOptions{}, 5);
  const StereoRecord frame = sim.Frame(0.0, Pose2(0, 0, 0));
  int matched_on_wall = 0;
  // Bearings 0..40 deg and rows 0..35 meet the wall (or nothing) before the floor.
  for (int col = 0; col <= 40; ++col) {
    for (int row = 0; row <= 35; ++row) {
      const uint16_t v = frame.disparity.at(row, col);
      // Only the rare random outliers may be non-zero.
      matched_on_wall += v != 0;
    }
  }
  EXPECT_LE(matched_on_wall, 41 * 36 * 0.01);
  EXPECT_GT(frame.disparity.at(49, 0), 0);  // the textured floor in front still matches
}

TEST(StereoSimulatorTest, PlainFloorGivesNoDisparity) {
  World plain_world = WallWorld();
  FloorRegion plain;  // the floor before the wall, on the side of bearings 0..90 deg
  plain.center = {1.5, 2.0};
  plain.size = {3.0, 4.0};
  plain_world.floor.push_back(plain);
  const World textured_world = WallWorld();
  const RayCaster plain_caster(plain_world), textured_caster(textured_world);
  const StereoRecord with =
      StereoSimulator(textured_caster, StereoConfig{}, NoNoise(), 5).Frame(0.0, Pose2(0, 0, 0));
  const StereoRecord without =
      StereoSimulator(plain_caster, StereoConfig{}, NoNoise(), 5).Frame(0.0, Pose2(0, 0, 0));
  // Nearer than 2.8 m at bearings 5..40 deg there is only floor (the wall is 3 m ahead).
  const stereo::OmniStereoModel model(StereoConfig{});
  const double near = model.DisparityFromRho(2.8) * StereoConfig{}.disparity_scale;
  int floor_with = 0, floor_without = 0, same = 0, matched = 0;
  for (int col = 5; col <= 40; ++col) {
    for (int row = 0; row < 50; ++row) {
      const uint16_t a = with.disparity.at(row, col), b = without.disparity.at(row, col);
      floor_with += a > near;
      floor_without += b > near;
      matched += b != 0;
      same += b != 0 && a == b;
    }
  }
  EXPECT_GT(floor_with, 30);
  EXPECT_EQ(floor_without, 0);
  EXPECT_GT(matched, 500);
  EXPECT_EQ(same, matched);  // what still matches (the wall) matches as before
  // The other side's floor keeps its texture.
  EXPECT_GT(without.disparity.at(49, 330), 0);
}

TEST(StereoSimulatorTest, PointsHiddenFromTheUpperViewpointHaveNoMatch) {
  World world = WallWorld();
  // A thin slab between the two viewpoints' heights (1.0 and 1.25 m), 1..2 m ahead.
  world.objects.push_back(Box(1.5, 0.0, 1.0, 1.0, 1.10, 1.20));
  const RayCaster caster(world);
  StereoSimulator sim(caster, StereoConfig{}, NoNoise(), 1);
  const StereoRecord frame = sim.Frame(0.0, Pose2(0, 0, 0));
  // Row 24 from the lower viewpoint passes under the slab to the wall at 3 m...
  EXPECT_EQ(frame.disparity.at(24, 0), 0);  // ...but the upper one sees the slab instead.
  // Column 45 (45 deg left) passes beside the slab and sees the wall at 3 / cos(45 deg).
  EXPECT_EQ(frame.disparity.at(24, 45), std::lround(15.0 * std::cos(M_PI / 4) / 3.0 * 256));
}

TEST(OdometrySimulatorTest, ExactWithoutNoiseAndDriftingWithIt) {
  // Drive a 10 m square-ish loop and compare dead reckoning with the truth.
  SimulatorOptions exact = NoNoise();
  SimulatorOptions noisy;
  OdometrySimulator odo_exact(Pose2(1, 2, 0.5), exact, 1);
  OdometrySimulator odo_noisy(Pose2(1, 2, 0.5), noisy, 1);
  Pose2 truth(1, 2, 0.5);
  double travelled = 0.0;
  for (int i = 0; i < 2500; ++i) {
    const Twist cmd{0.4, (i / 625) % 2 == 0 ? 0.1 : -0.05};
    const Pose2 next = IntegrateUnicycle(truth, cmd, 0.01);
    odo_exact.Step(truth, next);
    odo_noisy.Step(truth, next);
    travelled += (next.translation() - truth.translation()).norm();
    truth = next;
  }
  EXPECT_NEAR(travelled, 10.0, 1e-6);  // chords of the arcs
  EXPECT_NEAR(odo_exact.odom_T_robot().x, truth.x, 1e-9);
  EXPECT_NEAR(odo_exact.odom_T_robot().theta, truth.theta, 1e-9);
  const double drift = (odo_noisy.odom_T_robot().translation() - truth.translation()).norm();
  // 1% scale error and 0.004 rad/m heading drift: visibly off, but not absurdly.
  EXPECT_GT(drift, 0.01 * travelled);
  EXPECT_LT(drift, 0.15 * travelled);
}

}  // namespace
}  // namespace omninav::sim
