// The base node's workload assignment: hgrid cells to drones, every drone at once.
#include <benchmark/benchmark.h>

#include "core/fleet/cell_assignment.h"
#include "tests/support/assignment_instances.h"

namespace parallax {
namespace {

void BM_CellAssignment(benchmark::State& state) {
  const int drones = static_cast<int>(state.range(0)), cells = static_cast<int>(state.range(1));
  const fleet::AssignmentProblem pb = testing::randomAssignmentProblem(drones, cells, 42);
  const fleet::AssignmentParams params;
  for (auto _ : state) benchmark::DoNotOptimize(fleet::solveAssignment(pb, params));
}
BENCHMARK(BM_CellAssignment)->Args({2, 20})->Args({3, 30})->Args({3, 60})->Args({5, 60})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace parallax

BENCHMARK_MAIN();
