// Mapping benchmarks on the industrial scene along a fixed flight (the square of
// `parallax frontiers`): depth insertion, ESDF update (windowed against full recompute), and
// frontier update with pair sampling and scoring. Inputs are fixed: do not modify or the
// figures stop being comparable.

#include <benchmark/benchmark.h>

#include <algorithm>

#include "core/exploration/exploration_map.h"
#include "core/trajectory/yaw_aware_astar.h"
#include "drivers/sim/renderer.h"

namespace parallax {
namespace {

struct Flight {
  sim::Scene scene = sim::loadScene(sim::resolveScenePath("industrial", PARALLAX_BENCH_RESOURCE_DIR));
  geometry::CameraIntrinsics K = geometry::CameraParams{}.intrinsics();
  std::vector<Pose> poses;
  std::vector<DepthImage> depths;
  Flight() {
    const sim::EmbreeRenderer renderer(scene, sim::RenderParams{});
    // 48 views: along the square (1,1)-(4.5,1)-(4.5,4.5)-(1,4.5) at 1 m, looking ahead.
    const Vec3 corners[] = {{1, 1, 1}, {4.5, 1, 1}, {4.5, 4.5, 1}, {1, 4.5, 1}};
    for (int side = 0; side < 4; ++side) {
      const Vec3 a = corners[side], b = corners[(side + 1) % 4];
      const double yaw = std::atan2((b - a).y(), (b - a).x());
      for (int k = 0; k < 12; ++k) {
        poses.push_back(cameraPoseFromBody(a + (b - a) * (k / 12.0), yaw, 0.0));
        DepthImage d;
        renderer.render(poses.back(), K, nullptr, &d, 0);
        depths.push_back(std::move(d));
      }
    }
  }
};

const Flight& flight() {
  static const Flight f;
  return f;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

void BM_MappingPipelinePerImage(benchmark::State& state) {
  const Flight& f = flight();
  std::vector<double> insert, esdf, frontier, sample;
  for (auto _ : state) {
    exploration::ExplorationMap world(f.scene.box.min, f.scene.box.max, f.K, 0.0, exploration::ExplorationMapParams{});
    for (std::size_t i = 0; i < f.poses.size(); ++i) {
      const auto t = world.integrateDepth(f.depths[i], f.poses[i], f.K);
      insert.push_back(t.insert_ms);
      esdf.push_back(t.esdf_ms);
      frontier.push_back(t.frontier_ms);
      sample.push_back(t.sample_ms);
    }
  }
  state.counters["insert_median_ms"] = median(insert);
  state.counters["esdf_median_ms"] = median(esdf);
  state.counters["frontier_median_ms"] = median(frontier);
  state.counters["of_which_pairs_median_ms"] = median(sample);
}
BENCHMARK(BM_MappingPipelinePerImage)->Unit(benchmark::kMillisecond)->Iterations(3);

// Argument: 1 = an unknown voxel must be seen whole to become free (the default), 0 = plain misses.
// The map starts empty and fills as the flight's images are inserted over and over.
void BM_DepthInsertion(benchmark::State& state) {
  const Flight& f = flight();
  map::OccupancyMapParams params;
  params.free_requires_whole_voxel_seen = state.range(0) != 0;
  map::OccupancyMap m(f.scene.box.min, f.scene.box.max, params);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.insertDepth(f.depths[i % f.depths.size()], f.poses[i % f.poses.size()], f.K));
    ++i;
  }
}
BENCHMARK(BM_DepthInsertion)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_EsdfFullRecompute(benchmark::State& state) {
  const Flight& f = flight();
  map::OccupancyMap m(f.scene.box.min, f.scene.box.max, map::OccupancyMapParams{});
  for (std::size_t i = 0; i < f.poses.size(); ++i) m.insertDepth(f.depths[i], f.poses[i], f.K);
  map::Esdf esdf(m, map::EsdfParams{});
  for (auto _ : state) esdf.recomputeAll();
}
BENCHMARK(BM_EsdfFullRecompute)->Unit(benchmark::kMillisecond);

// Across the mapped square: from the start corner, facing +x, to the opposite corner facing +y
// (a 90 deg turn that the yaw-aware search must fly, not spin).
void searchAcrossTheSquare(benchmark::State& state, bool yaw_aware) {
  const Flight& f = flight();
  map::OccupancyMap m(f.scene.box.min, f.scene.box.max, map::OccupancyMapParams{});
  for (std::size_t i = 0; i < f.poses.size(); ++i) m.insertDepth(f.depths[i], f.poses[i], f.K);
  const map::Esdf esdf(m, map::EsdfParams{});
  const trajectory::YawAwareAStar astar(m, esdf, trajectory::YawAwareAStarParams{});
  const trajectory::PoseWaypoint start{Vec3(1.5, 1.2, 1.0), 0.0}, goal{Vec3(4.3, 4.0, 1.0), 1.5708};
  trajectory::YawPath path;
  for (auto _ : state) {
    path = yaw_aware ? astar.search(start, goal) : astar.searchPosition(start, goal);
    benchmark::DoNotOptimize(path.waypoints.data());
  }
  state.counters["found"] = path.status == trajectory::SearchStatus::kFound;
  state.counters["expansions"] = path.expansions;
  state.counters["length_m"] = path.length_m;
}

void BM_YawAwareAStar(benchmark::State& state) { searchAcrossTheSquare(state, true); }
BENCHMARK(BM_YawAwareAStar)->Unit(benchmark::kMillisecond);

// The position search (no yaw) that runs before the yaw-aware one in `astar` mode.
void BM_PositionSearch(benchmark::State& state) { searchAcrossTheSquare(state, false); }
BENCHMARK(BM_PositionSearch)->Unit(benchmark::kMillisecond);

// The A*'s unknown-space test (18 rays of 0.25 m), on a lattice of points over the flight's map.
void BM_UnknownWithin(benchmark::State& state) {
  const Flight& f = flight();
  map::OccupancyMap m(f.scene.box.min, f.scene.box.max, map::OccupancyMapParams{});
  for (std::size_t i = 0; i < f.poses.size(); ++i) m.insertDepth(f.depths[i], f.poses[i], f.K);
  std::vector<Vec3> points;
  for (double x = 0.53; x < 5.5; x += 0.2)
    for (double y = 0.53; y < 5.5; y += 0.2)
      for (double z = 0.33; z < 2.0; z += 0.2) points.emplace_back(x, y, z);
  int unknown = 0;
  for (auto _ : state) {
    unknown = 0;
    for (const Vec3& p : points) unknown += m.unknownWithin(p, 0.25);
    benchmark::DoNotOptimize(unknown);
  }
  state.counters["points"] = double(points.size());
  state.counters["unknown"] = unknown;
  state.SetItemsProcessed(state.iterations() * std::int64_t(points.size()));
}
BENCHMARK(BM_UnknownWithin)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace parallax

BENCHMARK_MAIN();
