#pragma once

#include <vector>

#include <Eigen/Core>

#include "omninav/planning/free_space_grid.h"

namespace omninav::planning {

// Distances over a free-space window: for every cell, how far the nearest cell that is not free is,
// how far the nearest never-observed one is, and how far the nearest observed one that is not
// free (occupied or undecided) is. Two-pass chamfer distances (3-4 weights, within 6%
// of the Euclidean), world metres. Cells outside the map count as never observed.
class ClearanceMap {
 public:
  explicit ClearanceMap(const FreeSpaceGrid& free_space);

  // Distance from a world point to the nearest non-free cell (0 inside one or off the map).
  double Clearance(const Eigen::Vector2d& world_xy) const;
  // Distance to the nearest never-observed cell (or the map's edge).
  double ToUnknown(const Eigen::Vector2d& world_xy) const;
  bool Inside(const Eigen::Vector2d& world_xy) const;
  // Distance from cell (ix, iy) to the nearest observed cell that is not free (the window's
  // edge does not count; very large when there is none).
  double ToOccupied(int ix, int iy) const {
    return occupied_m_[static_cast<size_t>(iy) * map_.width + ix];
  }

  const FreeSpaceGrid& map() const { return map_; }

 private:
  double Lookup(const std::vector<float>& field, const Eigen::Vector2d& p) const;
  FreeSpaceGrid map_;
  std::vector<float> clearance_m_;  // row-major from the bottom row (cell(ix, iy))
  std::vector<float> unknown_m_;
  std::vector<float> occupied_m_;
};

}  // namespace omninav::planning
