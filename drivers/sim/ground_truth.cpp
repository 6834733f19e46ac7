#include "drivers/sim/ground_truth.h"

#include <cmath>
#include <deque>

namespace parallax::sim {

std::vector<std::uint8_t> reachableFreeVoxels(const EmbreeRenderer& renderer, const map::VoxelGrid& grid, const Vec3& start) {
  std::vector<std::uint8_t> reachable(static_cast<std::size_t>(grid.size()), 0);
  std::vector<std::uint8_t> visited(reachable.size(), 0);
  const double half_diagonal = 0.5 * std::sqrt(3.0) * grid.resolution();
  auto isFree = [&](const map::VoxelIndex& v) { return renderer.distanceToSurface(grid.center(v), 2.0 * half_diagonal) > half_diagonal; };
  const map::VoxelIndex s = grid.indexOf(start);
  if (!grid.contains(s) || !isFree(s)) return reachable;
  std::deque<map::VoxelIndex> queue{s};
  visited[grid.address(s)] = 1;
  static const map::VoxelIndex kSteps[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!queue.empty()) {
    const map::VoxelIndex v = queue.front();
    queue.pop_front();
    reachable[grid.address(v)] = 1;
    for (const auto& d : kSteps) {
      const map::VoxelIndex n = v + d;
      if (!grid.contains(n)) continue;
      const auto a = grid.address(n);
      if (visited[a]) continue;
      visited[a] = 1;
      if (isFree(n)) queue.push_back(n);
    }
  }
  return reachable;
}

}  // namespace parallax::sim
