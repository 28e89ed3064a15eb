#include "omninav/mapping/height_columns.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>

#include "omninav/mapping/grid_index.h"

namespace omninav::mapping {
namespace {
// Key k of an OcTree voxel spans [(k - 32768) res, (k - 32767) res): the grid's cells.
constexpr int kKeyCenter = 32768;
}  // namespace

ColumnLayout::ColumnLayout(const octomap::OcTree& tree, double floor_m, double top_m,
                           double lrf_plane_m)
    : res_(tree.getResolution()) {
  key_z0_ = tree.coordToKey(floor_m);
  if (tree.keyToCoord(static_cast<octomap::key_type>(key_z0_)) <= floor_m) ++key_z0_;
  const int key_top = tree.coordToKey(top_m);
  levels_ = std::clamp(key_top - key_z0_ + 1, 0, 64);
  z0_ = tree.keyToCoord(static_cast<octomap::key_type>(key_z0_));
  for (int l = 0; l < levels_; ++l) {
    const double z = LevelZ(l);
    if (z < lrf_plane_m && z > lrf_plane_m - res_) below_plane_ = l;
    if (z > lrf_plane_m && z < lrf_plane_m + res_) above_plane_ = l;
  }
}

bool ColumnOccupied(const octomap::OcTree& tree, const ColumnLayout& layout, const CellIndex& c,
                    uint64_t present) {
  const auto kx = static_cast<octomap::key_type>(c.x + kKeyCenter);
  const auto ky = static_cast<octomap::key_type>(c.y + kKeyCenter);
  for (int l = 0; l < layout.levels(); ++l) {
    if (!(present >> l & 1u)) continue;
    const octomap::OcTreeNode* node = tree.search(octomap::OcTreeKey(kx, ky, layout.KeyZ(l)));
    if (node != nullptr && tree.isNodeOccupied(node)) return true;
  }
  return false;
}

}  // namespace omninav::mapping
