#include "omninav/stereo/omni_stereo_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "helpers/test_helpers.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"
#include "omninav/sim/world_io.h"

namespace omninav::stereo {
namespace {

TEST(OmniStereoModelTest, GeometryOfThePanorama) {
  StereoConfig c;
  c.mount.yaw = 0.5;
  const OmniStereoModel m(c);
  EXPECT_NEAR(m.ColumnBearing(0), 0.5, 1e-12);
  EXPECT_NEAR(m.ColumnBearing(90), 0.5 + M_PI / 2, 1e-12);
  EXPECT_NEAR(m.RowSlope(0), 24.5 / 60.0, 1e-12);
  EXPECT_NEAR(m.RhoFromDisparity(5.0), 3.0, 1e-12);
  const auto [near, far] = m.RhoInterval(5.0, 2.0);  // d -/+ 0.6 px
  EXPECT_NEAR(near, 15.0 / 5.6, 1e-12);
  EXPECT_NEAR(far, 15.0 / 4.4, 1e-12);
  EXPECT_TRUE(std::isinf(m.RhoInterval(1.0, 4.0).second));
  const Eigen::Vector3d p = m.Reproject(24, 0, 5.0);
  EXPECT_NEAR(p.x(), 3.0 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(p.y(), 3.0 * std::sin(0.5), 1e-12);
  EXPECT_NEAR(p.z(), 1.0 + 3.0 * 0.5 / 60.0, 1e-12);
}

// Reprojects every matched pixel of a noise-free simulated frame of the lab and measures
// how far each point lands from the nearest simulated surface.
TEST(OmniStereoModelTest, ReprojectionOfASimulatedFrameLandsOnTheSurfaces) {
  const sim::World world = sim::LoadWorld(omninav::testing::SourcePath("data/worlds/lab.yaml"));
  const sim::RayCaster caster(world);
  SimulatorOptions exact;
  exact.noise = false;
  const StereoConfig config;
  sim::StereoSimulator simulator(caster, config, exact, 1);
  const Pose2 world_T_robot(3.0, -0.5, 0.3);
  const StereoRecord frame = simulator.Frame(0.0, world_T_robot);
  const OmniStereoModel model(config);
  std::vector<double> all_errors;
  std::vector<double> errors_at_2m;
  for (int row = 0; row < config.height; ++row) {
    for (int col = 0; col < config.width; ++col) {
      const uint16_t v = frame.disparity.at(row, col);
      if (v == 0) continue;
      const double d = v / config.disparity_scale;
      const Eigen::Vector3d p_robot = model.Reproject(row, col, d);
      const Eigen::Vector2d xy = world_T_robot * Eigen::Vector2d(p_robot.x(), p_robot.y());
      const double error = caster.DistanceToSurface({xy.x(), xy.y(), p_robot.z()});
      all_errors.push_back(error);
      const double rho = model.RhoFromDisparity(d);
      if (rho > 1.8 && rho < 2.2) errors_at_2m.push_back(error);
    }
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  ASSERT_GT(all_errors.size(), 5000u);
  ASSERT_GT(errors_at_2m.size(), 50u);
  EXPECT_LT(median(errors_at_2m), 0.02);
  // Quantisation to 1/256 px is the only error left: well under a millimetre at 2 m.
  EXPECT_LT(median(errors_at_2m), 0.001);
  EXPECT_LT(*std::max_element(errors_at_2m.begin(), errors_at_2m.end()), 0.005);
}

}  // namespace
}  // namespace omninav::stereo
