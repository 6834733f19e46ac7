#pragma once
// Hierarchical decomposition of the exploration box into work cells (RACER's hgrid).
//
// Level 1 splits the box in xy into cells of about `cell_size_m` spanning its full height;
// every level-1 cell has 2 x 2 level-2 children. A level-1 cell is replaced by its children
// once it holds more than `split_free_volume_m3` of free space (the region has opened up and
// finer units balance the work better). Each cell counts its unknown, free and occupied
// voxels and the centroid of its unknown voxels (the cell's position in assignment costs),
// all updated incrementally from MapChanges.
//
// Thread contract: thread-compatible.

#include <array>
#include <vector>

#include "core/common/params.h"
#include "core/map/occupancy_map.h"

namespace parallax::map {

struct HGridParams {
  double cell_size_m = 5.0;            // RACER grid_size (simulation)
  double split_free_volume_m3 = 3.0;   // RACER min_free = 3000 voxels at 0.1 m
  double min_unknown_volume_m3 = 4.0;  // RACER min_unknown = 4000 voxels: below, a cell is done
                                       // unless it still holds a frontier
  void visit(ParamVisitor& v);
  void validate() const;
};

struct HGridCell {
  int id = -1;
  int level = 1;
  int parent = -1;                   // level-2 cells: their level-1 cell
  std::array<int, 4> children{-1, -1, -1, -1};
  VoxelBox voxels;                   // inclusive voxel range
  Vec3 min_W = Vec3::Zero(), max_W = Vec3::Zero();
  bool active = false;               // part of the current decomposition
  std::int64_t unknown = 0, free = 0, occupied = 0;
  Vec3 unknown_sum = Vec3::Zero();   // sum of unknown voxel centres
  std::vector<int> frontier_ids;     // frontiers whose mean lies in the cell (set by the caller)

  double unknownVolume(double res) const { return double(unknown) * res * res * res; }
  Vec3 center() const { return 0.5 * (min_W + max_W); }
  /// Centroid of the unknown voxels, or the centre when none is left.
  Vec3 unknownCentroid() const { return unknown > 0 ? Vec3(unknown_sum / double(unknown)) : center(); }
};

class HGrid {
 public:
  HGrid(const OccupancyMap& map, const HGridParams& params);

  void update(const MapChanges& changes);
  const std::vector<HGridCell>& cells() const { return cells_; }
  const HGridCell& cell(int id) const { return cells_.at(static_cast<std::size_t>(id)); }
  std::vector<int> activeCells() const;
  /// Active cells that still need exploring: enough unknown volume, or a frontier inside.
  std::vector<int> relevantCells() const;
  bool relevant(int id) const;
  /// The active cell containing p, or -1 outside the box.
  int activeCellAt(const Vec3& p) const;
  /// Replaces every active cell's frontier list from (frontier id, mean) pairs.
  void assignFrontiers(const std::vector<std::pair<int, Vec3>>& frontiers);
  const HGridParams& params() const { return params_; }

 private:
  void countVoxel(const VoxelIndex& v, VoxelState s, int sign);
  int level1At(const VoxelIndex& v) const;
  int level2At(const VoxelIndex& v) const;

  const OccupancyMap& map_;
  HGridParams params_;
  int nx_ = 1, ny_ = 1;
  std::vector<HGridCell> cells_;  // level 1 first (nx * ny), then level 2 (4 per level 1)
};

}  // namespace parallax::map
