#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <numeric>
#include <random>

#include "core/exploration/global_tour.h"

namespace parallax::exploration {
namespace {

// Random asymmetric instance like the planner's: time lower bounds between random poses.
Eigen::MatrixXd randomInstance(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(0.0, 15.0), yaw(-std::numbers::pi, std::numbers::pi), detour(1.0, 1.6);
  std::vector<Vec3> p(n);
  std::vector<double> psi(n);
  for (int i = 0; i < n; ++i) {
    p[i] = Vec3(xy(rng), xy(rng), 1.0);
    psi[i] = yaw(rng);
  }
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      c(i, j) = i == j ? 0.0 : connectionCost(p[i], psi[i], p[j], psi[j], (p[j] - p[i]).norm() * detour(rng), TourCostParams{});
    }
  }
  return c;
}

double bruteForce(const Eigen::MatrixXd& c) {
  std::vector<int> rest(c.rows() - 1);
  std::iota(rest.begin(), rest.end(), 1);
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<int> order{0};
    order.insert(order.end(), rest.begin(), rest.end());
    best = std::min(best, openTourCost(c, order));
  } while (std::next_permutation(rest.begin(), rest.end()));
  return best;
}

TEST(GlobalTourTest, HeldKarpMatchesBruteForce) {
  for (int n = 2; n <= 8; ++n) {
    for (std::uint64_t seed = 0; seed < 4; ++seed) {
      const Eigen::MatrixXd c = randomInstance(n, seed * 31 + n);
      const TourResult r = solveOpenTourExact(c);
      EXPECT_NEAR(r.cost, bruteForce(c), 1e-9) << n << " " << seed;
      EXPECT_NEAR(openTourCost(c, r.order), r.cost, 1e-9);
      EXPECT_EQ(r.order.front(), 0);
    }
  }
}

TEST(GlobalTourTest, HeuristicIsWithinOnePercentOfExactUpToThirteenNodes) {
  double worst = 0.0;
  for (int n = 5; n <= 13; ++n) {
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      const Eigen::MatrixXd c = randomInstance(n, 1000 + seed * 17 + n);
      const double exact = solveOpenTourExact(c).cost;
      TourSolverParams p;
      p.time_budget_ms = 1e9;  // bounded by iterations: the result must not depend on the machine
      const TourResult h = solveOpenTourHeuristic(c, p);
      const double gap = (h.cost - exact) / exact;
      worst = std::max(worst, gap);
      EXPECT_LE(gap, 0.01) << "n = " << n << ", seed " << seed;
      // A valid permutation starting at the drone.
      std::vector<int> sorted = h.order;
      std::sort(sorted.begin(), sorted.end());
      for (int k = 0; k < n; ++k) ASSERT_EQ(sorted[k], k);
      EXPECT_EQ(h.order.front(), 0);
    }
  }
  RecordProperty("worst_gap", std::to_string(worst));
}

TEST(GlobalTourTest, SolverUsesExactUpToTheThresholdAndHeuristicBeyond) {
  EXPECT_TRUE(solveOpenTour(randomInstance(10, 1), TourSolverParams{}).exact);
  const TourResult big = solveOpenTour(randomInstance(40, 1), TourSolverParams{});
  EXPECT_FALSE(big.exact);
  EXPECT_EQ(big.order.size(), 40u);
}

TEST(GlobalTourTest, IntermediateYawChargesTurningTowardsTheFlightDirection) {
  TourCostParams p;  // 1 m/s, 0.9 rad/s
  // 1 m ahead on x, both yaws pointing +y: FUEL's bound ignores the turn (1 s), the paper's
  // charges turning to +x and back (pi / 0.9 s).
  const double with_gamma = connectionCost(Vec3(0, 0, 1), std::numbers::pi / 2, Vec3(1, 0, 1), std::numbers::pi / 2, 1.0, p);
  p.intermediate_yaw = false;
  const double without = connectionCost(Vec3(0, 0, 1), std::numbers::pi / 2, Vec3(1, 0, 1), std::numbers::pi / 2, 1.0, p);
  EXPECT_NEAR(without, 1.0, 1e-12);
  EXPECT_NEAR(with_gamma, std::numbers::pi / 0.9, 1e-9);
}

}  // namespace
}  // namespace parallax::exploration
