#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/enum_names.h"
#include "omninav/core/options.h"
#include "omninav/core/sensor_config.h"
#include "omninav/mapping/map_builder.h"
#include "omninav/nav/navigator.h"
#include "omninav/sim/world.h"

namespace omninav::nav {

// What one planning cycle saw and chose, for a live view.
struct CycleView {
  const mapping::MapBuilder* map = nullptr;
  mapping::CellBox window;
  Pose2 world_T_robot;                // the robot's own estimate
  std::vector<Eigen::Vector2d> path;  // the chosen path (empty: none)
  Eigen::Vector2d goal{0.0, 0.0};
  double v_mps = 0.0, omega_radps = 0.0, time_s = 0.0;
};

// The simulated closed loop's settings: the robot's (NavigatorOptions) and the simulator's.
struct NavOptions : NavigatorOptions {
  uint64_t seed = 1;
  SimulatorOptions simulator;  // sensor rates, noise, odometry drift
  double time_limit_s = 180.0;
  bool realtime = false;   // pace the simulation to the wall clock (for watching --view)
  std::string record_dir;  // when set, the run is written as a log v1 there
  bool overwrite = false;
  // After each planning cycle (one per LRF scan): may throw Interrupted.
  std::function<void(double)> progress;
  std::function<void(const CycleView&)> on_cycle;  // after each planning cycle
};

// The navigation options a configuration gives (its mapping, egomotion.local_map, planning
// and simulator sections); the rest keep their defaults.
NavOptions NavOptionsFrom(const Config& config);

// How a run ended (none: still running).
enum class NavOutcome { kNone, kReached, kCollision, kTimeout, kUnreachable };

struct NavResult {
  NavOutcome outcome = NavOutcome::kNone;
  double time_s = 0.0;
  double path_length_m = 0.0;
  double min_clearance_m = 1e9;  // footprint to the nearest object below the robot's height
  std::optional<double> min_walker_clearance_m;  // ... and to the nearest walker (none: no walkers)
  Eigen::Vector2d final_xy{0.0, 0.0};
  long cycles = 0;
  long cycles_slowed_by_mover = 0;   // CycleResult::slowed_by_mover
  long movers = 0;                   // tracks confirmed as moving (mapping::MoverTracker)
  double max_lateral_sigma_m = 0.0;  // the largest lateral pose sigma the speed law allowed for
  std::vector<double> cycle_ms;      // LRF map update + ego-motion + planning, per LRF scan
  std::vector<double> stereo_ms;     // stereo map update, per frame
  // One full cycle: an LRF cycle plus the stereo updates since the previous one (at equal
  // rates, one frame): what the loop must keep below the sensors' period.
  std::vector<double> full_cycle_ms;
};

// The distance from a point to the nearest object the robot could hit (any part below its
// height), in the plane: objects entirely above the robot do not count.
double DistanceToObstacles(const sim::World& world, const Eigen::Vector2d& xy,
                           double robot_height_m);

// Runs the robot in the simulated world under the planner until the goal (within
// goal_tolerance_m of the truth), a collision (the footprint meets an object below the
// robot's height), no path for look_around_timeout_s, or the time limit.
NavResult Navigate(const sim::World& world, const SensorConfig& sensors, const NavOptions& options);

}  // namespace omninav::nav

namespace omninav {
// reached, collision, timeout, unreachable (the report's and the summary's words).
template <>
const EnumNames<nav::NavOutcome>& NamesOf();
}  // namespace omninav
