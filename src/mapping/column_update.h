#pragma once

#include <cstdint>  // before OcTreeKey.h, which uses uint16_t without it

#include <octomap/OcTreeKey.h>

#include <vector>

#include "omninav/mapping/grid_index.h"

namespace omninav::mapping {

// One stereo frame's change to the OctoMap tree, computed before it is applied (OctoMap's
// computeUpdate, then the updates): the voxels its obstacle points fall in, and the voxels
// the tree holds that its lines of sight pass through in front of their ranges. Each key
// once; a key among the hits is no miss.
struct ColumnUpdate {
  std::vector<octomap::OcTreeKey> hits;
  std::vector<octomap::OcTreeKey> misses;
  // Per column the frame saw obstacle points in (one view of it, Sec. III): the level of
  // their top voxel (capped at the robot's height), and whether their voxels cross the
  // LRF's scan plane (one just below and one just above it).
  struct Column {
    CellIndex cell;
    int top_level;
    bool across_plane;
  };
  std::vector<Column> columns;
};

}  // namespace omninav::mapping
