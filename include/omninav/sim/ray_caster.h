#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "omninav/sim/world.h"

namespace omninav::sim {

// Exact ray casting against a world of vertical prisms and the floor.
//
// Every object is a vertical prism, so a ray in the vertical plane of a bearing meets an
// object exactly where its horizontal projection crosses the object's footprint at a
// height inside [z_min, z_max]. Casting therefore works per bearing: the footprint
// crossings along the bearing are found once (ColumnCrossings), and then any number of
// slanted lines of sight in that plane (one per image row) are resolved against them.
class RayCaster {
 public:
  // The world's objects and its walkers (cylinders, at their places at time 0).
  explicit RayCaster(const World& world);

  // Moves the walkers to where they are at time t.
  void SetTime(double t);

  // Where a horizontal ray crosses one object's footprint: along-ray distances.
  struct Crossing {
    double t_in = 0.0;
    double t_out = 0.0;
    int object = -1;
  };

  struct Hit {
    double rho_m = 0.0;  // horizontal distance from the origin
    double z_m = 0.0;
    int object = -1;  // -1 for the floor
    bool textured = true;
  };

  // Footprint crossings of the ray from `origin` along unit direction `dir`, sorted by
  // t_in; t_in is clamped at 0 when the origin lies inside a footprint.
  void ColumnCrossings(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                       std::vector<Crossing>* crossings) const;

  // The first surface met by the line of sight z(rho) = z0 + slope * rho, rho in
  // (0, max_rho], against the crossings of its bearing and, when `with_floor`, the floor.
  std::optional<Hit> FirstHit(const std::vector<Crossing>& crossings, double z0, double slope,
                              double max_rho, bool with_floor) const;

  // Whether the segment from (0, z0) to (rho_end, z_end) in the bearing's plane passes
  // through an object before reaching its end (the last `eps_m` are not checked, so the
  // surface the point lies on does not hide it).
  bool Occluded(const std::vector<Crossing>& crossings, double z0, double rho_end, double z_end,
                double eps_m = 1e-3) const;

  // Convenience: a single horizontal ray at height z (the LRF).
  std::optional<double> CastHorizontal(const Eigen::Vector2d& origin, double bearing_rad,
                                       double z_m, double max_range_m) const;

  // Whether the floor at a point has texture (not in a `textured: false` floor region).
  bool FloorTextured(const Eigen::Vector2d& p) const;

  // Unsigned distance from a point to the nearest surface (objects and floor), in metres.
  double DistanceToSurface(const Eigen::Vector3d& p) const;

  // The world, its walkers among the objects (after the world's own, in order).
  const World& world() const { return world_; }

 private:
  World world_;
  size_t first_walker_ = 0;  // world_.objects index of walkers[0]
};

}  // namespace omninav::sim
