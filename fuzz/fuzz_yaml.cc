// libFuzzer target: sensors.yaml, configuration YAML and world YAML parsing; the first byte
// picks the parser. Anything but InputError is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "omninav/core/errors.h"
#include "omninav/io/config_io.h"
#include "omninav/io/sensor_config_io.h"
#include "omninav/sim/world_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        omninav::io::ParseSensorConfig(text, "fuzz.yaml");
        break;
      case 1:
        omninav::io::ParseConfig(text, "fuzz.yaml");
        break;
      default:
        omninav::sim::ParseWorld(text, "fuzz.yaml");
        break;
    }
  } catch (const omninav::InputError&) {
  }
  return 0;
}
