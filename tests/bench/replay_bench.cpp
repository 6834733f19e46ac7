// Replay of a recorded mission (`parallax replay`): reading the log, and a seek (the picture of
// one moment rebuilt from the log). The log is a 3-drone industrial mission on the oracle,
// flown to its end once per run of the benchmark (seed 1), or the file in PARALLAX_REPLAY_LOG.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <unistd.h>

#include "app/recorded_mission.h"
#include "tests/bench/bench_mission.h"

namespace parallax::app {
namespace {

std::filesystem::path recordedLog() {
  static const std::filesystem::path log = [] {
    if (const char* given = std::getenv("PARALLAX_REPLAY_LOG")) return std::filesystem::path(given);
    const auto dir = std::filesystem::temp_directory_path() / ("parallax_replay_bench_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    SimMission mission(bench::defaultConfig(), bench::industrialFleet());
    mission.recordTo(dir / "mission.mcap");
    mission.run();
    mission.writeOutputs(dir);
    return dir / "mission.mcap";
  }();
  return log;
}

void BM_ReplayLoad(benchmark::State& state) {
  const auto log = recordedLog();
  for (auto _ : state) {
    auto replay = RecordedMission::load(log);
    benchmark::DoNotOptimize(replay.get());
  }
  state.counters["log_MB"] = static_cast<double>(std::filesystem::file_size(log)) / 1e6;
}
BENCHMARK(BM_ReplayLoad)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ReplaySeek(benchmark::State& state) {
  const auto replay = RecordedMission::load(recordedLog());
  // Sixteen moments across the mission, in turn: each seek rebuilds its picture from scratch.
  constexpr int kMoments = 16;
  int i = 0;
  std::size_t voxels = 0;
  for (auto _ : state) {
    const double t = replay->startTime() + (replay->endTime() - replay->startTime()) * (i++ % kMoments + 1) / kMoments;
    const auto snapshot = replay->snapshotAt(t);
    voxels = snapshot->occupiedVoxels().size();
    benchmark::DoNotOptimize(snapshot.get());
  }
  state.counters["mission_s"] = replay->endTime();
  state.counters["voxels_at_end"] = static_cast<double>(voxels);
}
BENCHMARK(BM_ReplaySeek)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace parallax::app

BENCHMARK_MAIN();
