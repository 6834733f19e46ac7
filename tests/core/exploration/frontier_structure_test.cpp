#include <gtest/gtest.h>

#include <numbers>
#include <set>

#include "core/exploration/exploration_map.h"
#include "core/exploration/frontier_structure.h"
#include "drivers/sim/renderer.h"
#include "tests/support/test_scenes.h"

namespace parallax::exploration {
namespace {

using map::VoxelState;

// Free rays of maximum length in every direction from `origin`: a known ball of 4.5 m.
map::MapChanges carveBall(map::OccupancyMap& m, const Vec3& origin) {
  std::vector<Vec3> far;
  const int n_theta = 150, n_phi = 300;
  for (int i = 0; i < n_theta; ++i) {
    const double theta = std::numbers::pi * (i + 0.5) / n_theta;
    for (int j = 0; j < n_phi; ++j) {
      const double phi = 2 * std::numbers::pi * j / n_phi;
      far.push_back(origin + 10.0 * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  return m.insertPointCloud(far, origin);
}

struct World {
  map::OccupancyMap map{Vec3(0, 0, 0), Vec3(14, 10, 3), map::OccupancyMapParams{}};
  map::Esdf esdf{map, map::EsdfParams{}};
  PairSampler sampler{map, esdf, geometry::CameraParams{}.intrinsics(), 0.0, PairSamplerParams{}};
  FrontierStructure frontiers{map, sampler, FrontierParams{}};
  FrontierUpdateStats insert(const map::MapChanges& c) {
    esdf.update(c);
    return frontiers.update(c);
  }
};

std::set<std::int64_t> allCells(const FrontierStructure& fs) {
  std::set<std::int64_t> out;
  for (const auto& [id, f] : fs.frontiers()) out.insert(f.cells.begin(), f.cells.end());
  return out;
}

TEST(FrontierStructureTest, TheBoundaryOfAKnownBallIsFrontierSplitIntoSmallClusters) {
  World w;
  const Vec3 origin(5, 5, 1.5);
  w.insert(carveBall(w.map, origin));
  ASSERT_FALSE(w.frontiers.frontiers().empty());
  for (const auto& [id, f] : w.frontiers.frontiers()) {
    for (const std::int64_t a : f.cells) {
      const map::VoxelIndex v = w.map.grid().fromAddress(a);
      ASSERT_TRUE(w.frontiers.isFrontierCell(v));
      const double r = (w.map.grid().center(v) - origin).norm();
      EXPECT_NEAR(r, 4.45, 0.2);  // the last free shell before unknown
    }
    if (f.cells.size() >= 100) {
      for (const Vec3& c : f.downsampled) EXPECT_LE((c - f.mean).head<2>().norm(), 2.0 + 0.3) << "not split";
      // The PCA normal points outwards, into unknown space.
      EXPECT_GT(f.normal.dot((f.mean - origin).normalized()), 0.5) << id;
    }
  }
  EXPECT_GE(w.frontiers.frontiers().size(), 8u);
}

TEST(FrontierStructureTest, IncrementalDetectionEqualsDetectionFromScratch) {
  World w;
  w.insert(carveBall(w.map, Vec3(4, 5, 1.5)));
  const auto stats = w.insert(carveBall(w.map, Vec3(8, 5, 1.5)));
  EXPECT_GT(stats.removed, 0) << "frontiers swallowed by the second ball must go";
  const std::set<std::int64_t> incremental = allCells(w.frontiers);
  FrontierStructure fresh(w.map, w.sampler, FrontierParams{});
  fresh.rebuild();
  EXPECT_EQ(incremental, allCells(fresh));
  // Every voxel of every frontier is still a frontier voxel.
  for (const std::int64_t a : incremental) EXPECT_TRUE(w.frontiers.isFrontierCell(w.map.grid().fromAddress(a)));
}

TEST(FrontierStructureTest, FrontierIsRemovedWhenItsCellsBecomeKnown) {
  World w;
  w.insert(carveBall(w.map, Vec3(4, 5, 1.5)));
  const std::size_t before = w.frontiers.frontiers().size();
  ASSERT_GT(before, 0u);
  // Make everything known: a wall of free rays covering the whole box.
  for (const Vec3& o : {Vec3(1, 1, 1.5), Vec3(1, 9, 1.5), Vec3(13, 1, 1.5), Vec3(13, 9, 1.5), Vec3(7, 5, 1.5), Vec3(10, 5, 1.5), Vec3(7, 1, 1.5), Vec3(7, 9, 1.5)}) {
    w.insert(carveBall(w.map, o));
  }
  EXPECT_LT(w.map.count(VoxelState::kUnknown), w.map.grid().size() / 50);
  for (const auto& [id, f] : w.frontiers.frontiers()) {
    for (const std::int64_t a : f.cells) EXPECT_TRUE(w.frontiers.isFrontierCell(w.map.grid().fromAddress(a)));
  }
}

TEST(FrontierStructureTest, FrontiersGetReconstructablePairsAndUnobservableOnesAreDormant) {
  World w;
  w.insert(carveBall(w.map, Vec3(5, 5, 1.5)));
  const auto active = w.frontiers.active();
  ASSERT_FALSE(active.empty());
  for (const Frontier* f : active) {
    ASSERT_FALSE(f->pairs.empty());
    EXPECT_GE(f->pairs.front().score.h, PairSamplerParams{}.min_score);
    for (std::size_t i = 1; i < f->pairs.size(); ++i) EXPECT_GE(f->pairs[i - 1].score.h, f->pairs[i].score.h);
  }
  for (const Frontier* f : w.frontiers.dormant()) EXPECT_TRUE(f->pairs.empty());
}

// ---- sampling invariants ----

struct WallWorld {
  // Half-known room: the wall scene seen once from x = 1.3.
  map::OccupancyMap map{Vec3(-2, -3, 0), Vec3(6, 3, 3), map::OccupancyMapParams{}};
  map::Esdf esdf{map, map::EsdfParams{}};
  WallWorld() {
    sim::Scene scene = test::wallScene(5.0);
    sim::EmbreeRenderer r(scene, sim::RenderParams{});
    const auto K = geometry::CameraParams{}.intrinsics();
    for (double yaw : {0.0, 0.5, -0.5}) {
      const Pose T = cameraPoseFromBody(Vec3(1.3, 0, 1.4), yaw, 0.0);
      DepthImage depth;
      r.render(T, K, nullptr, &depth, 0);
      esdf.update(map.insertDepth(depth, T, K));
    }
  }
};

void checkInvariants(SamplingMode mode, bool line_yaw_towards_frontier = false) {
  WallWorld w;
  PairSamplerParams params;
  params.mode = mode;
  params.line_yaw_towards_frontier = line_yaw_towards_frontier;
  // Keep every line pair: the invariants must hold for all, not only for the best-scoring.
  if (mode == SamplingMode::kLine) params.line_min_score = 0.0;
  const auto K = geometry::CameraParams{}.intrinsics();
  PairSampler sampler(w.map, w.esdf, K, 0.0, params);
  FrontierStructure fs(w.map, sampler, FrontierParams{});
  fs.rebuild();
  const double half_fov = 0.5 * geometry::PinholeCamera(K).horizontalFov();
  int pairs = 0, line_pairs = 0;
  for (const Frontier* f : fs.active()) {
    for (const ViewpointPair& p : f->pairs) {
      ++pairs;
      for (const Viewpoint* v : {&p.first, &p.second}) {
        EXPECT_TRUE(sampler.validPosition(v->position));
        EXPECT_GE(w.esdf.distance(v->position), params.clearance_m);
        EXPECT_TRUE(w.map.grid().containsPoint(v->position));
        EXPECT_GE(double(v->visible.size()), params.min_visible_fraction * double(f->downsampled.size()));
        EXPECT_EQ(sampler.visibleCells(f->geometry(), v->position, v->yaw_rad), v->visible);
      }
      if (p.sampled_by == SamplingMode::kLine) {
        ++line_pairs;
        const Vec3 travel = p.second.position - p.first.position;
        const double travel_yaw = std::atan2(travel.y(), travel.x());
        for (const Viewpoint* v : {&p.first, &p.second}) {
          const Vec3 to = f->mean - v->position;
          EXPECT_LE(std::abs(angleDiff(v->yaw_rad, travel_yaw)), half_fov) << "flight direction out of view";
          const double off_frontier = std::abs(angleDiff(v->yaw_rad, std::atan2(to.y(), to.x())));
          EXPECT_LE(off_frontier, half_fov) << "frontier out of view";
          if (line_yaw_towards_frontier) {
            // Turned to the frontier as far as the flight direction, at the margin's edge, allows.
            const double between = std::abs(angleDiff(std::atan2(to.y(), to.x()), travel_yaw));
            const double margin = half_fov - params.fov_margin_deg * std::numbers::pi / 180.0;
            EXPECT_NEAR(off_frontier, std::max(0.0, between - margin), 1e-9);
          }
        }
      }
      if (mode == SamplingMode::kUniform) {
        EXPECT_EQ(p.sampled_by, SamplingMode::kUniform);
      }
    }
  }
  EXPECT_GT(pairs, 0);
  if (mode == SamplingMode::kLine) {
    EXPECT_EQ(line_pairs, pairs);
  }
}

TEST(PairSamplerTest, UniformCandidatesAreValidAndCoverTheFrontier) { checkInvariants(SamplingMode::kUniform); }
TEST(PairSamplerTest, LinePairsKeepBothFlightDirectionAndFrontierInView) { checkInvariants(SamplingMode::kLine); }
TEST(PairSamplerTest, CombinedModeSatisfiesBoth) { checkInvariants(SamplingMode::kCombined); }
TEST(PairSamplerTest, LineYawsTurnedToTheFrontierKeepTheFlightDirectionInView) {
  checkInvariants(SamplingMode::kLine, true);
}

// A known ball of 4.5 m around (3, 5, 1.5) in a 3 m high box, and a frontier patch near its
// top, facing +x: its centre (z = 2.8 m) is above the highest viewpoint (3 m less the 0.3 m
// ceiling margin).
struct HighFrontierWorld {
  map::OccupancyMap map{Vec3(0, 0, 0), Vec3(14, 10, 3), map::OccupancyMapParams{}};
  map::Esdf esdf{map, map::EsdfParams{}};
  FrontierGeometry frontier;
  HighFrontierWorld() {
    esdf.update(carveBall(map, Vec3(3, 5, 1.5)));
    for (double y = 4.0; y <= 6.0 + 1e-9; y += 0.2)
      for (double z : {2.65, 2.75, 2.85, 2.95}) frontier.cells.emplace_back(6.8, y, z);
    for (const Vec3& c : frontier.cells) frontier.mean += c / double(frontier.cells.size());
    frontier.normal = Vec3::UnitX();
    frontier.principal = Vec3::UnitY();
    frontier.extent_m = 1.0;
  }
  std::vector<ViewpointPair> linePairs(const std::vector<double>& height_offsets) const {
    PairSamplerParams params;
    params.mode = SamplingMode::kLine;
    params.line_min_score = 0.0;
    params.line_height_offsets_m = height_offsets;
    return PairSampler(map, esdf, geometry::CameraParams{}.intrinsics(), 0.0, params).sample(frontier);
  }
};

TEST(PairSamplerTest, LinesBelowTheFrontierReachOneAboveTheHighestViewpoint) {
  const HighFrontierWorld w;
  EXPECT_TRUE(w.linePairs({0.0}).empty()) << "no viewpoint at the frontier's own height";
  const std::vector<ViewpointPair> pairs = w.linePairs({0.0, -0.4});
  ASSERT_FALSE(pairs.empty());
  for (const ViewpointPair& p : pairs) {
    EXPECT_EQ(p.sampled_by, SamplingMode::kLine);
    for (const Viewpoint* v : {&p.first, &p.second}) EXPECT_NEAR(v->position.z(), w.frontier.mean.z() - 0.4, 1e-9);
  }
}

TEST(PairSamplerTest, TheLineThresholdDecidesWhenCombinedModeFallsBackToUniform) {
  WallWorld w;
  const auto K = geometry::CameraParams{}.intrinsics();
  PairSamplerParams lines_always, lines_never;
  lines_always.line_min_score = 0.0;
  lines_never.line_min_score = 1.0;
  const auto pairsBy = [&](const PairSamplerParams& params, SamplingMode mode) {
    PairSampler sampler(w.map, w.esdf, K, 0.0, params);
    FrontierStructure fs(w.map, sampler, FrontierParams{});
    fs.rebuild();
    int n = 0;
    for (const Frontier* f : fs.active())
      for (const ViewpointPair& p : f->pairs) n += p.sampled_by == mode ? 1 : 0;
    return n;
  };
  EXPECT_GT(pairsBy(lines_always, SamplingMode::kLine), 0);
  EXPECT_EQ(pairsBy(lines_never, SamplingMode::kLine), 0);
  EXPECT_GT(pairsBy(lines_never, SamplingMode::kUniform), 0);
}

// The corridor scene seen from its mouth: the corridor is known up to the ray length.
struct CorridorWorld {
  map::OccupancyMap map{Vec3(-4, -3, 0), Vec3(10, 3, 3), map::OccupancyMapParams{}};
  map::Esdf esdf{map, map::EsdfParams{}};
  CorridorWorld() {
    sim::Scene scene = test::corridorScene();
    sim::EmbreeRenderer r(scene, sim::RenderParams{});
    const auto K = geometry::CameraParams{}.intrinsics();
    for (double z : {1.0, 1.5, 2.0}) {
      for (double yaw : {0.0, 0.6, -0.6}) {
        const Pose T = cameraPoseFromBody(Vec3(-2.0, 0, z), yaw, 0.0);
        DepthImage depth;
        r.render(T, K, nullptr, &depth, 0);
        esdf.update(map.insertDepth(depth, T, K));
      }
    }
  }
};

bool insideCorridor(const Vec3& p) { return p.x() > 0.0 && std::abs(p.y()) < 0.6; }

std::vector<int> dormantInsideCorridor(const FrontierStructure& fs) {
  std::vector<int> ids;
  for (const Frontier* f : fs.dormant()) {
    if (f->cells.size() >= std::size_t(FrontierParams{}.min_cluster_cells) && insideCorridor(f->mean)) ids.push_back(f->id);
  }
  return ids;
}

// The corridor's width leaves the rings' 15-degree rays no room for a pair; the second pass's
// lattice finds the narrow free band and pairs in it.
TEST(FrontierStructureTest, TheLatticePassGivesACorridorsFrontierThePairsTheRingsMiss) {
  CorridorWorld w;
  const auto K = geometry::CameraParams{}.intrinsics();
  const PairSamplerParams params;
  PairSampler sampler(w.map, w.esdf, K, 0.0, params);
  FrontierStructure fs(w.map, sampler, FrontierParams{});
  fs.rebuild();
  const std::vector<int> dormant = dormantInsideCorridor(fs);
  ASSERT_FALSE(dormant.empty()) << "no frontier in the corridor left without a pair";

  const FrontierUpdateStats pass = fs.reviveByLattice();
  EXPECT_GE(pass.lattice_revived, 1);
  int revived_inside = 0;
  for (int id : dormant) {
    const Frontier* f = fs.find(id);
    ASSERT_NE(f, nullptr);
    if (f->dormant) continue;
    ++revived_inside;
    for (const ViewpointPair& p : f->pairs) {
      EXPECT_GE(p.score.h, params.min_score);
      for (const Viewpoint* v : {&p.first, &p.second}) {
        EXPECT_TRUE(sampler.validPosition(v->position));
        if (v->position.x() > 0.0) {
          // One voxel of slack: the ESDF measures between voxel centres.
          EXPECT_LT(std::abs(v->position.y()), 0.6 - params.clearance_m + 0.1) << "outside the corridor's free band";
        }
        EXPECT_EQ(sampler.visibleCells(f->geometry(), v->position, v->yaw_rad), v->visible);
      }
    }
  }
  EXPECT_GE(revived_inside, 1);
  EXPECT_EQ(fs.reviveByLattice().lattice_revived, 0) << "each frontier is tried once until the space around it changes";
}

TEST(FrontierStructureTest, TheLatticePassBelongsToTheCombinedModeOnly) {
  CorridorWorld w;
  const auto K = geometry::CameraParams{}.intrinsics();
  PairSamplerParams uniform;
  uniform.mode = SamplingMode::kUniform;
  PairSamplerParams off;
  off.lattice_step_m = 0.0;
  for (const PairSamplerParams& params : {uniform, off}) {
    PairSampler sampler(w.map, w.esdf, K, 0.0, params);
    FrontierStructure fs(w.map, sampler, FrontierParams{});
    fs.rebuild();
    ASSERT_FALSE(dormantInsideCorridor(fs).empty());
    EXPECT_EQ(fs.reviveByLattice().lattice_revived, 0);
  }
}

TEST(PairSamplerTest, NoneModeGivesSingleViewpoints) {
  WallWorld w;
  PairSamplerParams params;
  params.evaluation = PairEvaluation::kNone;
  PairSampler sampler(w.map, w.esdf, geometry::CameraParams{}.intrinsics(), 0.0, params);
  FrontierStructure fs(w.map, sampler, FrontierParams{});
  fs.rebuild();
  ASSERT_FALSE(fs.active().empty());
  for (const Frontier* f : fs.active()) {
    for (const ViewpointPair& p : f->pairs) {
      EXPECT_TRUE(p.single);
      EXPECT_EQ(p.first.position, p.second.position);
    }
  }
}

}  // namespace
}  // namespace parallax::exploration

namespace parallax::exploration {
namespace {

TEST(FrontierStructureTest, TheInsideOfTheIndustrialPipeIsDormant) {
  const sim::Scene scene = sim::loadScene(sim::resolveScenePath("industrial", PARALLAX_TEST_RESOURCE_DIR));
  const sim::EmbreeRenderer renderer(scene, sim::RenderParams{});
  const auto K = geometry::CameraParams{}.intrinsics();
  ExplorationMap world(scene.box.min, scene.box.max, K, 0.0, ExplorationMapParams{});
  // Views past the pipe's open end at x = 8.5, looking into it and along it.
  for (double x : {7.0, 7.3, 7.6, 7.9}) {
    const Pose T = cameraPoseFromBody(Vec3(x, 11.0, 0.65), 0.55, 0.0);
    DepthImage depth;
    renderer.render(T, K, nullptr, &depth, 0);
    world.integrateDepth(depth, T, K);
    world.integrateTraversed(T.translation(), T.translation(), 0.3);  // the body's space, as the agent marks it
  }
  int inside = 0;
  for (const auto& [id, f] : world.frontiers().frontiers()) {
    const bool in_pipe = f.mean.x() > 8.5 && f.mean.x() < 14.0 && std::hypot(f.mean.y() - 12.5, f.mean.z() - 0.65) < 0.5;
    if (!in_pipe) continue;
    ++inside;
    EXPECT_TRUE(f.dormant) << "frontier " << id << " inside the pipe must not be planned for";
  }
  EXPECT_GT(inside, 0) << "the views must reveal part of the pipe's inside";
  EXPECT_FALSE(world.frontiers().active().empty());
}

}  // namespace
}  // namespace parallax::exploration
