// libFuzzer target: log v1 record lines and the live protocol (STEREO inline base64 PNGs)
// through io::LiveInput, with the default sensors. Anything but InputError is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "omninav/core/errors.h"
#include "omninav/io/live_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  omninav::SensorConfig sensors;
  omninav::io::LiveInput live(in, sensors, "/nonexistent-fuzz-dir", "fuzz");
  try {
    while (live.Next()) {
    }
  } catch (const omninav::InputError&) {
  }
  return 0;
}
