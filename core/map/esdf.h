#pragma once
// Signed Euclidean distance field of an OccupancyMap, for trajectory optimisation and safety
// checks. Positive in free space (distance to the nearest obstacle voxel centre), negative
// inside obstacles, clamped to +-max_distance. Unknown voxels count as obstacles or as free
// space depending on `unknown_is_occupied` (true for conservative safety checks, false for
// the optimiser, as FUEL's `optimistic`).
//
// Updates are windowed: after an insertion only voxels within max_distance of a changed voxel
// can change, and their nearest obstacles lie within 2 max_distance of it; so the exact
// transform (Felzenszwalb & Huttenlocher, separable lower envelopes) is computed on the
// changed box inflated by 2 max_distance and written back on the box inflated by max_distance.
//
// Thread contract: thread-compatible.

#include <vector>

#include "core/common/params.h"
#include "core/map/occupancy_map.h"

namespace parallax::map {

struct EsdfParams {
  double max_distance_m = 2.0;       // distances beyond are clamped; also the update margin
  bool unknown_is_occupied = false;  // FUEL optimistic = true <=> this false
  // An occupied voxel with fewer occupied voxels among its 26 neighbours is a speckle, not an
  // obstacle (0: every occupied voxel is one). Estimated depth puts stray points in mid-air
  // (a doorway seen through); a real surface, even a 5 cm post, has at least two occupied
  // neighbours along it. The mission sets 2 for depth from pairs; the oracle's depth keeps 0.
  int min_occupied_neighbours = 0;

  void visit(ParamVisitor& v);
  void validate() const;
};

class Esdf {
 public:
  Esdf(const OccupancyMap& map, const EsdfParams& params);

  /// Recomputes the distances that the changes can affect.
  void update(const MapChanges& changes);
  /// Recomputes the whole box (reference for tests, and after loading a map).
  void recomputeAll();

  /// Distance at a voxel centre.
  double voxelDistance(const VoxelIndex& v) const;
  /// Trilinear interpolation of the voxel-centre distances; outside the box the distance is
  /// -max (outside counts as obstacle).
  double distance(const Vec3& p) const;
  /// Trilinear distance with its analytic gradient.
  double distanceAndGradient(const Vec3& p, Vec3& gradient) const;

  const EsdfParams& params() const { return params_; }
  /// Voxels recomputed by the last update (for benchmarks).
  std::int64_t lastUpdateVolume() const { return last_volume_; }

 private:
  void recompute(const VoxelBox& compute, const VoxelBox& write);
  bool isObstacle(map::VoxelState s) const;
  /// isObstacle, and for an occupied voxel at least min_occupied_neighbours occupied neighbours.
  bool isObstacleAt(const VoxelIndex& v) const;

  const OccupancyMap& map_;
  EsdfParams params_;
  std::vector<float> distance_;
  std::int64_t last_volume_ = 0;
  // Scratch reused between updates.
  std::vector<float> pos_, neg_, f_, d_, z_;
  std::vector<int> v_;
};

}  // namespace parallax::map
