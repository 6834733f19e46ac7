#pragma once
// The assignment instance over hgrid cells, as the base node and the distributed baseline both
// pose it: each cell's demand is its unknown volume (at least `min_demand_m3`, so that a cell
// holding frontiers but little unknown space still counts), its position the centroid of its
// unknown voxels, and every cost the straight-line flight time at `speed_mps`.

#include <vector>

#include "core/common/pose.h"
#include "core/fleet/cell_assignment.h"
#include "core/map/hgrid.h"

namespace parallax::fleet {

struct CellCostParams {
  double speed_mps = 1.0;
  double min_demand_m3 = 0.5;
};

AssignmentProblem cellProblem(const map::HGrid& hgrid, double voxel_size_m, const std::vector<int>& cells,
                              const std::vector<Vec3>& drone_positions, const CellCostParams& params);

}  // namespace parallax::fleet
