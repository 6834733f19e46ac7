#pragma once
// The global tour (paper, "Trajectory Planning"; FUEL eq. 5): an open asymmetric TSP from the
// drone through every active frontier, each viewpoint pair represented by its midpoint.
//
// No TSP library is packaged for Debian 12 (FUEL and RACER embed LKH, whose licence forbids
// reuse), so the solver is ours: Held-Karp dynamic programming, exact, up to
// `exact_max_nodes`; above, a construction (nearest neighbour and cheapest insertion) improved
// by iterated local search with 2-opt (O(1) asymmetric move evaluation through prefix sums of
// forward and backward edge costs), Or-opt (segments of 1-3 nodes moved, optionally reversed)
// and double-bridge perturbation, under a fixed seed and a time budget.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/common/params.h"
#include "core/common/pose.h"

namespace parallax::exploration {

struct TourCostParams {
  double max_velocity_mps = 1.0;      // planner's velocity limit (DJI indoor exploration)
  double max_yaw_rate_radps = 0.9;    // FUEL paper: 0.9 rad/s
  bool intermediate_yaw = true;       // the paper's gamma: turn to the flight direction first
  double motion_consistency_weight = 1.5;  // FUEL w_dir, on the first edge when moving

  void visit(ParamVisitor& v);
  void validate() const;
};

/// FUEL's time lower bound between two poses with the paper's intermediate yaw point:
/// max(L / v_max, (|psi_i - gamma| + |gamma - psi_j|) / yaw_rate_max), gamma = atan2(dy, dx),
/// with L the collision-free path length. Without the intermediate yaw the rotation term is
/// |psi_i - psi_j| / yaw_rate_max, which underestimates when flight must stay in view.
double connectionCost(const Vec3& p_i, double yaw_i, const Vec3& p_j, double yaw_j, double path_length_m,
                      const TourCostParams& params);

struct TourSolverParams {
  int exact_max_nodes = 13;     // Held-Karp up to this many nodes (including the start)
  // A guard against a hang only: the iteration cap binds, so runs are reproducible. At 50 ms it
  // could bind on a loaded machine (tour p95 10 ms alone) and make a run depend on the load.
  double time_budget_ms = 500.0;
  int max_iterations = 400;     // perturbations of the iterated local search
  int work_budget = 70000;      // ... at most work_budget / n^2 of them (n nodes)
  std::uint64_t seed = 1;

  void visit(ParamVisitor& v);
  void validate() const;
};

struct TourResult {
  std::vector<int> order;  // starts with node 0
  double cost = 0.0;
  bool exact = false;
};

/// Cost of the open path visiting `order` (cost(i, j) = matrix(i, j)).
double openTourCost(const Eigen::MatrixXd& cost, const std::vector<int>& order);

/// Open path from node 0 through every node, minimising the sum of asymmetric costs.
TourResult solveOpenTour(const Eigen::MatrixXd& cost, const TourSolverParams& params);
TourResult solveOpenTourExact(const Eigen::MatrixXd& cost);
TourResult solveOpenTourHeuristic(const Eigen::MatrixXd& cost, const TourSolverParams& params);

}  // namespace parallax::exploration
