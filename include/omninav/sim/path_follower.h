#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"

namespace omninav::sim {

// Velocity command of a unicycle.
struct Twist {
  double v_mps = 0.0;
  double omega_rps = 0.0;
};

// Pure pursuit along a polyline of waypoints, with turning on the spot when the path turns
// sharply and a speed ramp (0.5 m/s^2) so that the motion looks like a robot's. The robot
// joins the path from its start: the first segment runs from waypoint 0 to waypoint 1 and the
// follower heads for it from wherever the robot is. A single waypoint makes the segment start
// -> waypoint; a loop (a path whose last waypoint is within goal_tolerance_m of the start)
// begins at the start, so that it is driven round in full. The segments are followed in
// order, the path ends at its last waypoint only from the last segment, and the robot slows
// down for the end by the distance left along the path.
class PathFollower {
 public:
  PathFollower(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& waypoints,
               const SimulatorOptions& options);
  // The command for the current pose, or std::nullopt once the last waypoint is reached.
  std::optional<Twist> Command(const Pose2& world_T_robot, double dt_s);

 private:
  std::vector<Eigen::Vector2d> path_;  // the waypoints; first the start for a loop or one waypoint
  SimulatorOptions options_;
  size_t segment_ = 0;  // index of the segment being followed
  double v_prev_ = 0.0;
};

// Integrates a unicycle command exactly over dt (arc of constant curvature).
Pose2 IntegrateUnicycle(const Pose2& pose, const Twist& twist, double dt_s);

}  // namespace omninav::sim
