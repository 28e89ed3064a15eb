#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace omninav::planning {

// What the planner knows of a cell: never observed, free, an obstacle of either sensor, or
// observed and undecided (neither free nor an obstacle: a region only the stereo has seen for
// fewer frames than its observation threshold). The arcs need free cells; the route field
// prices the last two apart.
enum class Space : uint8_t { kUnknown, kFree, kOccupied, kUndecided };

// The free-space window the planner works on (the navigator fills it from the map): cells
// row-major from the bottom row, the lower-left corner of cell (0, 0) at `origin`.
struct FreeSpaceGrid {
  int width = 0;
  int height = 0;
  double resolution_m = 0.05;
  Eigen::Vector2d origin{0.0, 0.0};
  std::vector<Space> cells;

  FreeSpaceGrid() = default;
  FreeSpaceGrid(int w, int h, double resolution, const Eigen::Vector2d& lower_left, Space fill)
      : width(w),
        height(h),
        resolution_m(resolution),
        origin(lower_left),
        cells(static_cast<size_t>(w) * h, fill) {}
  Space& cell(int ix, int iy) { return cells[static_cast<size_t>(iy) * width + ix]; }
  Space cell(int ix, int iy) const { return cells[static_cast<size_t>(iy) * width + ix]; }
  Eigen::Vector2d Center(int ix, int iy) const {
    return origin + Eigen::Vector2d(ix + 0.5, iy + 0.5) * resolution_m;
  }
};

}  // namespace omninav::planning
