#pragma once
// Random cell-assignment instances shaped like the base node's: drones and cells at random
// places on a 30 m square, costs as straight-line flight times at 1 m/s, demands 2-12 m^3.

#include <random>

#include "core/fleet/cell_assignment.h"

namespace parallax::testing {

inline fleet::AssignmentProblem randomAssignmentProblem(int drones, int cells, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 30.0), vol(2.0, 12.0);
  std::vector<Eigen::Vector2d> d(drones), c(cells);
  for (auto& p : d) p = {u(rng), u(rng)};
  for (auto& p : c) p = {u(rng), u(rng)};
  fleet::AssignmentProblem pb;
  pb.drone_to_cell.resize(drones, cells);
  pb.cell_to_cell.resize(cells, cells);
  for (int k = 0; k < drones; ++k)
    for (int j = 0; j < cells; ++j) pb.drone_to_cell(k, j) = (d[k] - c[j]).norm();
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) pb.cell_to_cell(i, j) = (c[i] - c[j]).norm();
  for (int j = 0; j < cells; ++j) pb.demand.push_back(vol(rng));
  return pb;
}

}  // namespace parallax::testing
