#include "omninav/io/sensor_config_io.h"

#include <sstream>

#include "yaml_reader.h"

namespace omninav::io {
namespace {

// Every key of a sensors.yaml section is required: a log must say how it was recorded.
void RequireAll(const YamlMap& map, std::initializer_list<const char*> keys) {
  for (const char* k : keys) map.Require(k);
}

SensorConfig ReadSensorConfig(const YAML::Node& root, const std::string& file) {
  SensorConfig c;
  YamlMap top(root, file);
  top.Require("robot");
  top.Require("lrf");
  {
    YamlMap robot = top.Child("robot");
    RequireAll(robot, {"radius", "height"});
    robot.Get("radius", &c.robot.radius_m);
    robot.Get("height", &c.robot.height_m);
    robot.CheckRange("radius", c.robot.radius_m, 0.01, 5.0);
    robot.CheckRange("height", c.robot.height_m, 0.05, 5.0);
    robot.Finish();
  }
  {
    YamlMap lrf = top.Child("lrf");
    RequireAll(lrf, {"pose", "angle_min", "angle_increment", "beams", "range_max", "range_sigma"});
    lrf.Get("pose", &c.lrf.mount);
    lrf.Get("angle_min", &c.lrf.angle_min_rad);
    lrf.Get("angle_increment", &c.lrf.angle_increment_rad);
    lrf.Get("beams", &c.lrf.beams);
    lrf.Get("range_max", &c.lrf.range_max_m);
    lrf.Get("range_sigma", &c.lrf.range_sigma_m);
    lrf.CheckRange("angle_min", c.lrf.angle_min_rad, -2.0 * M_PI, 2.0 * M_PI);
    lrf.CheckRange("angle_increment", c.lrf.angle_increment_rad, 1e-4, M_PI);
    lrf.CheckRange("beams", c.lrf.beams, 1, 100000);
    lrf.CheckRange("range_max", c.lrf.range_max_m, 0.1, 1000.0);
    lrf.CheckRange("range_sigma", c.lrf.range_sigma_m, 0.0, 10.0);
    lrf.Finish();
  }
  c.has_stereo = top.Has("stereo");
  if (c.has_stereo) {
    YamlMap st = top.Child("stereo");
    RequireAll(st, {"pose", "width", "height", "focal", "v0", "baseline", "disparity_scale",
                    "disparity_sigma"});
    st.Get("pose", &c.stereo.mount);
    st.Get("width", &c.stereo.width);
    st.Get("height", &c.stereo.height);
    st.Get("focal", &c.stereo.focal_px);
    st.Get("v0", &c.stereo.v0_px);
    st.Get("baseline", &c.stereo.baseline_m);
    st.Get("disparity_scale", &c.stereo.disparity_scale);
    st.Get("disparity_sigma", &c.stereo.disparity_sigma_px);
    st.Get("min_disparity", &c.stereo.min_disparity_px);
    st.Get("max_disparity", &c.stereo.max_disparity_px);
    st.GetEnum("input", &c.stereo.input);
    st.CheckRange("width", c.stereo.width, 1, 100000);
    st.CheckRange("height", c.stereo.height, 1, 100000);
    st.CheckPositive("focal", c.stereo.focal_px);
    st.CheckRange("v0", c.stereo.v0_px, -1e5, 1e5);
    st.CheckPositive("baseline", c.stereo.baseline_m);
    st.CheckRange("disparity_scale", c.stereo.disparity_scale, 1.0, 65535.0);
    st.CheckRange("disparity_sigma", c.stereo.disparity_sigma_px, 0.0, 100.0);
    st.CheckPositive("min_disparity", c.stereo.min_disparity_px);
    st.CheckRange("max_disparity", c.stereo.max_disparity_px, c.stereo.min_disparity_px,
                  65535.0 / c.stereo.disparity_scale);
    st.Finish();
  }
  top.Finish();
  return c;
}

std::string Mount4(const Mount& m) {
  std::ostringstream out;
  out.precision(17);
  out << "[" << m.x << ", " << m.y << ", " << m.z << ", " << m.yaw << "]";
  return out.str();
}

}  // namespace

SensorConfig ParseSensorConfig(const std::string& yaml_text, const std::string& file_name) {
  return ReadSensorConfig(ParseYaml(yaml_text, file_name), file_name);
}

SensorConfig LoadSensorConfig(const std::string& path) {
  return ReadSensorConfig(LoadYamlFile(path), path);
}

std::string SensorConfigToYaml(const SensorConfig& c) {
  std::ostringstream out;
  out.precision(17);
  out << "# omninav log v1 sensors (docs/formats.md); SI units, radians\n"
      << "robot:\n"
      << "  radius: " << c.robot.radius_m << "\n"
      << "  height: " << c.robot.height_m << "\n"
      << "lrf:\n"
      << "  pose: " << Mount4(c.lrf.mount) << "\n"
      << "  angle_min: " << c.lrf.angle_min_rad << "\n"
      << "  angle_increment: " << c.lrf.angle_increment_rad << "\n"
      << "  beams: " << c.lrf.beams << "\n"
      << "  range_max: " << c.lrf.range_max_m << "\n"
      << "  range_sigma: " << c.lrf.range_sigma_m << "\n";
  if (c.has_stereo) {
    const StereoConfig& s = c.stereo;
    out << "stereo:\n"
        << "  pose: " << Mount4(s.mount) << "\n"
        << "  width: " << s.width << "\n"
        << "  height: " << s.height << "\n"
        << "  focal: " << s.focal_px << "\n"
        << "  v0: " << s.v0_px << "\n"
        << "  baseline: " << s.baseline_m << "\n"
        << "  disparity_scale: " << s.disparity_scale << "\n"
        << "  disparity_sigma: " << s.disparity_sigma_px << "\n"
        << "  min_disparity: " << s.min_disparity_px << "\n"
        << "  max_disparity: " << s.max_disparity_px << "\n";
    if (s.input == StereoInput::kImages) out << "  input: images\n";
  }
  return out.str();
}

}  // namespace omninav::io
