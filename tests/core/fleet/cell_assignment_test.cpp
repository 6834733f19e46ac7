#include "core/fleet/cell_assignment.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/common/errors.h"
#include "tests/support/assignment_instances.h"

namespace parallax::fleet {
namespace {

AssignmentProblem randomProblem(int drones, int cells, std::uint64_t seed) {
  return testing::randomAssignmentProblem(drones, cells, seed);
}

void expectEveryCellOnce(const Assignment& a, int cells) {
  std::multiset<int> seen;
  for (const auto& r : a.routes) seen.insert(r.begin(), r.end());
  ASSERT_EQ(static_cast<int>(seen.size()), cells);
  for (int j = 0; j < cells; ++j) EXPECT_EQ(seen.count(j), 1u) << "cell " << j;
}

TEST(CellAssignmentTest, HeuristicIsWithinTwoPercentOfTheExactAnswer) {
  const AssignmentParams params;
  double worst_gap = 0.0;
  int instances = 0;
  for (int drones = 2; drones <= 3; ++drones) {
    for (int cells = 4; cells <= 9; ++cells) {
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const AssignmentProblem pb = randomProblem(drones, cells, seed * 100 + cells * 10 + drones);
        const Assignment exact = solveAssignmentExact(pb, params);
        const Assignment heur = solveAssignment(pb, params);
        expectEveryCellOnce(heur, cells);
        expectEveryCellOnce(exact, cells);
        ASSERT_GE(heur.objective, exact.objective - 1e-9) << "the exact answer is not optimal";
        worst_gap = std::max(worst_gap, heur.objective / exact.objective - 1.0);
        ++instances;
      }
    }
  }
  EXPECT_LE(worst_gap, 0.02) << "worst gap over " << instances << " instances";
}

TEST(CellAssignmentTest, ExactRoutesReproduceTheirObjective) {
  const AssignmentParams params;
  const AssignmentProblem pb = randomProblem(2, 6, 7);
  const Assignment exact = solveAssignmentExact(pb, params);
  EXPECT_NEAR(evaluate(pb, params, exact.routes).objective, exact.objective, 1e-9);
  EXPECT_TRUE(exact.exact);
}

TEST(CellAssignmentTest, BalancedCapacitiesSplitTheWorkWhenOneDroneIsNearEverything) {
  // Both drones start beside cell 0; without capacities one drone would take every cell.
  AssignmentProblem pb = randomProblem(2, 8, 3);
  for (int j = 0; j < 8; ++j) pb.drone_to_cell(1, j) = pb.drone_to_cell(0, j) + 0.5;
  std::fill(pb.demand.begin(), pb.demand.end(), 5.0);
  AssignmentParams params;
  params.capacity_slack = 0.0;
  const Assignment a = solveAssignment(pb, params);
  EXPECT_EQ(a.routes[0].size(), 4u);
  EXPECT_EQ(a.routes[1].size(), 4u);
  EXPECT_NEAR(a.overload_m3, 0.0, 1e-9);
  params.overload_penalty_per_m3 = 0.0;  // no capacity: all work to the nearer drone's chain
  const Assignment unbalanced = solveAssignment(pb, params);
  EXPECT_LT(unbalanced.path_cost, a.path_cost);
}

TEST(CellAssignmentTest, FixedCellsGoToTheirDrone) {
  AssignmentProblem pb = randomProblem(3, 12, 11);
  pb.fixed_drone.assign(12, -1);
  pb.fixed_drone[0] = 2;
  pb.fixed_drone[5] = 2;
  pb.fixed_drone[7] = 0;
  const Assignment a = solveAssignment(pb, AssignmentParams{});
  expectEveryCellOnce(a, 12);
  auto has = [&](int k, int c) { return std::find(a.routes[k].begin(), a.routes[k].end(), c) != a.routes[k].end(); };
  EXPECT_TRUE(has(2, 0));
  EXPECT_TRUE(has(2, 5));
  EXPECT_TRUE(has(0, 7));
}

TEST(CellAssignmentTest, FewerDronesTakeOverEveryCell) {
  // A drone is removed (paused too long, link lost): the same cells go to the two left.
  const AssignmentProblem three = randomProblem(3, 15, 21);
  AssignmentProblem two = three;
  two.drone_to_cell = three.drone_to_cell.topRows(2);
  const Assignment a3 = solveAssignment(three, AssignmentParams{});
  const Assignment a2 = solveAssignment(two, AssignmentParams{});
  expectEveryCellOnce(a3, 15);
  expectEveryCellOnce(a2, 15);
  EXPECT_EQ(a2.routes.size(), 2u);
}

TEST(CellAssignmentTest, SameSeedSameAnswer) {
  const AssignmentProblem pb = randomProblem(3, 30, 5);
  const Assignment a = solveAssignment(pb, AssignmentParams{});
  const Assignment b = solveAssignment(pb, AssignmentParams{});
  EXPECT_EQ(a.routes, b.routes);
}

TEST(CellAssignmentTest, MalformedProblemsAreInputErrors) {
  AssignmentProblem pb = randomProblem(2, 4, 1);
  pb.demand.pop_back();
  EXPECT_THROW(solveAssignment(pb, AssignmentParams{}), InputError);
  pb = randomProblem(2, 4, 1);
  pb.fixed_drone = {0, 1, 2, -1};
  EXPECT_THROW(solveAssignment(pb, AssignmentParams{}), InputError);
  EXPECT_THROW(solveAssignmentExact(randomProblem(2, 11, 1), AssignmentParams{}), InputError);
  const Assignment none = solveAssignment(randomProblem(2, 0, 1), AssignmentParams{});
  EXPECT_TRUE(none.routes[0].empty() && none.routes[1].empty());
}

}  // namespace
}  // namespace parallax::fleet
