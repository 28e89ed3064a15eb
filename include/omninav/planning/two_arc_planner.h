#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"
#include "omninav/planning/clearance_map.h"
#include "omninav/planning/route_field.h"

namespace omninav::planning {

// RobotLimits and PlannerOptions: core/options.h (configuration `planning`).
using omninav::PlannerOptions;
using omninav::RobotLimits;
using omninav::SpeedOptions;

struct Arc {
  double curvature_per_m = 0.0;  // positive: to the left
  double length_m = 0.0;
};

struct PlannedPath {
  Arc first, second;
  std::vector<Pose2> samples;  // world poses every sample_step_m, from the start
  double length_m = 0.0;
  double clearance_m = 0.0;  // smallest clearance of the footprint's centre along the path
  double cost = 0.0;
  Eigen::Vector2d subgoal{0.0, 0.0};  // the goal, or its direction at the map's edge
};

// What a route pays for this robot and planner (the footprint and margin, the costs).
RouteCosts RouteCostsOf(const RobotLimits& robot, const PlannerOptions& options);

// The poses along two arcs from `start`, every `step_m` (start included).
std::vector<Pose2> SampleArcs(const Pose2& start, const Arc& first, const Arc& second,
                              double step_m);

// The goal if it lies inside the map, else the point towards it where the straight line
// from the robot leaves the map (less a margin).
Eigen::Vector2d Subgoal(const ClearanceMap& map, const Pose2& world_T_robot,
                        const Eigen::Vector2d& goal, double margin_m);

// How uncertain the robot's pose is (from ego-motion's covariance; zero for poses taken as
// exact): standard deviations across and along the robot's heading, and of the heading.
struct PoseSpread {
  double lateral_sigma_m = 0.0;
  double along_sigma_m = 0.0;
  double heading_sigma_rad = 0.0;
  // Across the path `s_m` ahead: the position's and the heading's share.
  double LateralAt(double s_m) const {
    return std::hypot(lateral_sigma_m, s_m * heading_sigma_rad);
  }
};

// The footprint checked `s_m` along a path: the radius and the margin, which is the allowance
// for the pose's uncertainty - where sigma_k times the lateral spread there exceeds it, that.
double FootprintAt(const RobotLimits& robot, const PoseSpread& spread, double sigma_k, double s_m);

// The best admissible path - the footprint (FootprintAt) in free cells all along it - or
// std::nullopt when there is none. The distance left at a path's end is the route's length
// there when `route` is given and leads anywhere (paths ending where it has no way rank after
// every path where it has one), else the straight distance to the goal (or to its direction
// at the map's edge).
std::optional<PlannedPath> PlanTwoArcs(const ClearanceMap& map, const RouteField* route,
                                       const Pose2& world_T_robot, const Eigen::Vector2d& goal,
                                       const RobotLimits& robot, const PlannerOptions& options = {},
                                       const PoseSpread& spread = {}, double sigma_k = 0.0);

// How far the footprint (FootprintAt, the same as PlanTwoArcs checks) stays free along the
// path and then on along its last arc, up to `max_m`: the distance the speed law may use.
double FreeDistance(const ClearanceMap& map, const PlannedPath& path, const RobotLimits& robot,
                    const PoseSpread& spread = {}, double sigma_k = 0.0, double max_m = 3.0,
                    double step_m = 0.05);

// Adaptive speed (Sec. V): the command for the next `dt_s`.
struct SpeedInputs {
  double free_distance_m = 0.0;  // FreeDistance, with the grown footprint
  double curvature_per_m = 0.0;  // of the path's first arc
  double current_speed_mps = 0.0;
  double unknown_distance_m = 1e9;  // from the path to the nearest never-observed cell
  PoseSpread spread;                // the along-track share shortens the free distance
  double dt_s = 0.1;
};
struct Command {
  double v_mps = 0.0;
  double omega_radps = 0.0;
};
// The largest speed that stops, after options.latency_s at that speed and braking at
// max_decel_mps2, within the free distance less sigma_k along-track sigmas (v L + v^2 / 2a
// <= d); slower near never-observed cells; within the speed, angular speed and acceleration
// limits; omega = v * curvature.
Command SpeedCommand(const SpeedInputs& in, const RobotLimits& robot,
                     const SpeedOptions& options = {});

}  // namespace omninav::planning
