#pragma once

#include <functional>
#include <string>

#include "omninav/core/pose2.h"
#include "omninav/core/sensor_config.h"
#include "omninav/io/live_input.h"
#include "omninav/nav/navigate.h"
#include "omninav/nav/navigator.h"

namespace omninav::pipeline {

// What a live run did.
struct LiveSummary {
  long cycles = 0;
  bool unreachable = false;  // the navigator said so at least once
  Pose2 end;                 // the robot's last estimate
  double to_goal_m = 0.0;
  long movers = 0;                  // tracks confirmed as moving (mapping::MoverTracker)
  long cycles_slowed_by_mover = 0;  // nav::CycleResult::slowed_by_mover
};

// `omninav navigate --input`: every record of `input` into a Navigator started at `start`,
// and after each LRF scan its command handed to `emit` (with the scan's time). `check` is
// called before each record and may throw (Interrupted). Throws what the input throws.
LiveSummary NavigateLive(io::LiveInput& input, const SensorConfig& sensors,
                         const nav::NavigatorOptions& options, const Pose2& start,
                         const std::function<void(double, const planning::Command&)>& emit,
                         const std::function<void()>& check);

// The median cycle time of a simulated run (ms; 0 without cycles).
double MedianCycleMs(const nav::NavResult& result);

// `navigate --report`: the run as JSON (world, seed, pose source, visibility, goal,
// outcome, time, path length, minimum clearance, final position, cycles, median cycle).
std::string NavigateReport(const std::string& world, uint64_t seed, const nav::NavOptions& options,
                           const nav::NavResult& result);

}  // namespace omninav::pipeline
