// The unknown voxels per block of 4 x 4 x 4 (core/map/unknown_blocks.h), against the voxels.
#include <gtest/gtest.h>

#include "core/map/unknown_blocks.h"

namespace parallax::map {
namespace {

TEST(UnknownBlocksTest, ABlockIsKnownOnceEveryVoxelOfItIsAndUnknownAgainWithOne) {
  UnknownBlocks blocks(Eigen::Vector3i(6, 4, 4));  // blocks of 4: two along x, the second 2 voxels wide
  EXPECT_FALSE(blocks.allKnown(VoxelIndex(0, 0, 0), VoxelIndex(0, 0, 0)));
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 4; x < 6; ++x) blocks.update(VoxelIndex(x, y, z), true);
  EXPECT_TRUE(blocks.allKnown(VoxelIndex(4, 0, 0), VoxelIndex(5, 3, 3))) << "the narrow block counts only its voxels in the grid";
  EXPECT_FALSE(blocks.allKnown(VoxelIndex(3, 0, 0), VoxelIndex(5, 3, 3))) << "the box touches the first block";
  blocks.update(VoxelIndex(5, 2, 1), false);
  EXPECT_FALSE(blocks.allKnown(VoxelIndex(4, 0, 0), VoxelIndex(4, 0, 0))) << "any voxel of the block unknown";
}

}  // namespace
}  // namespace parallax::map
