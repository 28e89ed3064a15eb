#pragma once

#include <cstdint>  // before OcTreeKey.h, which uses uint16_t without it

#include <octomap/OcTreeKey.h>

#include <cmath>
#include <unordered_map>
#include <vector>

#include "omninav/mapping/grid_index.h"

namespace omninav::mapping {

// Key k of an OcTree voxel spans [(k - 32768) res, (k - 32767) res): the same cells as the
// 2D grid, so a voxel key column is exactly one grid cell.
constexpr int kKeyCenter = 32768;
inline CellIndex KeyCell(const octomap::OcTreeKey& key) {
  return {static_cast<int>(key[0]) - kKeyCenter, static_cast<int>(key[1]) - kKeyCenter};
}

// The half-width, in cells, of a column update's dense index for a sensor of this range.
inline int DenseRadius(double range_m, double resolution_m) {
  return static_cast<int>(std::ceil(range_m / resolution_m)) + 2;
}

// One column's share of a frame's change to the tree.
struct ColumnChange {
  CellIndex cell;
  uint64_t hits = 0;    // levels the frame's obstacle points fall in
  uint64_t misses = 0;  // levels the tree holds that lines of sight pass in front of their
                        // ranges (a level among the hits is no miss)
  // The frame's view of the column (Sec. III), where it saw obstacle points (also where
  // the tree already held the surface and took no hit): the level of their top voxel
  // (capped at the robot's height; -1: no view), and whether their voxels cross the LRF's
  // scan plane (one just below and one just above it).
  int top_level = -1;
  bool below_plane = false, above_plane = false;
  bool across_plane() const { return below_plane && above_plane; }
};

// One stereo frame's change to the OctoMap tree, computed before it is applied (OctoMap's
// computeUpdate, then the updates), column by column: a voxel key column is one grid cell,
// and its levels (ColumnLayout) fit one 64-bit mask.
struct ColumnUpdate {
  std::vector<ColumnChange> columns;
  // Hits beyond the column's levels (the voxel across the floor margin or the robot's
  // height): into the tree, not into any cell's statistics.
  std::vector<octomap::OcTreeKey> other_hits;

  // Emptied for the next frame, whose columns lie mostly within `radius` cells of `center`
  // (the sensor): those are found through a dense index over that square, the others
  // through a hash map. The columns stay in the order of their first use either way.
  void Clear(const CellIndex& center, int radius) {
    for (const ColumnChange& c : columns) {
      const int idx = DenseIndex(c.cell);
      if (idx >= 0) dense_[idx] = -1;
    }
    columns.clear();
    other_hits.clear();
    sparse_.clear();
    last_ = -1;
    side_ = 2 * radius + 1;
    if (dense_.size() != static_cast<size_t>(side_) * side_) {
      dense_.assign(static_cast<size_t>(side_) * side_, -1);
    }
    origin_ = {center.x - radius, center.y - radius};
  }
  // The column of a cell, added on first use.
  ColumnChange& At(const CellIndex& c) {
    if (last_ >= 0 && columns[last_].cell == c) return columns[last_];
    const int idx = DenseIndex(c);
    int* slot = nullptr;
    if (idx >= 0) {
      slot = &dense_[idx];
    } else {
      const uint64_t packed =
          (static_cast<uint64_t>(static_cast<uint32_t>(c.x)) << 32) | static_cast<uint32_t>(c.y);
      slot = &sparse_.try_emplace(packed, -1).first->second;
    }
    if (*slot < 0) {
      *slot = static_cast<int>(columns.size());
      columns.push_back(ColumnChange{c});
    }
    last_ = *slot;
    return columns[last_];
  }
  long HitCount() const {
    long n = static_cast<long>(other_hits.size());
    for (const ColumnChange& c : columns) n += __builtin_popcountll(c.hits);
    return n;
  }
  long MissCount() const {
    long n = 0;
    for (const ColumnChange& c : columns) n += __builtin_popcountll(c.misses & ~c.hits);
    return n;
  }

 private:
  int DenseIndex(const CellIndex& c) const {
    const unsigned x = static_cast<unsigned>(c.x - origin_.x);
    const unsigned y = static_cast<unsigned>(c.y - origin_.y);
    if (x >= static_cast<unsigned>(side_) || y >= static_cast<unsigned>(side_)) return -1;
    return static_cast<int>(y) * side_ + static_cast<int>(x);
  }
  std::vector<int> dense_;  // per cell of the square: its column, or -1
  CellIndex origin_{0, 0};
  int side_ = 0;
  std::unordered_map<uint64_t, int> sparse_;  // the cells outside it
  int last_ = -1;
};

}  // namespace omninav::mapping
