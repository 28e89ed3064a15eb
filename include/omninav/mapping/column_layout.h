#pragma once

#include <cstdint>

namespace omninav::mapping {

class HeightOcTree;

// The vertical extent of the tree's columns (a voxel key column is exactly one grid cell:
// same resolution, same origin): the levels from the first voxel above the floor margin up
// to the robot's height, and the levels just below and above the LRF's scan plane.
class ColumnLayout {
 public:
  ColumnLayout(const HeightOcTree& tree, double floor_m, double top_m, double lrf_plane_m);
  // Levels 0..levels()-1 (at most 64) from the first voxel above floor_m up to top_m.
  int levels() const { return levels_; }
  uint16_t KeyZ(int level) const { return static_cast<uint16_t>(key_z0_ + level); }
  // The level of a voxel key's height; -1 when outside the column.
  int Level(uint16_t key_z) const {
    const int l = LevelFromKey(key_z);
    return l >= 0 && l < levels_ ? l : -1;
  }
  // ... and counted on beyond the column (negative below it, levels() and up above it).
  int LevelFromKey(uint16_t key_z) const { return static_cast<int>(key_z) - key_z0_; }
  double LevelZ(int level) const { return z0_ + level * res_; }  // its centre
  double KeyCenterZ(uint16_t key_z) const { return LevelZ(static_cast<int>(key_z) - key_z0_); }
  double resolution() const { return res_; }
  int below_plane() const { return below_plane_; }  // levels just below and above the plane
  int above_plane() const { return above_plane_; }

 private:
  int key_z0_ = 0, levels_ = 0, below_plane_ = -1, above_plane_ = -1;
  double z0_ = 0.0, res_ = 0.0;
};

}  // namespace omninav::mapping
