#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "omninav/planning/free_space_grid.h"

namespace omninav::planning {

// What a route pays (planning.planner: unknown_cost, near_cost; the band is its
// clearance_cap_m): a cell nearer than `need_m` to one that is not free (occupied, or observed
// and undecided) is impassable (the footprint and its margin: the configuration space); a
// passable cell costs its step length, times `unknown_cost` when it was never observed, and
// times 1 + near_cost at the footprint's edge, falling linearly to 1 at `near_band_m` beyond it
// (the way keeps off the obstacles, as the arcs' clearance term wants).
struct RouteCosts {
  double need_m = 0.4;
  double unknown_cost = 2.0;
  double undecided_cost = 4.0;
  double near_cost = 1.0;
  double near_band_m = 0.5;
};

// The cost of the cheapest known way from every cell of the planning window to the goal
// (Dijkstra from the goal over the 8-connected cells, in metres as RouteCosts prices them),
// for the two-arc planner's end cost: the route goes round known obstacles and on into
// unexplored space. A goal outside the window is reached through the window's border, each
// border cell priced by its straight distance to the goal (what lies beyond is not known to
// the planner).
class RouteField {
 public:
  RouteField(const FreeSpaceGrid& window, const Eigen::Vector2d& goal, const RouteCosts& costs);

  // The route's length from `world_xy` to the goal; +infinity where no passable way leads
  // there (or outside the window).
  double Cost(const Eigen::Vector2d& world_xy) const;
  // Whether any cell has a way to the goal.
  bool reaches() const { return reaches_; }
  // Where the route leads from `from`: the bearing (world, rad) of the point `radius_m` away
  // down the field from there, and the route's cost from `from` (when `from` lies within an
  // obstacle's footprint, by the cheapest way in within `radius_m`); std::nullopt without a
  // way.
  struct Lead {
    double bearing_rad = 0.0;
    double cost_m = 0.0;
  };
  std::optional<Lead> LeadFrom(const Eigen::Vector2d& from, double radius_m) const;

 private:
  FreeSpaceGrid grid_;         // the window's geometry (no cells)
  std::vector<float> cost_m_;  // row-major from the bottom row
  bool reaches_ = false;
};

}  // namespace omninav::planning
