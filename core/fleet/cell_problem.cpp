#include "core/fleet/cell_problem.h"

#include <algorithm>

namespace parallax::fleet {

AssignmentProblem cellProblem(const map::HGrid& hgrid, double voxel_size_m, const std::vector<int>& cells,
                              const std::vector<Vec3>& drone_positions, const CellCostParams& params) {
  const int n = static_cast<int>(drone_positions.size()), m = static_cast<int>(cells.size());
  AssignmentProblem problem;
  problem.drone_to_cell.resize(n, m);
  problem.cell_to_cell.resize(m, m);
  std::vector<Vec3> centroid(m);
  for (int j = 0; j < m; ++j) {
    const map::HGridCell& c = hgrid.cell(cells[j]);
    centroid[j] = c.unknownCentroid();
    problem.demand.push_back(std::max(params.min_demand_m3, c.unknownVolume(voxel_size_m)));
  }
  for (int a = 0; a < n; ++a)
    for (int j = 0; j < m; ++j) problem.drone_to_cell(a, j) = (centroid[j] - drone_positions[a]).norm() / params.speed_mps;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) problem.cell_to_cell(i, j) = (centroid[j] - centroid[i]).norm() / params.speed_mps;
  return problem;
}

}  // namespace parallax::fleet
