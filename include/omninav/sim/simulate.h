#pragma once

#include <functional>
#include <string>

#include "omninav/core/options.h"
#include "omninav/core/sensor_config.h"
#include "omninav/sim/world.h"

namespace omninav::sim {

struct SimulationResult {
  double duration_s = 0.0;
  double path_length_m = 0.0;     // distance the true robot travelled
  double odometry_error_m = 0.0;  // final dead-reckoning position error
  double odometry_heading_error_rad = 0.0;
  long odom_records = 0;
  long laser_records = 0;
  long stereo_records = 0;
  long truth_records = 0;
  double stereo_match_share = 0.0;  // matched pixels over all pixels
};

// Drives the robot of `world` along its path (a unicycle under a pure-pursuit follower)
// and records a log v1 into `out_dir`: sensors.yaml, log.tsv with ODOM, LASER, STEREO and
// TRUTH records, stereo/*.png, world.yaml (a copy of the world's text, when given) and the
// ground truth truth/occupancy.pgm + .yaml. The directory appears only when complete.
// Throws InputError when the world has no path or the path cannot be completed in
// options.max_duration_s, and IoError when writing fails (or `out_dir` exists and
// `overwrite` is false). `progress` is called with the simulated time now and then.
SimulationResult SimulateLog(const World& world, const SensorConfig& sensors,
                             const SimulatorOptions& options, const std::string& out_dir,
                             bool overwrite, const std::string& world_text = "",
                             const std::function<void(double)>& progress = {});

}  // namespace omninav::sim
