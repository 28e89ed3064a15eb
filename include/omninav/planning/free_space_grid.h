#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace omninav::planning {

// What the planner knows of a cell: never observed, free, or not free.
enum class Space : uint8_t { kUnknown, kFree, kOccupied };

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
