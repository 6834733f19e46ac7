#include "core/map/unknown_blocks.h"

#include <algorithm>

namespace parallax::map {

UnknownBlocks::UnknownBlocks(const Eigen::Vector3i& dims) {
  const Eigen::Vector3i block = Eigen::Vector3i::Constant(1 << kBlockBits);
  dims_ = (dims + block - Eigen::Vector3i::Ones()).cwiseQuotient(block);
  unknown_.resize(std::size_t(dims_.prod()));
  // A block counts its voxels inside the grid.
  auto extent = [&](int axis, int b) { return std::min(1 << kBlockBits, dims[axis] - (b << kBlockBits)); };
  for (int z = 0; z < dims_.z(); ++z)
    for (int y = 0; y < dims_.y(); ++y)
      for (int x = 0; x < dims_.x(); ++x) unknown_[address(VoxelIndex(x, y, z))] = std::uint8_t(extent(0, x) * extent(1, y) * extent(2, z));
}

bool UnknownBlocks::allKnown(const VoxelIndex& a, const VoxelIndex& b) const {
  const VoxelIndex lo = blockOf(a), hi = blockOf(b);
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x)
        if (unknown_[address(VoxelIndex(x, y, z))] != 0) return false;
  return true;
}

}  // namespace parallax::map
