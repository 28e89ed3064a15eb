#pragma once

#include <optional>
#include <vector>

#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/egomotion/tracker.h"
#include "omninav/mapping/map_builder.h"
#include "omninav/nav/navigate.h"
#include "omninav/planning/two_arc_planner.h"

namespace omninav::nav {

// One planning cycle's outcome.
struct CycleResult {
  planning::Command command;
  bool has_path = false;
  bool unreachable = false;           // no path, or no progress, for look_around_timeout_s
  std::vector<Eigen::Vector2d> path;  // the chosen path's samples (world)
  Pose2 world_T_robot;                // the robot's estimate at the scan
  double ms = 0.0;                    // ego-motion, LRF map update and planning
};

// The robot's side of the loop (Sec. V), the same for the simulator and a real robot: sensor
// records in, a command out after each LRF scan. It keeps the map, the ego-motion and the
// plan; `truth` is used only with NavPose::kTruth (the simulator's upper bound).
class Navigator {
 public:
  Navigator(const SensorConfig& sensors, const NavOptions& options, const Pose2& world_T_start);

  void AddOdometry(const OdomRecord& odom);
  // Returns the time the map update took (ms).
  double AddStereo(const StereoRecord& frame, const std::optional<Pose2>& truth = {});
  CycleResult AddScan(const LaserRecord& scan, const std::optional<Pose2>& truth = {});

  const mapping::MapBuilder& map() const { return map_; }
  // The pose the robot believes it has now (the last scan's, moved on by odometry).
  Pose2 Estimate() const;

 private:
  SensorConfig sensors_;
  NavOptions options_;
  Pose2 start_;
  mapping::MapBuilder map_;
  egomotion::EgoMotionTracker tracker_;
  // The odometry at a scan's time: between the last two ODOM records, or a little past the
  // last one at its velocity (a scan arrives before the ODOM record after it).
  std::optional<Pose2> OdometryAt(double time_s) const;

  std::optional<Pose2> first_odom_, odom_;
  std::optional<OdomRecord> odom_last_, odom_before_;
  Pose2 estimate_, odom_at_estimate_;
  Pose2 forgotten_at_;  // where window mode last freed the map beyond its window
  double current_v_ = 0.0;
  double no_path_since_ = -1.0;
  double best_to_goal_ = 1e300, best_since_ = -1.0;
};

}  // namespace omninav::nav
