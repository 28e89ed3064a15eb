#pragma once

// Casting one observation's rays into per-cell events (internal to the mapping module):
// the staging of events so that each cell is updated once per observation, the span a
// direction says along its ray, and the wedge of rays that covers a direction's cells.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "omninav/mapping/grid_index.h"
#include "omninav/mapping/grid_ray.h"
#include "omninav/mapping/occupancy.h"

namespace omninav::mapping {

// Per-observation events; a cell keeps the strongest one it is given.
enum Event : uint8_t { kNoEvent = 0, kNoMeasurement = 1, kFreeEvent = 2, kOccupiedEvent = 3 };

// Dense staging of one observation's events in a square around the sensor, so that each
// cell is updated once per observation however many rays cross it. Only the touched cells
// are cleared between observations.
class EventScratch {
 public:
  void Reset(const CellIndex& center, int radius) {
    assert(radius < (1 << 15));
    for (const uint32_t xy : touched_) cells_[Index(xy)] = kNoEvent;
    touched_.clear();
    side_ = 2 * radius + 1;
    if (cells_.size() != static_cast<size_t>(side_) * side_) {
      cells_.assign(static_cast<size_t>(side_) * side_, kNoEvent);
    }
    origin_ = {center.x - radius, center.y - radius};
  }

  // `level` (1..BayesUpdater::kLevels) is the strength of a free or an occupied event; a
  // cell keeps its strongest event, and the strongest level among its events of that kind.
  void Mark(const CellIndex& c, Event e, int level = BayesUpdater::kLevels) {
    const int x = c.x - origin_.x;
    const int y = c.y - origin_.y;
    if (x < 0 || y < 0 || x >= side_ || y >= side_) return;
    uint16_t& v = cells_[y * side_ + x];
    if (v == 0) touched_.push_back(static_cast<uint32_t>(y) << 16 | static_cast<uint32_t>(x));
    v = std::max(v, Code(e, level));
  }

  template <typename F>
  void ForEach(F&& f) const {
    for (const uint32_t xy : touched_) {
      const uint16_t v = cells_[Index(xy)];
      const CellIndex c{origin_.x + static_cast<int>(xy & 0xffffu),
                        origin_.y + static_cast<int>(xy >> 16)};
      if (v > kOccupiedBase) {
        f(c, kOccupiedEvent, v - kOccupiedBase);
      } else if (v > kFreeBase) {
        f(c, kFreeEvent, v - kFreeBase);
      } else {
        f(c, static_cast<Event>(v), BayesUpdater::kLevels);
      }
    }
  }

 private:
  // The codes, ordered by strength: 0 none, 1 no measurement, then the free events by level,
  // then the occupied ones by level.
  static constexpr int kFreeBase = kNoMeasurement;
  static constexpr int kOccupiedBase = kFreeBase + BayesUpdater::kLevels;
  static uint16_t Code(Event e, int level) {
    level = std::clamp(level, 1, BayesUpdater::kLevels);
    if (e == kOccupiedEvent) return static_cast<uint16_t>(kOccupiedBase + level);
    if (e == kFreeEvent) return static_cast<uint16_t>(kFreeBase + level);
    return static_cast<uint16_t>(e);
  }

  // A touched cell's (x, y) in the square, packed: y above x (the side is far below 2^16),
  // so that ForEach needs no division.
  size_t Index(uint32_t xy) const {
    return static_cast<size_t>(xy >> 16) * static_cast<size_t>(side_) + (xy & 0xffffu);
  }

  // Two bytes a code, where one would do: a byte's store may alias anything, so every
  // Mark() would make the casting loops read their state from memory again.
  std::vector<uint16_t> cells_;
  std::vector<uint32_t> touched_;
  CellIndex origin_;
  int side_ = 0;
};

// What one direction of an observation says along its ray: free before `free_end`, and,
// when `occupied`, an obstacle in [free_end, occ_end] (the paper's [R_min, R_max]).
struct Span {
  bool measured = false;  // false: no range measurement in this direction
  bool occupied = false;
  double free_end = 0.0;
  double occ_start = 0.0;  // cells in [free_end, occ_start) get no event
  double occ_end = 0.0;
  double range = 0.0;         // the measured range, for telling surfaces apart
  double same_surface = 0.0;  // ranges of two neighbours closer than this are one surface
};

// The span of a sub-ray a fraction w in (0, 0.5] of the way from direction a towards its
// neighbour b: on one surface, the ranges are interpolated; across a range jump (an
// object's edge) or next to a direction without measurement, only the space before the
// nearer of the two is free and nothing is marked occupied, because the sub-ray may pass
// beside the object or hit the nearer one.
inline Span BlendSpan(const Span& a, const Span& b, double w) {
  if (!b.measured)
    return {true, false, a.free_end, a.free_end, a.free_end, a.range, a.same_surface};
  const bool one_surface = a.occupied && b.occupied &&
                           std::fabs(a.range - b.range) <= std::max(a.same_surface, b.same_surface);
  if (one_surface) {
    return {true,
            true,
            a.free_end + w * (b.free_end - a.free_end),
            a.occ_start + w * (b.occ_start - a.occ_start),
            a.occ_end + w * (b.occ_end - a.occ_end),
            a.range + w * (b.range - a.range),
            a.same_surface};
  }
  const double free_end = std::min(a.free_end, b.free_end);
  return {true, false, free_end, free_end, free_end, a.range, a.same_surface};
}

// Calls f(cell, t_mid, span) for the cells of the wedge of angular `width` around
// `bearing` (direction `mid`, between neighbours `before` at bearing - width and `after`
// at bearing + width): one central ray from the origin with `mid` itself, and, beyond the
// distance where the wedge grows wider than a cell, more rays with blended spans, so that
// far cells between two directions are neither missed nor wrongly cleared. Cells may be
// visited more than once; `reach(span)` is how far a ray goes; `dir` is the unit vector of
// `bearing` (the caller's, computed once).
template <typename Reach, typename F>
void ForEachWedgeCell(const Eigen::Vector2d& origin, double bearing, const Eigen::Vector2d& dir,
                      double width, const Span& before, const Span& mid, const Span& after,
                      double resolution, Reach&& reach, F&& f) {
  auto cast = [&](const Eigen::Vector2d& d, double t_start, const Span& span) {
    const double max_range = reach(span);
    if (t_start >= max_range) return;
    for (GridRayIterator it(origin, d, max_range, resolution, t_start); !it.done(); it.Next()) {
      if (it.t_exit() <= t_start) continue;
      f(it.cell(), it.t_mid(), span);
    }
  };
  cast(dir, 0.0, mid);
  const double far = reach(mid);
  const int n = std::min(static_cast<int>(std::ceil(width * far / resolution)), 16);
  if (n <= 1) return;
  const double t_split = resolution / width;
  for (int j = 0; j < n; ++j) {
    const double u = (j + 0.5) / n - 0.5;  // in (-0.5, 0.5)
    if (u == 0.0) continue;
    const double angle = bearing + u * width;
    cast({std::cos(angle), std::sin(angle)}, t_split,
         BlendSpan(mid, u < 0 ? before : after, std::fabs(u)));
  }
}

// The half-side of an observation's event scratch, in cells: the farthest any ray reaches.
inline int ScratchRadius(const MappingOptions& options) {
  const double reach =
      std::max({options.stereo_max_range_m, options.lrf_max_range_m, options.no_return_range_m}) +
      1.0;
  return static_cast<int>(std::ceil(reach / options.grid.resolution_m));
}

}  // namespace omninav::mapping
