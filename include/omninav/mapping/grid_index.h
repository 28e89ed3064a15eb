#pragma once

#include <cmath>
#include <cstdint>
#include <functional>

#include <Eigen/Core>

namespace omninav::mapping {

// Integer index of a world-aligned 2D grid cell: cell (x, y) covers
// [x * res, (x + 1) * res) x [y * res, (y + 1) * res) in the world frame. Integer keys, as
// in OctoMap, so that lookups never compare floating coordinates.
struct CellIndex {
  int x = 0;
  int y = 0;
  bool operator==(const CellIndex& o) const { return x == o.x && y == o.y; }
  bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

inline CellIndex WorldToCell(const Eigen::Vector2d& p_world, double resolution_m) {
  return {static_cast<int>(std::floor(p_world.x() / resolution_m)),
          static_cast<int>(std::floor(p_world.y() / resolution_m))};
}

inline Eigen::Vector2d CellCenter(const CellIndex& c, double resolution_m) {
  return {(c.x + 0.5) * resolution_m, (c.y + 0.5) * resolution_m};
}

// An axis-aligned block of cells [min.x, max.x] x [min.y, max.y], inclusive.
struct CellBox {
  CellIndex min;
  CellIndex max;
  bool empty() const { return max.x < min.x || max.y < min.y; }
  int width() const { return max.x - min.x + 1; }
  int height() const { return max.y - min.y + 1; }
  bool Contains(const CellIndex& c) const {
    return c.x >= min.x && c.x <= max.x && c.y >= min.y && c.y <= max.y;
  }
};

// The window of `size` x `size` cells centred on the cell of `center_world`.
inline CellBox WindowAround(const Eigen::Vector2d& center_world, int size, double resolution_m) {
  const CellIndex c = WorldToCell(center_world, resolution_m);
  const int half = size / 2;
  return {{c.x - half, c.y - half}, {c.x - half + size - 1, c.y - half + size - 1}};
}

}  // namespace omninav::mapping
