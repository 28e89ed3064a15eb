#include "omninav/nav/navigator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "omninav/planning/clearance_map.h"

namespace omninav::nav {
namespace {

// Sets the grid's cells whose centres lie within radius_m of center.
void FillDisc(planning::FreeSpaceGrid* grid, const Eigen::Vector2d& center, double radius_m,
              planning::Space value) {
  const double res = grid->resolution_m;
  const int cx = static_cast<int>(std::floor((center.x() - grid->origin.x()) / res));
  const int cy = static_cast<int>(std::floor((center.y() - grid->origin.y()) / res));
  const int r = static_cast<int>(radius_m / res) + 1;
  for (int iy = std::max(0, cy - r); iy <= std::min(grid->height - 1, cy + r); ++iy) {
    for (int ix = std::max(0, cx - r); ix <= std::min(grid->width - 1, cx + r); ++ix) {
      if ((grid->Center(ix, iy) - center).norm() <= radius_m) grid->cell(ix, iy) = value;
    }
  }
}

}  // namespace

Navigator::Navigator(const SensorConfig& sensors, const NavigatorOptions& options,
                     const Pose2& world_T_start)
    : sensors_(sensors),
      options_(options),
      start_(world_T_start),
      map_(options.mapping, sensors),
      tracker_(sensors.lrf, options.egomotion, world_T_start),
      estimate_(world_T_start),
      forgotten_at_(world_T_start) {
  if (options.pose == NavPose::kSlam) {
    throw std::invalid_argument("navigation takes no slam poses: the pose graph is offline");
  }
}

void Navigator::AddOdometry(const OdomRecord& odom) {
  if (!first_odom_) {
    first_odom_ = odom.odom_T_robot;
    odom_at_estimate_ = odom.odom_T_robot;
  }
  odom_ = odom.odom_T_robot;
  odom_before_ = odom_last_;
  odom_last_ = odom;
}

std::optional<Pose2> Navigator::OdometryAt(double time_s) const {
  constexpr double kMaxExtrapolationS = 0.1;
  if (!odom_last_ || !odom_before_) return odom_;
  const double span = odom_last_->time_s - odom_before_->time_s;
  if (span <= 0.0 || time_s < odom_before_->time_s) return odom_;
  const double dt = std::min(time_s - odom_before_->time_s, span + kMaxExtrapolationS);
  return Interpolate(odom_before_->odom_T_robot, odom_last_->odom_T_robot, dt / span);
}

Pose2 Navigator::Estimate() const {
  if (!odom_) return estimate_;
  return estimate_ * Between(odom_at_estimate_, *odom_);
}

double Navigator::AddStereo(const StereoRecord& frame, const std::optional<Pose2>& truth) {
  const auto t0 = std::chrono::steady_clock::now();
  const Pose2 at = options_.pose == NavPose::kTruth && truth ? *truth : Estimate();
  map_.InsertStereo(frame.disparity, at, frame.time_s);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

CycleResult Navigator::AddScan(const LaserRecord& scan, const std::optional<Pose2>& truth) {
  const auto t0 = std::chrono::steady_clock::now();
  CycleResult out;
  UpdatePose(scan, truth);
  UpdateMap(scan);
  const std::vector<mapping::MoverDisc> movers = map_.movers().PredictedFrom(scan.time_s);
  const planning::ClearanceMap clearance(PlanningWindow(movers));
  MapProgress(scan.time_s, clearance.map());
  std::optional<planning::RouteField> route;
  if (Routing(scan.time_s)) {
    route.emplace(clearance.map(), options_.goal,
                  planning::RouteCostsOf(options_.limits, options_.planner));
  }
  const planning::RouteField* field = route && route->reaches() ? &*route : nullptr;
  out.spread = Spread();
  const auto path =
      planning::PlanTwoArcs(clearance, field, estimate_, options_.goal, options_.limits,
                            options_.planner, out.spread, options_.speed.sigma_k);
  const double need = options_.limits.radius_m + options_.limits.margin_m;
  const auto lead = field ? field->LeadFrom(estimate_.translation(), need) : std::nullopt;
  // Waiting for people is no lack of progress: the rule's clocks stand while a mover is near.
  const bool mover_near = MoverNear(movers);
  if (mover_near) {
    best_since_ = scan.time_s;
    if (no_path_since_ >= 0.0) no_path_since_ = scan.time_s;
  }
  out.unreachable = NoProgress(scan.time_s, lead);
  out.command = CommandFor(path, clearance, lead, scan.time_s, &out);
  out.slowed_by_mover =
      mover_near && (!out.has_path || out.command.v_mps < 0.9 * options_.limits.max_speed_mps);
  current_v_ = out.command.v_mps;
  last_scan_s_ = scan.time_s;
  out.world_T_robot = estimate_;
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void Navigator::UpdatePose(const LaserRecord& scan, const std::optional<Pose2>& truth) {
  const std::optional<Pose2> odom_at_scan = OdometryAt(scan.time_s);
  // Ego-motion matches the static world: the returns on the movers tracked so far are left
  // out, where they are predicted from the pose odometry gives.
  const Pose2 guess =
      odom_at_scan ? estimate_ * Between(odom_at_estimate_, *odom_at_scan) : estimate_;
  tracker_.AddScan(map_.movers().WithoutMovers(scan, guess), odom_at_scan);
  switch (options_.pose) {
    case NavPose::kEgomotion:
      estimate_ = tracker_.world_T_robot();
      break;
    case NavPose::kOdometry:
      estimate_ =
          odom_at_scan && first_odom_ ? start_ * Between(*first_odom_, *odom_at_scan) : start_;
      break;
    case NavPose::kTruth:
      estimate_ = truth.value_or(estimate_);
      break;
    case NavPose::kSlam:  // refused by the constructor
      break;
  }
  if (odom_at_scan) odom_at_estimate_ = *odom_at_scan;
}

planning::PoseSpread Navigator::Spread() const {
  planning::PoseSpread spread;
  if (options_.pose != NavPose::kEgomotion) return spread;  // odometry and truth: taken as exact
  const Eigen::Matrix3d P = tracker_.covariance();
  const Eigen::Vector2d along(std::cos(estimate_.theta), std::sin(estimate_.theta));
  const Eigen::Vector2d across(-along.y(), along.x());
  const Eigen::Matrix2d Pxy = P.topLeftCorner<2, 2>();
  spread.lateral_sigma_m = std::sqrt(std::max(0.0, across.dot(Pxy * across)));
  spread.along_sigma_m = std::sqrt(std::max(0.0, along.dot(Pxy * along)));
  spread.heading_sigma_rad = std::sqrt(std::max(0.0, P(2, 2)));
  return spread;
}

void Navigator::UpdateMap(const LaserRecord& scan) {
  map_.InsertScan(scan, estimate_);
  if (options_.window_mode &&
      (estimate_.translation() - forgotten_at_.translation()).norm() >= options_.forget_every_m) {
    map_.ForgetOutside(mapping::WindowAround(estimate_.translation(), options_.keep_cells,
                                             options_.mapping.grid.resolution_m));
    forgotten_at_ = estimate_;
  }
}

planning::Space Navigator::SpaceOf(const mapping::OccupancyMap::Classes& k) {
  if (!k.observed) return planning::Space::kUnknown;
  if (k.free) return planning::Space::kFree;
  const bool obstacle =
      k.lrf == mapping::CellClass::kObstacle || k.stereo == mapping::CellClass::kObstacle;
  return obstacle ? planning::Space::kOccupied : planning::Space::kUndecided;
}

planning::FreeSpaceGrid Navigator::PlanningWindow(
    const std::vector<mapping::MoverDisc>& movers) const {
  const mapping::CellBox box = map_.Window(estimate_);
  const double res = options_.mapping.grid.resolution_m;
  planning::FreeSpaceGrid grid(box.width(), box.height(), res,
                               Eigen::Vector2d(box.min.x * res, box.min.y * res),
                               planning::Space::kUnknown);
  map_.ForEachObserved(box,
                       [&](const mapping::CellIndex& c, const mapping::OccupancyMap::Classes& k) {
                         grid.cell(c.x - box.min.x, c.y - box.min.y) = SpaceOf(k);
                       });
  // The robot stands on its own footprint: free, whatever the map says of it (the sensors do
  // not see under the robot, or right behind it) - else no path could start.
  const double own = options_.limits.radius_m + options_.limits.margin_m + 0.05;
  FillDisc(&grid, estimate_.translation(), own, planning::Space::kFree);
  // Movers (issue 17): occupied where each is and, for those tracked as moving, where it
  // will be over the next MoverOptions::predict_s (the static layers do not hold them); one
  // that reaches into the robot's own footprint keeps it from starting any path.
  for (const mapping::MoverDisc& d : movers) {
    FillDisc(&grid, d.center, d.radius_m, planning::Space::kOccupied);
  }
  return grid;
}

bool Navigator::MoverNear(const std::vector<mapping::MoverDisc>& movers) const {
  const double own = options_.limits.radius_m + options_.limits.margin_m + 1.0;
  for (const mapping::MoverDisc& d : movers) {
    if ((d.center - estimate_.translation()).norm() <= own + d.radius_m) return true;
  }
  return false;
}

bool Navigator::Routing(double t) {
  switch (options_.planner.route) {
    case RouteUse::kOff:
      return false;
    case RouteUse::kAlways:
      return true;
    case RouteUse::kWhenStuck:
      break;
  }
  if (routing_) return true;
  const double stuck_for = std::max(best_since_ < 0.0 ? 0.0 : t - best_since_,
                                    no_path_since_ < 0.0 ? 0.0 : t - no_path_since_);
  if (stuck_for <= options_.planner.route_after_s) return false;
  // From now on (until the next goal) the route leads; progress is measured afresh.
  routing_ = true;
  best_to_goal_ = best_straight_ = 1e300;
  best_since_ = -1.0;
  no_path_since_ = -1.0;
  return true;
}

bool Navigator::NoProgress(double t, const std::optional<planning::RouteField::Lead>& lead) {
  // With a route, getting 0.1 m nearer by either measure is progress: the route's cost from
  // a place rises as the map shows its unknown cells to be walls.
  const double straight = (estimate_.translation() - options_.goal).norm();
  const double to_goal = lead ? lead->cost_m : straight;
  if (best_since_ < 0 || to_goal < best_to_goal_ - 0.1 || straight < best_straight_ - 0.1) {
    best_to_goal_ = std::min(best_to_goal_, to_goal);
    best_straight_ = std::min(best_straight_, straight);
    best_since_ = t;
  }
  return t - best_since_ > options_.look_around_timeout_s && MapStalled(t);
}

void Navigator::MapProgress(double t, const planning::FreeSpaceGrid& window) {
  const double r = options_.map_progress_radius_m, res = window.resolution_m;
  const Eigen::Vector2d& goal = options_.goal;
  const int x0 = static_cast<int>(std::floor((goal.x() - r - window.origin.x()) / res));
  const int y0 = static_cast<int>(std::floor((goal.y() - r - window.origin.y()) / res));
  const int n = static_cast<int>(std::ceil(2.0 * r / res)) + 1;
  int free = 0;
  for (int iy = std::max(0, y0); iy < std::min(window.height, y0 + n); ++iy) {
    for (int ix = std::max(0, x0); ix < std::min(window.width, x0 + n); ++ix) {
      free += window.cell(ix, iy) == planning::Space::kFree &&
              (window.Center(ix, iy) - goal).norm() <= r;
    }
  }
  const double area = free * res * res;
  if (area >= most_free_near_goal_m2_ + options_.map_progress_m2) {
    most_free_near_goal_m2_ = area;
    map_since_ = t;
  }
}

planning::Command Navigator::CommandFor(const std::optional<planning::PlannedPath>& path,
                                        const planning::ClearanceMap& clearance,
                                        const std::optional<planning::RouteField::Lead>& lead,
                                        double t, CycleResult* out) {
  if (!path) {
    // No admissible path: stop and look around, turning towards where the route leads when
    // the look-around starts away from where the last one did (else to the same side as that
    // one; to the left without a route); unreachable after look_around_timeout_s.
    if (no_path_since_ < 0) {
      no_path_since_ = t;
      const double need = options_.limits.radius_m + options_.limits.margin_m;
      if (!lead) {
        look_around_left_ = true;
      } else if (!look_around_at_ || (*look_around_at_ - estimate_.translation()).norm() > need) {
        look_around_left_ = NormalizeAngle(lead->bearing_rad - estimate_.theta) >= 0.0;
        look_around_at_ = estimate_.translation();
      }
    }
    if (t - no_path_since_ > options_.look_around_timeout_s && MapStalled(t)) {
      out->unreachable = true;
    }
    return {0.0, (look_around_left_ ? 1.0 : -1.0) * options_.look_around_rate_radps};
  }
  no_path_since_ = -1.0;
  planning::SpeedInputs in;
  in.spread = out->spread;
  in.free_distance_m =
      planning::FreeDistance(clearance, *path, options_.limits, in.spread, options_.speed.sigma_k);
  in.curvature_per_m = path->first.curvature_per_m;
  in.current_speed_mps = current_v_;
  for (const Pose2& p : path->samples) {
    in.unknown_distance_m = std::min(in.unknown_distance_m, clearance.ToUnknown(p.translation()));
    out->path.push_back(p.translation());
  }
  // The time since the last command (the first has none: no acceleration yet).
  in.dt_s = last_scan_s_ < 0.0 ? 0.0 : std::clamp(t - last_scan_s_, 0.0, 1.0);
  out->has_path = true;
  return planning::SpeedCommand(in, options_.limits, options_.speed);
}

void Navigator::SetGoal(const Eigen::Vector2d& goal) {
  options_.goal = goal;
  routing_ = false;
  best_to_goal_ = best_straight_ = 1e300;
  best_since_ = -1.0;
  no_path_since_ = -1.0;
  most_free_near_goal_m2_ = 0.0;
  map_since_ = -1e300;
}

}  // namespace omninav::nav
