// The operator's view of a running mission (SimMission::snapshot, as the GUI's worker publishes
// it up to 10 times a second): a 3-drone industrial mission on the oracle, flown to its end
// once per run. With the map unchanged since the last snapshot the occupied voxels are shared;
// BM_OccupiedCopy is what each publish paid for them before (a copy of every voxel centre).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "tests/bench/bench_mission.h"

namespace parallax::app {
namespace {

const SimMission& flownMission() {
  static const std::unique_ptr<SimMission> mission = [] {
    auto m = std::make_unique<SimMission>(bench::defaultConfig(), bench::industrialFleet());
    m->run();
    return m;
  }();
  return *mission;
}

void BM_SnapshotWithMap(benchmark::State& state) {
  const SimMission& mission = flownMission();
  std::size_t voxels = 0;
  for (auto _ : state) {
    const auto s = mission.snapshot(true);
    voxels = s->occupiedVoxels().size();
    benchmark::DoNotOptimize(s.get());
  }
  state.counters["voxels"] = static_cast<double>(voxels);
}
BENCHMARK(BM_SnapshotWithMap)->Unit(benchmark::kMillisecond);

void BM_SnapshotWithoutMap(benchmark::State& state) {
  const SimMission& mission = flownMission();
  for (auto _ : state) benchmark::DoNotOptimize(mission.snapshot(false).get());
}
BENCHMARK(BM_SnapshotWithoutMap)->Unit(benchmark::kMillisecond);

void BM_OccupiedCopy(benchmark::State& state) {
  const SimMission& mission = flownMission();
  for (auto _ : state) benchmark::DoNotOptimize(mission.map().map().occupiedCenters());
}
BENCHMARK(BM_OccupiedCopy)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace parallax::app

BENCHMARK_MAIN();
