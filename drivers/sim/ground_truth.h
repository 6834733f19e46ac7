#pragma once
// Ground truth for the explored-fraction metric: the voxels of a map grid that are free in the
// scene and reachable from a start. A voxel is free when its centre is farther than half its
// diagonal from every surface (so no surface passes through it); reachable voxels are found by
// a 6-connected flood fill from the start's voxel. Closed objects are never entered: their
// walls are a layer of non-free voxels.

#include <cstdint>
#include <vector>

#include "core/map/voxel_grid.h"
#include "drivers/sim/renderer.h"

namespace parallax::sim {

std::vector<std::uint8_t> reachableFreeVoxels(const EmbreeRenderer& renderer, const map::VoxelGrid& grid, const Vec3& start);

}  // namespace parallax::sim
