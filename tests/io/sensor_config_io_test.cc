#include "omninav/io/sensor_config_io.h"

#include <gtest/gtest.h>

#include "helpers/test_helpers.h"
#include "omninav/core/errors.h"

namespace omninav::io {
namespace {

const char* kExample = R"(robot:
  radius: 0.30
  height: 1.10
lrf:
  pose: [0.20, 0.0, 0.35, 0.0]
  angle_min: -1.5707963
  angle_increment: 0.0174533
  beams: 181
  range_max: 30.0
  range_sigma: 0.01
stereo:
  pose: [0.0, 0.0, 1.00, 0.0]
  width: 360
  height: 50
  focal: 60.0
  v0: 24.5
  baseline: 0.25
  disparity_scale: 256
  disparity_sigma: 0.3
)";

TEST(SensorConfigIoTest, ReadsTheDocumentedExample) {
  const SensorConfig c = ParseSensorConfig(kExample, "sensors.yaml");
  EXPECT_DOUBLE_EQ(c.robot.radius_m, 0.30);
  EXPECT_DOUBLE_EQ(c.lrf.mount.x, 0.20);
  EXPECT_DOUBLE_EQ(c.lrf.mount.z, 0.35);
  EXPECT_EQ(c.lrf.beams, 181);
  EXPECT_DOUBLE_EQ(c.lrf.angle_min_rad, -1.5707963);
  EXPECT_TRUE(c.has_stereo);
  EXPECT_EQ(c.stereo.width, 360);
  EXPECT_DOUBLE_EQ(c.stereo.v0_px, 24.5);
  EXPECT_DOUBLE_EQ(c.stereo.disparity_scale, 256.0);
  EXPECT_DOUBLE_EQ(c.stereo.max_disparity_px, 40.0);  // default matcher range
}

TEST(SensorConfigIoTest, ShippedSensorsYamlIsTheSimulatorsDefault) {
  const SensorConfig c = LoadSensorConfig(omninav::testing::SourcePath("data/config/sensors.yaml"));
  EXPECT_EQ(SensorConfigToYaml(c), SensorConfigToYaml(SensorConfig{}));
}

TEST(SensorConfigIoTest, RoundTripsExactly) {
  SensorConfig c;
  c.lrf.angle_increment_rad = M_PI / 360.0;
  c.lrf.beams = 361;
  c.stereo.mount.yaw = 0.123456789012345;
  const SensorConfig back = ParseSensorConfig(SensorConfigToYaml(c), "rt.yaml");
  EXPECT_EQ(back.lrf.angle_increment_rad, c.lrf.angle_increment_rad);
  EXPECT_EQ(back.lrf.beams, 361);
  EXPECT_EQ(back.stereo.mount.yaw, c.stereo.mount.yaw);
}

TEST(SensorConfigIoTest, WrongKeyIsNamedWithItsLine) {
  std::string text = kExample;
  text.replace(text.find("  focal: 60.0"), 12, "  focus: 60.0");
  try {
    ParseSensorConfig(text, "log/sensors.yaml");
    FAIL();
  } catch (const InputError& e) {
    // The missing required key is reported first, at the section.
    EXPECT_NE(std::string(e.what()).find("stereo.focal"), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), "log/sensors.yaml");
  }
  std::string extra = std::string(kExample) + "  colour: red\n";
  try {
    ParseSensorConfig(extra, "s.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 20);
    EXPECT_NE(std::string(e.what()).find("unknown key 'stereo.colour'"), std::string::npos);
  }
}

TEST(SensorConfigIoTest, ImpossibleValuesAreRejected) {
  std::string text = kExample;
  text.replace(text.find("beams: 181"), 10, "beams: 0  ");
  EXPECT_THROW(ParseSensorConfig(text, "s.yaml"), InputError);
  std::string pose = kExample;
  pose.replace(pose.find("[0.20, 0.0, 0.35, 0.0]"), 22, "[0.20, 0.0, 0.35]     ");
  EXPECT_THROW(ParseSensorConfig(pose, "s.yaml"), InputError);
}

TEST(SensorConfigIoTest, StereoSectionIsOptional) {
  std::string text = kExample;
  text = text.substr(0, text.find("stereo:"));
  const SensorConfig c = ParseSensorConfig(text, "lrf_only.yaml");
  EXPECT_FALSE(c.has_stereo);
}

}  // namespace
}  // namespace omninav::io
