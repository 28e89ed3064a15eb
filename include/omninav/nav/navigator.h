#pragma once

#include <optional>
#include <vector>

#include "omninav/core/options.h"
#include "omninav/core/pose_source.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/egomotion/estimator.h"
#include "omninav/egomotion/tracker.h"
#include "omninav/mapping/map_builder.h"
#include "omninav/planning/two_arc_planner.h"

namespace omninav::nav {

// Where the navigation loop takes the robot's pose from: ego-motion (the paper's default),
// odometry, or the simulator's truth (an upper bound); kSlam is offline only.
using NavPose = PoseSource;

// The robot's side: where to go, where its pose comes from, its mapping, ego-motion, planner
// and limits, and when it gives up (NavigationOptions) - nothing of a simulator.
struct NavigatorOptions : NavigationOptions {
  Eigen::Vector2d goal{0.0, 0.0};
  NavPose pose = NavPose::kEgomotion;
  MappingOptions mapping;
  planning::RobotLimits limits;
  planning::PlannerOptions planner;
  SpeedOptions speed;
  // A robot has its odometry: ego-motion fuses it (and takes it along a corridor's
  // unobservable direction) unless told otherwise.
  egomotion::EstimatorOptions egomotion = [] {
    egomotion::EstimatorOptions e;
    e.odometry = egomotion::OdometryUse::kFuse;
    return e;
  }();
  bool window_mode = false;  // NavigationOptions::keep_cells, forget_every_m
};

// One planning cycle's outcome.
struct CycleResult {
  planning::Command command;
  bool has_path = false;
  bool unreachable = false;           // no path, or no progress, for look_around_timeout_s
  std::vector<Eigen::Vector2d> path;  // the chosen path's samples (world)
  Pose2 world_T_robot;                // the robot's estimate at the scan
  // A mover's predicted footprint came within a metre of the robot's own (footprint and
  // margin) and the robot had no path or went below 90% of its top speed.
  bool slowed_by_mover = false;
  planning::PoseSpread spread;  // the pose's uncertainty the speed law allowed for
  double ms = 0.0;              // ego-motion, LRF map update and planning
};

// The robot's side of the loop (Sec. V), the same for the simulator and a real robot: sensor
// records in, a command out after each LRF scan. It keeps the map, the ego-motion and the
// plan; `truth` is used only with NavPose::kTruth (the simulator's upper bound).
class Navigator {
 public:
  Navigator(const SensorConfig& sensors, const NavigatorOptions& options,
            const Pose2& world_T_start);

  void AddOdometry(const OdomRecord& odom);
  // Returns the time the map update took (ms).
  double AddStereo(const StereoRecord& frame, const std::optional<Pose2>& truth = {});
  CycleResult AddScan(const LaserRecord& scan, const std::optional<Pose2>& truth = {});

  // A new goal (a robot takes goals one after another): the map and the pose stay, the
  // progress towards the goal starts again.
  void SetGoal(const Eigen::Vector2d& goal);
  const Eigen::Vector2d& goal() const { return options_.goal; }

  const mapping::MapBuilder& map() const { return map_; }
  // The pose the robot believes it has now (the last scan's, moved on by odometry).
  Pose2 Estimate() const;

 private:
  SensorConfig sensors_;
  NavigatorOptions options_;
  Pose2 start_;
  mapping::MapBuilder map_;
  egomotion::EgoMotionTracker tracker_;
  // The odometry at a scan's time: between the last two ODOM records, or a little past the
  // last one at its velocity (a scan arrives before the ODOM record after it).
  std::optional<Pose2> OdometryAt(double time_s) const;
  // The steps of a scan's cycle (AddScan), in order.
  // The pose at the scan from the configured source.
  void UpdatePose(const LaserRecord& scan, const std::optional<Pose2>& truth);
  // The pose's uncertainty across and along the heading (ego-motion's covariance; none for
  // odometry and truth poses), for the speed law.
  planning::PoseSpread Spread() const;
  // The scan into the map; in window mode, the map beyond the window forgotten now and then.
  void UpdateMap(const LaserRecord& scan);
  // What the planner makes of a cell of the map (unknown where neither layer observed it).
  static planning::Space SpaceOf(const mapping::OccupancyMap::Classes& k);
  // The planning window round the estimate, from the fused free-space map and the movers'
  // predicted footprints (MoverTracker::PredictedFrom), the robot's own footprint free.
  planning::FreeSpaceGrid PlanningWindow(const std::vector<mapping::MoverDisc>& movers) const;
  // A mover's predicted footprint within a metre of the robot's footprint and margin.
  bool MoverNear(const std::vector<mapping::MoverDisc>& movers) const;
  // Whether this cycle plans with the route field (PlannerOptions::route); with kWhenStuck it
  // takes over, for the rest of the goal, once the robot has made no progress or had no path
  // for route_after_s.
  bool Routing(double t);
  // No progress (by the route's length from the robot where there is a route, `lead`, else
  // the straight distance) for look_around_timeout_s, a mover near not counted: unreachable.
  bool NoProgress(double t, const std::optional<planning::RouteField::Lead>& lead);
  // The map's progress towards the goal (NavigationOptions::map_progress_radius_m): the
  // clock of NoProgress and of the look-around's timeout stands while the free area near
  // the goal reaches new highs.
  void MapProgress(double t, const planning::FreeSpaceGrid& window);
  bool MapStalled(double t) const { return t - map_since_ > options_.look_around_timeout_s; }
  // The command along `path`, or turning on the spot (towards where the route leads) without.
  planning::Command CommandFor(const std::optional<planning::PlannedPath>& path,
                               const planning::ClearanceMap& clearance,
                               const std::optional<planning::RouteField::Lead>& lead, double t,
                               CycleResult* out);

  std::optional<Pose2> first_odom_, odom_;
  std::optional<OdomRecord> odom_last_, odom_before_;
  Pose2 estimate_, odom_at_estimate_;
  Pose2 forgotten_at_;  // where window mode last freed the map beyond its window
  double current_v_ = 0.0;
  double last_scan_s_ = -1.0;  // the previous scan's time: the command's time step
  double no_path_since_ = -1.0;
  bool look_around_left_ = true;                   // the side the current look-around turns to
  std::optional<Eigen::Vector2d> look_around_at_;  // where that side was chosen
  double best_to_goal_ = 1e300, best_straight_ = 1e300, best_since_ = -1.0;
  double most_free_near_goal_m2_ = 0.0, map_since_ = -1e300;
  bool routing_ = false;  // RouteUse::kWhenStuck: the route field has taken over
};

}  // namespace omninav::nav
