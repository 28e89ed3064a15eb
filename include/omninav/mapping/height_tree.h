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
};

// Gives `to` the sensor model of `from` (hit, miss, clamping and occupancy thresholds).
void CopySensorModel(const octomap::AbstractOccupancyOcTree& from,
                     octomap::AbstractOccupancyOcTree* to);

}  // namespace omninav::mapping
