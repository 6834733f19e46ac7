#include "core/trajectory/yaw_lattice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/trajectory/yaw_aware_astar.h"
#include "tests/support/test_maps.h"

namespace parallax::trajectory {
namespace {

// The search's own cost of a path: its length plus the turns at the yaw weight.
double pathCost(const YawPath& path, const YawAwareAStarParams& p) {
  double yaw = 0.0;
  for (std::size_t i = 1; i < path.waypoints.size(); ++i)
    yaw += std::abs(angleDiff(path.waypoints[i].yaw_rad, path.waypoints[i - 1].yaw_rad));
  return path.length_m + p.yaw_weight_m_per_rad * yaw;
}

TEST(YawLatticeTest, TheFieldOfViewRuleAllowsOnlyStepsNearTheYaw) {
  const YawLattice lattice(YawLatticeParams{});
  const int east = YawLattice::directionIndex(1, 0, 0), north_east = YawLattice::directionIndex(1, 1, 0);
  EXPECT_TRUE(lattice.inView(east, 0));
  EXPECT_FALSE(lattice.inView(north_east, 0)) << "45 degrees off the yaw is outside the usable 30";
  EXPECT_TRUE(lattice.inView(north_east, lattice.binOf(std::numbers::pi / 4)));
  EXPECT_FALSE(lattice.inView(YawLattice::directionIndex(-1, 0, 0), 0)) << "backwards";
  EXPECT_DOUBLE_EQ(lattice.horizontalCells(north_east), std::sqrt(2.0));
}

// In open space the table must be exactly the cost of the optimal search: an A* with weight 1
// and without the table finds the optimum, and the table is meant to be that optimum.
TEST(FreeSpaceCostToGoTest, EqualsTheOptimalSearchCostInOpenSpace) {
  test::KnownRoom room(false);
  YawAwareAStarParams p;
  p.heuristic_weight = 1.0;
  p.free_space_radius_m = 0.0;  // the search under test must not use the table
  p.max_expansions = 2000000;
  const YawAwareAStar astar(room.map, *room.esdf, p);
  const YawLattice lattice(p.lattice());
  const FreeSpaceCostToGo table(lattice, 10, 5);
  const double bin = lattice.binWidth();
  const Vec3 goal(5.0, 3.0, 1.5);
  struct Query {
    int dx, dy, yaw, goal_yaw;
  };
  // Ahead, behind, sideways (the pair hop), diagonal; goal yaws in all four quarters so that the
  // rotated lookups are checked too.
  for (const Query q : {Query{-5, 0, 0, 0}, Query{5, 0, 0, 0}, Query{0, -6, 8, 8}, Query{0, 6, 8, 8}, Query{-4, 3, 4, 20},
                        Query{3, 3, 16, 28}, Query{-2, 5, 30, 13}, Query{4, -1, 22, 9}}) {
    const Vec3 start = goal + Vec3(q.dx, q.dy, 0) * p.resolution_m;
    const YawPath path = astar.search({start, q.yaw * bin}, {goal, q.goal_yaw * bin}, 0.01);
    ASSERT_EQ(path.status, SearchStatus::kFound);
    const int goal_bins[] = {q.goal_yaw};
    EXPECT_NEAR(table.lowerBound(q.dx, q.dy, q.yaw, goal_bins), pathCost(path, p), 1e-3)
        << "from (" << q.dx << ", " << q.dy << ") yaw bin " << q.yaw << " to goal yaw bin " << q.goal_yaw;
  }
}

TEST(FreeSpaceCostToGoTest, AnyArrivalYawIsTheCheapestOfAllGoalYaws) {
  const YawLattice lattice(YawLatticeParams{});
  const FreeSpaceCostToGo table(lattice, 8, 4);
  std::vector<int> all(32);
  for (int b = 0; b < 32; ++b) all[b] = b;
  for (int yaw : {0, 5, 16, 27}) {
    double cheapest = std::numeric_limits<double>::infinity();
    for (int g = 0; g < 32; ++g) {
      const int one[] = {g};
      cheapest = std::min(cheapest, table.lowerBound(3, -2, yaw, one));
    }
    EXPECT_NEAR(table.lowerBound(3, -2, yaw, {}), cheapest, 1e-4);
    EXPECT_NEAR(table.lowerBound(3, -2, yaw, all), cheapest, 1e-4);
  }
}

TEST(FreeSpaceCostToGoTest, TurningAroundCostsALoopAndBeyondTheRadiusNothing) {
  const YawLattice lattice(YawLatticeParams{});
  const FreeSpaceCostToGo table(lattice, 8, 4);
  const int east[] = {0};
  // 1 m ahead facing the goal: the straight line. 1 m ahead facing away, to arrive facing
  // east: a loop, several metres.
  EXPECT_NEAR(table.lowerBound(-5, 0, 0, east), 1.0, 1e-4);
  EXPECT_GT(table.lowerBound(-5, 0, 16, east), 3.0);
  EXPECT_EQ(table.lowerBound(-9, 0, 16, east), 0.0);
}

TEST(FreeSpaceCostToGoTest, AGoalsTableFilledOnDemandEqualsTheLowerBound) {
  const YawLattice lattice(YawLatticeParams{});
  const FreeSpaceCostToGo table(lattice, 8, 4);
  const int goal_bins[] = {7, 8, 9};
  const GoalCostToGo goal = table.towards(goal_bins);
  for (int dy = -9; dy <= 9; dy += 3)
    for (int dx = -9; dx <= 9; dx += 2)
      for (int yaw = 0; yaw < 32; yaw += 5) {
        const double expected = float(table.lowerBound(dx, dy, yaw, goal_bins));
        EXPECT_EQ(goal.at(dx, dy, yaw), expected) << dx << " " << dy << " " << yaw;
        EXPECT_EQ(goal.at(dx, dy, yaw), expected);  // the second ask reads the filled entry
      }
  table.solveAll();  // solving ahead changes no value
  EXPECT_EQ(table.towards(goal_bins).at(-5, 2, 16), float(table.lowerBound(-5, 2, 16, goal_bins)));
}

}  // namespace
}  // namespace parallax::trajectory
