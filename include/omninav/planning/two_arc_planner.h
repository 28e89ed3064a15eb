#pragma once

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

// The best admissible path - the footprint (radius + margin) in free cells all along it -
// or std::nullopt when there is none. The distance left at a path's end is the route's
// length there when `route` is given and leads anywhere (paths ending where it has no way
// rank after every path where it has one), else the straight distance to the goal (or to its
// direction at the map's edge).
std::optional<PlannedPath> PlanTwoArcs(const ClearanceMap& map, const RouteField* route,
                                       const Pose2& world_T_robot, const Eigen::Vector2d& goal,
                                       const RobotLimits& robot,
                                       const PlannerOptions& options = {});

// How far the footprint stays free along the path and then on along its last arc, up to
// `max_m`: the distance the speed law may use.
double FreeDistance(const ClearanceMap& map, const PlannedPath& path, const RobotLimits& robot,
                    double max_m = 3.0, double step_m = 0.05);

// Adaptive speed (Sec. V): the command for the next `dt_s`.
struct SpeedInputs {
  double free_distance_m = 0.0;  // along the chosen path to its end or first blocked sample
  double curvature_per_m = 0.0;  // of the path's first arc
  double current_speed_mps = 0.0;
  double unknown_distance_m = 1e9;  // from the path to the nearest never-observed cell
  bool egomotion_doubtful = false;  // degenerate, or features and ICP disagreed
  double dt_s = 0.1;
};
struct SpeedOptions {
  double slow_near_unknown_m = 0.6;  // within this of undecided cells: half speed
  double doubtful_factor = 0.5;
};
struct Command {
  double v_mps = 0.0;
  double omega_radps = 0.0;
};
// Never faster than stopping within the free distance (v^2 <= 2 a_dec d), slower near
// undecided cells and when ego-motion is in doubt, within the speed, angular speed and
// acceleration limits; omega = v * curvature.
Command SpeedCommand(const SpeedInputs& in, const RobotLimits& robot,
                     const SpeedOptions& options = {});

}  // namespace omninav::planning
