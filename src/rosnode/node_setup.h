#pragma once

// Internal: what both nodes do before and around their work.

#include <ros/node_handle.h>

#include <functional>

#include "omninav/core/options.h"
#include "omninav/core/sensor_config.h"

namespace omninav::rosnode {

// The ~config (configuration YAML) and ~sensors (sensors.yaml) parameters, read as the CLI
// reads those files (the defaults when a parameter is not set).
struct NodeFiles {
  Config config;
  SensorConfig sensors;
};
NodeFiles LoadNodeFiles(const ros::NodeHandle& private_nh);

// Runs `body`; a bad file or input is one fatal log line and exit code 2 (README, "Exit
// codes"), as for the CLI.
int RunGuarded(const char* node, const std::function<void()>& body);

}  // namespace omninav::rosnode
