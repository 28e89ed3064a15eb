#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "omninav/mapping/height_tree.h"

namespace omninav::mapping {
namespace {

// VoxelColumn's short descents find what OctoMap's search from the root finds, and its
// updates equal updateNode's, on columns that straddle a block boundary (keys 32760..32799
// cross 32768, a multiple of 32) and on new voxels and blocks.
TEST(VoxelColumnTest, FindsAndUpdatesWhatSearchAndUpdateNodeDo) {
  HeightOcTree ours(0.05), theirs(0.05);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> xy(32760, 32775), z(32750, 32810), coin(0, 1);
  for (int round = 0; round < 400; ++round) {
    const auto x = static_cast<octomap::key_type>(xy(rng));
    const auto y = static_cast<octomap::key_type>(xy(rng));
    VoxelColumn column(&ours, x, y);
    for (int k = 0; k < 6; ++k) {
      const auto kz = static_cast<octomap::key_type>(z(rng));
      const bool hit = coin(rng) == 1;
      const octomap::OcTreeKey key(x, y, kz);
      ASSERT_EQ(column.Find(kz) != nullptr, ours.search(key) != nullptr);
      const HeightNode* mine = column.Update(kz, hit);
      const HeightNode* reference = theirs.updateNode(key, hit, /*lazy_eval=*/true);
      ASSERT_EQ(mine, ours.search(key));
      ASSERT_FLOAT_EQ(mine->getLogOdds(), reference->getLogOdds());
    }
  }
  EXPECT_EQ(ours.size(), theirs.size());
  EXPECT_EQ(VoxelColumn(&ours, 1, 1).Find(32768), nullptr);  // far from every voxel
}

}  // namespace
}  // namespace omninav::mapping
