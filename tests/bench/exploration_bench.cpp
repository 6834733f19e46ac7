// Global tour solver: the open ATSP for N frontiers (N + 1 nodes with the drone). Fixed random
// instances: do not modify or the figures stop being comparable.

#include <benchmark/benchmark.h>

#include <numbers>
#include <random>

#include "core/exploration/global_tour.h"

namespace parallax::exploration {
namespace {

Eigen::MatrixXd instance(int n) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> xy(0.0, 15.0), yaw(-std::numbers::pi, std::numbers::pi);
  std::vector<Vec3> p(n);
  std::vector<double> psi(n);
  for (int i = 0; i < n; ++i) {
    p[i] = Vec3(xy(rng), xy(rng), 1.0);
    psi[i] = yaw(rng);
  }
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) c(i, j) = i == j ? 0.0 : connectionCost(p[i], psi[i], p[j], psi[j], (p[j] - p[i]).norm() * 1.2, TourCostParams{});
  return c;
}

void BM_GlobalTour(benchmark::State& state) {
  const Eigen::MatrixXd c = instance(static_cast<int>(state.range(0)) + 1);
  double cost = 0;
  for (auto _ : state) {
    const TourResult r = solveOpenTour(c, TourSolverParams{});
    cost = r.cost;
    benchmark::DoNotOptimize(r.order.data());
  }
  state.counters["tour_cost_s"] = cost;
}
BENCHMARK(BM_GlobalTour)->Arg(8)->Arg(12)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace parallax::exploration

BENCHMARK_MAIN();
