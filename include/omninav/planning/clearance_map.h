#pragma once

#include <vector>

#include <Eigen/Core>

#include "omninav/planning/free_space_grid.h"

namespace omninav::planning {

// Two-pass chamfer distance (weights 3 orthogonal, 4 diagonal: within 6% of the Euclidean), in
// cells, from every cell of a w x h grid (row-major) to the nearest where `source` is true; with
// `border_is_source`, the grid's outside counts as a source one step past the border.
std::vector<float> ChamferDistance(const std::vector<char>& source, int w, int h,
                                   bool border_is_source);

// Distances over a free-space window: for every cell, how far the nearest cell that is not free
// is, and how far the nearest never-observed one is (chamfer distances, world metres). Cells
// outside the map count as never observed.
class ClearanceMap {
 public:
  explicit ClearanceMap(const FreeSpaceGrid& free_space);

  // Distance from a world point to the nearest non-free cell (0 inside one or off the map).
  double Clearance(const Eigen::Vector2d& world_xy) const;
  // Distance to the nearest never-observed cell (or the map's edge).
  double ToUnknown(const Eigen::Vector2d& world_xy) const;
  bool Inside(const Eigen::Vector2d& world_xy) const;
  const FreeSpaceGrid& map() const { return map_; }

 private:
  double Lookup(const std::vector<float>& field, const Eigen::Vector2d& p) const;
  FreeSpaceGrid map_;
  std::vector<float> clearance_m_;  // row-major from the bottom row (cell(ix, iy))
  std::vector<float> unknown_m_;
};

}  // namespace omninav::planning
