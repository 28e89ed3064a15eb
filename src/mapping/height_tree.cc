#include "omninav/mapping/height_tree.h"

#include <octomap/OcTree.h>

#include <istream>
#include <ostream>

namespace omninav::mapping {

std::istream& HeightNode::readData(std::istream& s) {
  OcTreeNode::readData(s);
  s.read(reinterpret_cast<char*>(&views), sizeof(views));
  s.read(reinterpret_cast<char*>(&views_across_plane), sizeof(views_across_plane));
  return s;
}

std::ostream& HeightNode::writeData(std::ostream& s) const {
  OcTreeNode::writeData(s);
  s.write(reinterpret_cast<const char*>(&views), sizeof(views));
  s.write(reinterpret_cast<const char*>(&views_across_plane), sizeof(views_across_plane));
  return s;
}

HeightOcTree::HeightOcTree(double resolution) : OccupancyOcTreeBase<HeightNode>(resolution) {}

std::unique_ptr<octomap::OcTree> HeightOcTree::ToOcTree() const {
  auto tree = std::make_unique<octomap::OcTree>(resolution);
  CopySensorModel(*this, tree.get());
  for (auto it = begin_leafs(), end = end_leafs(); it != end; ++it) {
    tree->setNodeValue(it.getKey(), it->getLogOdds(), /*lazy_eval=*/true);
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

void CopySensorModel(const octomap::AbstractOccupancyOcTree& from,
                     octomap::AbstractOccupancyOcTree* to) {
  to->setProbHit(from.getProbHit());
  to->setProbMiss(from.getProbMiss());
  to->setClampingThresMin(from.getClampingThresMin());
  to->setClampingThresMax(from.getClampingThresMax());
  to->setOccupancyThres(from.getOccupancyThres());
}

}  // namespace omninav::mapping
