#pragma once

#include <string>

#include "omninav/core/sensor_config.h"

namespace omninav::io {

// sensors.yaml of a log v1 (docs/formats.md). Every key of the three sections is
// required; an unknown or missing key, a wrong type or an impossible value throws
// InputError naming the key, the file and the line.
SensorConfig LoadSensorConfig(const std::string& path);
SensorConfig ParseSensorConfig(const std::string& yaml_text, const std::string& file_name);

// The YAML text of `config`, which ParseSensorConfig reads back exactly.
std::string SensorConfigToYaml(const SensorConfig& config);

}  // namespace omninav::io
