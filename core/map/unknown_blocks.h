#pragma once
// How many voxels of each block of 4 x 4 x 4 are unknown: the searches test
// OccupancyMap::unknownWithin for every node and step midpoint (most of their time, in voxel
// reads), and most tests lie in blocks with no unknown voxel left, which this answers at once.
//
// Thread contract: a value type; the map owns it and keeps it in step with its voxel states.

#include <cstdint>
#include <vector>

#include "core/map/voxel_grid.h"

namespace parallax::map {

class UnknownBlocks {
 public:
  UnknownBlocks() = default;
  /// Every voxel of a grid of `dims` unknown.
  explicit UnknownBlocks(const Eigen::Vector3i& dims);

  /// Voxel `v` became known (or unknown again: `known` false).
  void update(const VoxelIndex& v, bool known) {
    std::uint8_t& n = unknown_[address(blockOf(v))];
    n = known ? n - 1 : n + 1;
  }
  /// Whether every voxel in the blocks touching [a, b] (inside the grid) is known; false when
  /// one of those blocks holds an unknown voxel (the box itself may not).
  bool allKnown(const VoxelIndex& a, const VoxelIndex& b) const;

 private:
  static constexpr int kBlockBits = 2;
  static VoxelIndex blockOf(const VoxelIndex& v) { return v.unaryExpr([](int i) { return i >> kBlockBits; }); }
  std::size_t address(const VoxelIndex& block) const {
    return (std::size_t(block.z()) * dims_.y() + std::size_t(block.y())) * dims_.x() + std::size_t(block.x());
  }

  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();  // in blocks
  std::vector<std::uint8_t> unknown_;
};

}  // namespace parallax::map
