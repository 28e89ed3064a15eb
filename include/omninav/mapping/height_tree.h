#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

#include <octomap/OcTreeNode.h>
#include <octomap/OccupancyOcTreeBase.h>

namespace octomap {
class OcTree;
}

namespace omninav::mapping {

// A voxel of the height store: OctoMap's occupancy (log-odds) and the views of Sec. III
// counted at it - the stereo frames in which this voxel was its column's top obstacle voxel,
// and of those, the ones whose obstacle crossed the LRF's scan plane. A cell's height
// statistics are the views counted in its column's occupied voxels (OccupancyMap keeps them
// in step with every update). The pattern of OctoMap's own ColorOcTreeNode.
class HeightNode : public octomap::OcTreeNode {
 public:
  bool operator==(const HeightNode& rhs) const {
    return rhs.value == value && rhs.views == views && rhs.views_across_plane == views_across_plane;
  }
  void copyData(const HeightNode& from) {
    OcTreeNode::copyData(from);
    views = from.views;
    views_across_plane = from.views_across_plane;
  }
  std::istream& readData(std::istream& s);
  std::ostream& writeData(std::ostream& s) const;

  // Saturating at UINT16_MAX (both together: the share across the plane stays true).
  uint16_t views = 0;
  uint16_t views_across_plane = 0;
};

// The OctoMap tree of obstacle geometry with the views in its voxels (`.ot` type
// "HeightOcTree"; `.bt` exports are plain OcTrees: ToOcTree).
class HeightOcTree : public octomap::OccupancyOcTreeBase<HeightNode> {
 public:
  explicit HeightOcTree(double resolution);
  HeightOcTree* create() const override { return new HeightOcTree(resolution); }
  std::string getTreeType() const override { return "HeightOcTree"; }
  // The occupancy alone, as the OcTree every OctoMap tool reads (pruned).
  std::unique_ptr<octomap::OcTree> ToOcTree() const;

 private:
  friend class VoxelColumn;
};

// The voxels of one key column (x, y): one descent from the root to the block of
// 2^kBlockBits heights that a voxel shares with its column's neighbours, then short ones
// below it, where search() and updateNode() descend all 16 levels for every voxel. For a
// tree that is never pruned (OccupancyMap's).
class VoxelColumn {
 public:
  static constexpr int kBlockBits = 5;
  VoxelColumn(HeightOcTree* tree, octomap::key_type x, octomap::key_type y)
      : tree_(tree), x_(x), y_(y) {}
  // The voxel at height key z, nullptr where the tree holds none.
  HeightNode* Find(octomap::key_type z);
  // A hit or a miss at it, lazy: updateNode(key, hit, true).
  HeightNode* Update(octomap::key_type z, bool hit);

 private:
  octomap::OcTreeKey Key(octomap::key_type z) const { return octomap::OcTreeKey(x_, y_, z); }
  HeightOcTree* tree_;
  octomap::key_type x_, y_;
  int block_z_ = -1;  // z >> kBlockBits of the block below
  HeightNode* block_ = nullptr;
};

// Gives `to` the sensor model of `from` (hit, miss, clamping and occupancy thresholds).
void CopySensorModel(const octomap::AbstractOccupancyOcTree& from,
                     octomap::AbstractOccupancyOcTree* to);

}  // namespace omninav::mapping
