// Simulator benchmarks: render rate (RGB + depth, 640 x 480, industrial scene) and the
// physics step rate. Inputs are fixed: do not modify or the figures stop being comparable.

#include <benchmark/benchmark.h>

#include "drivers/sim/sim_world.h"

namespace parallax::sim {
namespace {

const Scene& industrial() {
  static const Scene scene = loadScene(resolveScenePath("industrial", PARALLAX_BENCH_RESOURCE_DIR));
  return scene;
}

// Eight poses around the yard, looking across it (fixed: keeps runs comparable).
constexpr double kPoses[8][4] = {{1, 1, 1.2, 0.8},  {7, 2, 1.0, 1.6},   {13, 4, 1.5, 2.5}, {12, 12, 1.2, -2.4},
                                 {4, 11, 1.0, -0.5}, {7.5, 7.5, 2.5, 0.3}, {2, 8, 1.0, 0.0}, {10, 9, 1.8, 3.0}};

void BM_RenderRgbAndDepth(benchmark::State& state) {
  RenderParams params;
  params.threads = static_cast<int>(state.range(0));
  const EmbreeRenderer renderer(industrial(), params);
  const auto K = geometry::CameraParams{}.intrinsics();
  RgbImage rgb;
  DepthImage depth;
  int i = 0;
  for (auto _ : state) {
    const auto& p = kPoses[i++ % 8];
    renderer.render(cameraPoseFromBody(Vec3(p[0], p[1], p[2]), p[3], 0.0), K, &rgb, &depth, i);
    benchmark::DoNotOptimize(rgb.data());
  }
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderRgbAndDepth)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderDepthOnly(benchmark::State& state) {
  const EmbreeRenderer renderer(industrial(), RenderParams{});
  const auto K = geometry::CameraParams{}.intrinsics();
  DepthImage depth;
  int i = 0;
  for (auto _ : state) {
    const auto& p = kPoses[i++ % 8];
    renderer.render(cameraPoseFromBody(Vec3(p[0], p[1], p[2]), p[3], 0.0), K, nullptr, &depth, 0);
    benchmark::DoNotOptimize(depth.data());
  }
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderDepthOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

// One physics step (200 Hz) of N drones with collision checks and sensor sampling, no images.
void BM_SimulatorStep(benchmark::State& state) {
  SimParams params;
  params.start_airborne = true;
  params.sensors.stream_images = false;
  const int drones = static_cast<int>(state.range(0));
  SimWorld world(industrial(), params, drones);
  const Duration dt = fromSeconds(1.0 / params.physics_rate_hz);
  std::int64_t k = 0;
  for (auto _ : state) {
    if (k++ % 20 == 0) {
      for (int d = 0; d < drones; ++d) world.command(d, VelocityCommand{world.now(), Vec3(0.05, 0.05, 0), 0.05});
    }
    world.tick(world.now() + dt);
  }
  state.counters["steps_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] =
      benchmark::Counter(double(state.iterations()) / params.physics_rate_hz, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatorStep)->Arg(1)->Arg(3);

}  // namespace
}  // namespace parallax::sim

BENCHMARK_MAIN();
