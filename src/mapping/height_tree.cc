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

HeightNode* VoxelColumn::Find(octomap::key_type z) {
  const octomap::OcTreeKey key = Key(z);
  const int depth = static_cast<int>(tree_->tree_depth);
  if (block_z_ != (z >> kBlockBits)) {
    block_z_ = z >> kBlockBits;
    block_ = tree_->root;
    for (int bit = depth - 1; block_ != nullptr && bit >= kBlockBits; --bit) {
      const unsigned int child = octomap::computeChildIdx(key, bit);
      block_ = tree_->nodeChildExists(block_, child) ? tree_->getNodeChild(block_, child) : nullptr;
    }
  }
  HeightNode* node = block_;
  for (int bit = kBlockBits - 1; node != nullptr && bit >= 0; --bit) {
    const unsigned int child = octomap::computeChildIdx(key, bit);
    node = tree_->nodeChildExists(node, child) ? tree_->getNodeChild(node, child) : nullptr;
  }
  return node;
}

HeightNode* VoxelColumn::Update(octomap::key_type z, bool hit) {
  const float log_odds = hit ? tree_->getProbHitLog() : tree_->getProbMissLog();
  if (HeightNode* node = Find(z)) {
    tree_->updateNodeLogOdds(node, log_odds);
    return node;
  }
  if (block_ == nullptr) {
    block_z_ = -1;  // the block may be new
    return tree_->updateNode(Key(z), log_odds, /*lazy_eval=*/true);
  }
  // A new voxel in a block the tree holds: its missing nodes are created below the block,
  // as updateNode does below the deepest node it finds (the tree is never pruned, so a node
  // without a child there is never a pruned leaf to expand).
  const octomap::OcTreeKey key = Key(z);
  HeightNode* node = block_;
  for (int bit = kBlockBits - 1; bit >= 0; --bit) {
    const unsigned int child = octomap::computeChildIdx(key, bit);
    node = tree_->nodeChildExists(node, child) ? tree_->getNodeChild(node, child)
                                               : tree_->createNodeChild(node, child);
  }
  tree_->updateNodeLogOdds(node, log_odds);
  return node;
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
