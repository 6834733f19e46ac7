// Perception benchmarks: depth from a viewpoint pair (640 x 480), the target being
// <= 150 ms per pair on the 2-core machine. Inputs are fixed: do not modify or the figures stop
// being comparable.

#include <benchmark/benchmark.h>

#include <cmath>

#include "core/common/allocator.h"
#include "core/perception/pair_depth_estimator.h"
#include "drivers/sim/renderer.h"
#include "drivers/sim/sim_world.h"
#include "tests/support/test_scenes.h"

namespace parallax::perception {
namespace {

geometry::CameraIntrinsics camera() { return geometry::CameraParams{}.intrinsics(); }

struct Pair {
  RgbImage reference, other;
  Pose T_W_reference, T_W_other;
};

Pair renderPair(const sim::Scene& scene, const Pose& T_W_reference, const Pose& T_W_other) {
  const sim::EmbreeRenderer renderer(scene, sim::RenderParams{});
  Pair p{{}, {}, T_W_reference, T_W_other};
  renderer.render(T_W_reference, camera(), &p.reference, nullptr, 1);
  renderer.render(T_W_other, camera(), &p.other, nullptr, 2);
  return p;
}

void runPair(benchmark::State& state, const Pair& p) {
  PairDepthParams params;
  params.threads = static_cast<int>(state.range(0));
  const PairDepthEstimator estimator(camera(), params);
  double flow_ms = 0.0, triangulation_ms = 0.0, density = 0.0;
  for (auto _ : state) {
    const PairDepth d = estimator.estimate(p.reference, p.T_W_reference, p.other, p.T_W_other);
    flow_ms += d.flow_ms;
    triangulation_ms += d.triangulation_ms;
    density += double(d.valid) / double(d.depth.size());
    benchmark::DoNotOptimize(d.depth.data());
  }
  const double n = double(state.iterations());
  state.counters["flow_ms"] = flow_ms / n;
  state.counters["triangulation_ms"] = triangulation_ms / n;
  state.counters["valid_share"] = density / n;
}

// The rich-texture wall 3 m ahead, two views 0.5 m apart sideways (a planned pair's geometry).
void BM_PairDepthLateralWall(benchmark::State& state) {
  static const Pair pair = renderPair(test::wallScene(5.0), cameraPoseFromBody(Vec3(2.0, 0.0, 1.5), 0.0, 0.0),
                                      cameraPoseFromBody(Vec3(2.0, -0.5, 1.5), 0.0, 0.0));
  runPair(state, pair);
}
BENCHMARK(BM_PairDepthLateralWall)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The industrial yard, two views 0.5 m apart along the flight direction (a stream pair).
void BM_PairDepthForwardIndustrial(benchmark::State& state) {
  static const Pair pair = [] {
    const sim::Scene scene = sim::loadScene(sim::resolveScenePath("industrial", PARALLAX_BENCH_RESOURCE_DIR));
    return renderPair(scene, cameraPoseFromBody(Vec3(7.0, 2.0, 1.0), 1.6, 0.3),
                      cameraPoseFromBody(Vec3(7.0 + 0.5 * std::cos(1.6), 2.0 + 0.5 * std::sin(1.6), 1.0), 1.6, 0.3));
  }();
  runPair(state, pair);
}
BENCHMARK(BM_PairDepthForwardIndustrial)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace parallax::perception

// As the app's main() does (core/common/allocator.h): the figures are the app's.
int main(int argc, char** argv) {
  parallax::keepLargeAllocationsInHeap();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
