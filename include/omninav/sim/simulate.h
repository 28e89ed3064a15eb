#pragma once

#include <functional>
#include <string>

#include "omninav/core/options.h"
#include "omninav/core/sensor_config.h"
#include "omninav/sim/world.h"

namespace omninav::sim {

// What the injected faults did (SimulatorOptions::faults).
struct InjectedFaults {
  long lrf_scans_dropped = 0;          // scans not written (LRF outages)
  long stereo_frames_blacked_out = 0;  // frames written without a single match
  double stuck_wheel_s = 0.0;          // time the left wheel's encoder did not count
};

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
  InjectedFaults faults;
};

// Switches on one fault with its preset values: "lrf-dropout" (outages of 5 scans starting at
// 2% of scans), "stereo-blackout" (10 frames without a match starting at 2% of frames),
// "stuck-wheel" (the left wheel's encoder stops from 20 s for 10 s), "jitter" (LASER and
// STEREO stamps off by 10 ms, 1-sigma). False for an unknown name.
bool ApplyFaultPreset(const std::string& name, FaultOptions* faults);

// Drives the robot of `world` along its path (a unicycle under a pure-pursuit follower)
// and records a log v1 into `out_dir`: sensors.yaml, log.tsv with ODOM, LASER, STEREO and
// TRUTH records, stereo/*.png, world.yaml (a copy of the world's text, when given) and the
// ground truth truth/occupancy.pgm + .yaml. options.faults injects sensor faults (a comment
// in log.tsv names them). The directory appears only when complete.
// Throws InputError (naming the world file) when the world has no path, when the path yields
// no motion (the follower would be at its end from the start: every waypoint at the start)
// or when it cannot be completed in options.max_duration_s; IoError when writing fails (or
// `out_dir` exists and `overwrite` is false). After an exception no output is left behind.
// `progress` is called with the simulated time now and then.
SimulationResult SimulateLog(const World& world, const SensorConfig& sensors,
                             const SimulatorOptions& options, const std::string& out_dir,
                             bool overwrite, const std::string& world_text = "",
                             const std::function<void(double)>& progress = {});

}  // namespace omninav::sim
