#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omninav/core/options.h"

namespace omninav::pipeline {

struct SimulateRunOptions {
  std::string config_path;   // the configuration (simulator section); empty: the defaults
  std::string sensors_path;  // sensors.yaml to simulate; empty: the built-in sensors
  // Over the configuration's simulator section when given.
  std::optional<uint64_t> seed;
  std::optional<StereoInput> stereo;
  bool no_noise = false;            // exact sensors and odometry
  std::vector<std::string> faults;  // presets (sim::ApplyFaultPreset), applied in order
  bool force = false;               // replace the output directory
  // With the simulated time; may throw (Interrupted) to stop: nothing is then written.
  std::function<void(double)> progress;
};

// `omninav simulate`: a log v1 recorded from the world file, with its truth and a preview
// picture (truth/preview.png), all or nothing. Returns the summary to print.
std::string SimulateWorld(const std::string& world_path, const std::string& out,
                          const SimulateRunOptions& options);

}  // namespace omninav::pipeline
