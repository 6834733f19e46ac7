#pragma once
// Workload assignment of hgrid cells to drones (paper, "Multi-UAV Exploration Method"; RACER's
// CVRP over hgrid cells, here solved for every drone at once by the base node).
//
// Each drone k gets an ordered list of cells (its coverage path, open: it starts at the drone
// and does not come back). The objective is the sum of the coverage paths' costs, under
// balanced capacities: the unknown volume a drone is given should not exceed its share of the
// total by more than a slack. Capacity is soft (a penalty per m³ of overload), so that an
// instance whose cells cannot be split evenly still has an answer; the exact solver minimises
// the same objective, which is what the heuristic is tested against.
//
// No VRP library is packaged for Debian 12 (no LKH, no OR-Tools): the solver is ours.
// Construction by regret-2 insertion, then local search to a local optimum under relocate (a
// cell moved to any position of any route), exchange (two cells of different routes swapped)
// and 2-opt (a segment of one route reversed), then iterated (random relocations alternating
// with ruin and recreate as perturbations, record-to-record acceptance) under a fixed seed and an iteration cap (reproducible runs).
//
// Thread contract: pure functions.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/common/params.h"

namespace parallax::fleet {

struct AssignmentParams {
  double capacity_slack = 0.25;          // a drone may take its share of unknown volume x (1 + slack)
  double overload_penalty_per_m3 = 10.0; // s of path per m^3 beyond capacity
  int max_perturbations = 150;           // iterated local search rounds
  double acceptance_margin = 0.02;       // the walk continues from solutions this close to the best
  std::uint64_t seed = 1;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// One assignment instance: n drones, m cells.
struct AssignmentProblem {
  Eigen::MatrixXd drone_to_cell;  // n x m: cost (s) from drone k to cell j
  Eigen::MatrixXd cell_to_cell;   // m x m: cost (s) from cell i to cell j (asymmetric allowed)
  std::vector<double> demand;     // m: unknown volume (m^3) of each cell
  std::vector<double> share;      // n: each drone's share of the work (sums to 1); empty: equal
  std::vector<int> fixed_drone;   // m: the drone a cell must go to (operator region), -1: any; empty: none

  int drones() const { return static_cast<int>(drone_to_cell.rows()); }
  int cells() const { return static_cast<int>(drone_to_cell.cols()); }
};

struct Assignment {
  std::vector<std::vector<int>> routes;  // per drone: cell indices in visiting order
  double path_cost = 0.0;                // sum of the open coverage paths
  double overload_m3 = 0.0;              // demand beyond capacity, summed over drones
  double objective = 0.0;                // path_cost + penalty x overload
  bool exact = false;
};

/// Cost of drone k's open path through `route`.
double routeCost(const AssignmentProblem& problem, int drone, const std::vector<int>& route);
/// Capacity of each drone: share x total demand x (1 + slack).
std::vector<double> capacities(const AssignmentProblem& problem, const AssignmentParams& params);
/// Path cost, overload and objective of a set of routes.
Assignment evaluate(const AssignmentProblem& problem, const AssignmentParams& params,
                    std::vector<std::vector<int>> routes);

/// The heuristic (construction + iterated local search). Throws InputError on a malformed problem.
Assignment solveAssignment(const AssignmentProblem& problem, const AssignmentParams& params);
/// Exhaustive over every assignment with each route's optimal order (Held-Karp): for tests and
/// small instances only (m <= 10).
Assignment solveAssignmentExact(const AssignmentProblem& problem, const AssignmentParams& params);

}  // namespace parallax::fleet
