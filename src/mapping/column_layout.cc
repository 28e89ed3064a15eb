#include "omninav/mapping/column_layout.h"

#include "omninav/mapping/height_tree.h"

#include <algorithm>

namespace omninav::mapping {
ColumnLayout::ColumnLayout(const HeightOcTree& tree, double floor_m, double top_m,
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

}  // namespace omninav::mapping
