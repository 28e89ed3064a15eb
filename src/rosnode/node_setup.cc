#include "node_setup.h"

#include <ros/console.h>

#include <string>

#include "omninav/core/errors.h"
#include "omninav/io/config_io.h"
#include "omninav/io/sensor_config_io.h"

namespace omninav::rosnode {

NodeFiles LoadNodeFiles(const ros::NodeHandle& private_nh) {
  std::string config_path, sensors_path;
  private_nh.param<std::string>("config", config_path, "");
  private_nh.param<std::string>("sensors", sensors_path, "");
  NodeFiles files;
  if (!config_path.empty()) files.config = io::LoadConfig(config_path);
  if (!sensors_path.empty()) files.sensors = io::LoadSensorConfig(sensors_path);
  return files;
}

int RunGuarded(const char* node, const std::function<void()>& body) {
  try {
    body();
  } catch (const InputError& e) {
    ROS_FATAL("%s: %s", node, e.what());
    return 2;
  } catch (const IoError& e) {
    ROS_FATAL("%s: %s", node, e.what());
    return 2;
  }
  return 0;
}

}  // namespace omninav::rosnode
