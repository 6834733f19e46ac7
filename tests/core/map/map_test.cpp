#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "core/map/esdf.h"
#include "core/map/hgrid.h"
#include "core/map/occupancy_map.h"
#include "drivers/sim/mesh_builder.h"
#include "drivers/sim/renderer.h"
#include "tests/support/test_scenes.h"

namespace parallax::map {
namespace {

geometry::CameraIntrinsics camera() { return geometry::CameraParams{}.intrinsics(); }

// The map of the wall scene (wall face at x = 5) seen from x = 1.3, 1.5 m high, looking at +x.
struct WallFixture {
  OccupancyMap map{Vec3(-2, -3, 0), Vec3(6, 3, 3), OccupancyMapParams{}};
  sim::Scene scene = test::wallScene(5.03);  // the surface inside voxel [5.0, 5.1)
  sim::EmbreeRenderer renderer{scene, sim::RenderParams{}};
  Pose T_W_C = cameraPoseFromBody(Vec3(1.3, 0.0, 1.5), 0.0, 0.0);
  MapChanges changes;
  WallFixture() {
    DepthImage depth;
    renderer.render(T_W_C, camera(), nullptr, &depth, 0);
    changes = map.insertDepth(depth, T_W_C, camera());
  }
};

TEST(OccupancyMapTest, RenderedWallIsOccupiedTheSpaceBeforeItFreeAndBehindItUnknown) {
  WallFixture f;
  EXPECT_EQ(f.map.stateAt(Vec3(5.05, 0.0, 1.5)), VoxelState::kOccupied);
  EXPECT_EQ(f.map.stateAt(Vec3(5.05, 0.5, 1.8)), VoxelState::kOccupied);
  for (double x = 1.5; x < 4.95; x += 0.1) EXPECT_EQ(f.map.stateAt(Vec3(x, 0.03, 1.52)), VoxelState::kFree) << x;
  EXPECT_EQ(f.map.stateAt(Vec3(5.25, 0.0, 1.5)), VoxelState::kUnknown);  // behind the wall
  EXPECT_EQ(f.map.stateAt(Vec3(0.5, 0.0, 1.5)), VoxelState::kUnknown);   // behind the camera
  EXPECT_EQ(f.map.stateAt(Vec3(3.0, 2.9, 1.5)), VoxelState::kUnknown);   // outside the FoV (half-width at 3 m: 1.2 m... and beyond)
  EXPECT_GT(f.map.count(VoxelState::kOccupied), 500);
  EXPECT_EQ(f.map.count(VoxelState::kUnknown) + f.map.count(VoxelState::kFree) + f.map.count(VoxelState::kOccupied),
            f.map.grid().size());
}

TEST(OccupancyMapTest, ABodyClearsTheOccupiedVoxelsAroundItOnly) {
  // A stray match put a surface where the drone hovers: the occupied voxels within the radius
  // become free; unknown space behind the wall and the wall beyond the radius stay.
  WallFixture f;
  const Vec3 body(5.05, 0.05, 1.55);  // a voxel centre on the wall
  const std::int64_t occupied_before = f.map.count(VoxelState::kOccupied);
  const MapChanges changes = f.map.clearOccupied(body, 0.15);
  EXPECT_EQ(f.map.stateAt(body), VoxelState::kFree);
  EXPECT_EQ(f.map.stateAt(body + Vec3(0.0, 0.1, 0.0)), VoxelState::kFree);
  EXPECT_EQ(f.map.stateAt(body + Vec3(0.0, 0.2, 0.0)), VoxelState::kOccupied);
  EXPECT_EQ(f.map.stateAt(body + Vec3(0.2, 0.0, 0.0)), VoxelState::kUnknown);
  // In the wall's plane the voxel centres within 0.15 m: the centre, 4 neighbours, 4 diagonals.
  EXPECT_EQ(occupied_before - f.map.count(VoxelState::kOccupied), 9);
  ASSERT_EQ(changes.changed.size(), 9u);
  for (const MapChanges::Change& c : changes.changed) {
    EXPECT_EQ(c.before, VoxelState::kOccupied);
    EXPECT_EQ(c.after, VoxelState::kFree);
  }
  EXPECT_TRUE(f.map.clearOccupied(body, 0.15).changed.empty());  // nothing left to clear
}

TEST(OccupancyMapTest, TheOccupiedRevisionMovesWithTheOccupiedVoxelsOnly) {
  WallFixture f;
  const std::uint64_t walled = f.map.occupiedRevision();
  EXPECT_GT(walled, 0u) << "the wall's insertion made voxels occupied";
  const Vec3 body(5.05, 0.05, 1.55);
  f.map.clearOccupied(body, 0.15);
  const std::uint64_t cleared = f.map.occupiedRevision();
  EXPECT_GT(cleared, walled);
  f.map.clearOccupied(body, 0.15);  // nothing left to clear
  EXPECT_EQ(f.map.occupiedRevision(), cleared);
  // A map moved in (a rebuild) is never mistaken for the one a copy was made of.
  OccupancyMap fresh(Vec3(-2, -3, 0), Vec3(6, 3, 3), OccupancyMapParams{});
  f.map = std::move(fresh);
  EXPECT_GT(f.map.occupiedRevision(), cleared);
}

TEST(OccupancyMapTest, GroundPixelsBeyondTheRangeAreFreeRaysWithoutHits) {
  OccupancyMap map(Vec3(-2, -3, 0), Vec3(12, 3, 3), OccupancyMapParams{});
  sim::Scene scene = test::wallScene(11.0);
  sim::EmbreeRenderer r(scene, sim::RenderParams{});
  const Pose T_W_C = cameraPoseFromBody(Vec3(0, 0, 1.5), 0.0, 0.0);
  DepthImage depth;
  r.render(T_W_C, camera(), nullptr, &depth, 0);
  map.insertDepth(depth, T_W_C, camera());
  EXPECT_EQ(map.count(VoxelState::kOccupied) > 0, true);  // the ground near the camera
  // The wall at 11 m is beyond 4.5 m: no occupied voxel there, but rays reach 4.5 m free.
  EXPECT_EQ(map.stateAt(Vec3(11.05, 0, 1.5)), VoxelState::kUnknown);
  EXPECT_EQ(map.stateAt(Vec3(4.2, 0, 1.5)), VoxelState::kFree);
  EXPECT_EQ(map.stateAt(Vec3(4.8, 0, 1.5)), VoxelState::kUnknown);
}

TEST(OccupancyMapTest, ZeroDepthIsNoInformationAndInfinityIsAFreeRay) {
  OccupancyMap map(Vec3(-1, -3, 0), Vec3(6, 3, 3), OccupancyMapParams{});
  DepthImage depth(camera().width, camera().height, 1, 0.0f);
  const Pose T_W_C = cameraPoseFromBody(Vec3(0, 0, 1.5), 0.0, 0.0);
  EXPECT_TRUE(map.insertDepth(depth, T_W_C, camera()).changed.empty());
  for (int y = 0; y < depth.height(); ++y)
    for (int x = 0; x < depth.width(); ++x) depth.at(x, y) = std::numeric_limits<float>::infinity();
  map.insertDepth(depth, T_W_C, camera());
  EXPECT_EQ(map.count(VoxelState::kOccupied), 0);
  EXPECT_EQ(map.stateAt(Vec3(4.0, 0, 1.5)), VoxelState::kFree);
}

TEST(OccupancyMapTest, OneObservationDecidesAndTheTreeMirrorsTheGrid) {
  WallFixture f;
  const VoxelIndex wall = f.map.grid().indexOf(Vec3(5.05, 0, 1.5));
  const VoxelIndex free = f.map.grid().indexOf(Vec3(3.0, 0, 1.5));
  // FUEL: a first observation starts at logit(p_occ) = logit(0.8) = 1.386, then adds
  // logit(p_hit) for a hit or logit(p_miss) for a miss.
  const OccupancyMapParams p;
  auto logit = [](double q) { return std::log(q / (1.0 - q)); };
  EXPECT_NEAR(f.map.probability(wall), 1.0 / (1.0 + std::exp(-(1.386 + logit(p.prob_hit)))), 0.01);
  EXPECT_NEAR(f.map.tree().logOdds(f.map.grid().center(wall)), 1.386 + logit(p.prob_hit), 0.01);
  EXPECT_NEAR(f.map.tree().logOdds(f.map.grid().center(free)), 1.386 + logit(p.prob_miss), 0.01);
  EXPECT_LT(f.map.tree().logOdds(f.map.grid().center(free)), 1.386) << "one miss decides: free";
  EXPECT_TRUE(std::isnan(f.map.tree().logOdds(f.map.grid().center(f.map.grid().indexOf(Vec3(5.25, 0, 1.5))))));
}

TEST(OccupancyMapTest, RepeatedMissesSaturateAndFreeAnOccupiedVoxel) {
  OccupancyMapParams p;
  OccupancyMap map(Vec3(0, 0, 0), Vec3(4, 1, 1), p);
  const std::vector<Vec3> hit = {Vec3(2.05, 0.55, 0.55)};
  map.insertPointCloud(hit, Vec3(0.05, 0.55, 0.55));
  ASSERT_EQ(map.stateAt(hit[0]), VoxelState::kOccupied);
  const std::vector<Vec3> through = {Vec3(3.55, 0.55, 0.55)};
  for (int i = 0; i < 20; ++i) map.insertPointCloud(through, Vec3(0.05, 0.55, 0.55));
  EXPECT_EQ(map.stateAt(hit[0]), VoxelState::kFree);
  EXPECT_NEAR(map.probability(map.grid().indexOf(Vec3(1.0, 0.55, 0.55))), 0.12, 1e-3);  // clamp_min
}

// A 5 cm plate whose top lies on a voxel boundary (a warehouse shelf top, z 2.35-2.40), seen
// once from above, then from just above its height: the rays over the plate cross the voxels
// its top was seen in, in every frame, and hit it only at a few distances. The plate must stay
// in the map (a column counts when either voxel layer is occupied).
double plateLeftAfterGrazingViews(const OccupancyMapParams& p, int grazing_frames) {
  sim::Scene scene;
  scene.name = "plate";
  sim::MeshBuilder plate;
  plate.box(Vec3(2.0, -1.0, 2.35), Vec3(6.0, 1.0, 2.40));
  scene.meshes.push_back(plate.build("plate"));
  scene.box = sim::AxisAlignedBox{Vec3(-1, -3, 0), Vec3(7, 3, 3.5)};
  const sim::EmbreeRenderer r(scene, sim::RenderParams{});
  OccupancyMap map(scene.box.min, scene.box.max, p);
  auto view = [&](const Pose& T_W_C) {
    DepthImage depth;
    r.render(T_W_C, camera(), nullptr, &depth, 0);
    map.insertDepth(depth, T_W_C, camera());
  };
  view(cameraPoseFromBody(Vec3(1.0, 0.0, 3.3), 0.0, 0.5));  // from above, 29 deg down
  for (int k = 0; k < grazing_frames; ++k) view(cameraPoseFromBody(Vec3(0.5 + 0.1 * k, 0.02 * k, 2.46), 0.0, 0.0));
  int occupied = 0, total = 0;
  for (double x = 2.55; x < 4.0; x += 0.1)
    for (double y = -0.45; y < 0.5; y += 0.1) {
      ++total;
      occupied += map.stateAt(Vec3(x, y, 2.35)) == VoxelState::kOccupied || map.stateAt(Vec3(x, y, 2.45)) == VoxelState::kOccupied;
    }
  return double(occupied) / total;
}

TEST(OccupancyMapTest, AThinPlateSeenEdgeOnStaysInTheMap) {
  OccupancyMapParams p;
  p.hit_nudge_m = 0.0;  // the plate's top on a voxel face: hits in the voxel above it, which grazing rays cross
  const double seen_from_above = plateLeftAfterGrazingViews(p, 0);
  const double kept = plateLeftAfterGrazingViews(p, 8);
  OccupancyMapParams sticky_only = p;  // the rule for voxels once occupied on its own
  sticky_only.free_requires_whole_voxel_seen = false;
  const double kept_by_sticky = plateLeftAfterGrazingViews(sticky_only, 8);
  OccupancyMapParams plain = sticky_only;
  plain.prob_miss_occupied = plain.prob_miss;  // every miss alike
  const double carved = plateLeftAfterGrazingViews(plain, 8);
  std::printf("plate voxels occupied: %.2f after the view from above, %.2f after 8 grazing views "
              "(%.2f with the once-occupied rule alone, %.2f with plain misses)\n",
              seen_from_above, kept, kept_by_sticky, carved);
  ASSERT_GT(seen_from_above, 0.9);
  EXPECT_GT(kept, 0.9);
  EXPECT_GT(kept_by_sticky, 0.9);
  EXPECT_LT(carved, kept_by_sticky);
}

// A ray that ends on a voxel face (a surface on the grid: the warehouse shelf tops at z = 2.40)
// must stop in the end voxel. Rounding can step the traversal past the face into the layer
// below, beside the end voxel; it must not go on from there through the surface.
TEST(OccupancyMapTest, ARayEndingOnAVoxelFaceStopsThere) {
  OccupancyMap map(Vec3(0, 0, 0), Vec3(8, 8, 4), OccupancyMapParams{});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(0.5, 7.5), height(2.45, 3.6);
  std::vector<Vec3> end(1);
  for (int i = 0; i < 20000; ++i) {
    end[0] = Vec3(coord(rng), coord(rng), 2.4);
    map.insertPointCloud(end, Vec3(coord(rng), coord(rng), height(rng)));
  }
  int below = 0;
  for (double z = 0.05; z < 2.3; z += 0.1)
    for (double y = 0.05; y < 8; y += 0.1)
      for (double x = 0.05; x < 8; x += 0.1) below += map.stateAt(Vec3(x, y, z)) != VoxelState::kUnknown;
  EXPECT_EQ(below, 0) << "voxels below the end points' layer were traversed";
  int free_in_surface_layer = 0;
  for (double y = 0.05; y < 8; y += 0.1)
    for (double x = 0.05; x < 8; x += 0.1) free_in_surface_layer += map.stateAt(Vec3(x, y, 2.35)) == VoxelState::kFree;
  EXPECT_EQ(free_in_surface_layer, 0);
}

// A 5 cm plate in the upper half of its voxel layer (z 2.35-2.40 in [2.3, 2.4)), seen from
// cameras 1 cm below its underside looking along it, as from a viewpoint level with a shelf
// top: the rays pass under the plate through whole rows of its voxels and hit it almost never.
// Returns how many of the plate's voxels end up free.
int plateVoxelsFreedFromJustBelow(const OccupancyMapParams& p) {
  sim::Scene scene;
  scene.name = "shelf";
  sim::MeshBuilder mesh;
  mesh.box(Vec3(2.0, 8.2, 2.35), Vec3(8.0, 9.2, 2.40));  // the plate
  mesh.box(Vec3(2.0, 5.6, 0.0), Vec3(8.0, 6.6, 3.0));    // something behind it to hit
  scene.meshes.push_back(mesh.build("shelf"));
  scene.box = sim::AxisAlignedBox{Vec3(0, 0, 0), Vec3(10, 12, 3.5)};
  const sim::EmbreeRenderer r(scene, sim::RenderParams{});
  OccupancyMap map(scene.box.min, scene.box.max, p);
  for (double x = 3; x < 7.1; x += 0.5)
    for (double yaw : {-1.2, -1.57, -1.9}) {
      DepthImage depth;
      const Pose T_W_C = cameraPoseFromBody(Vec3(x, 9.9, 2.34), yaw, 0.0);
      r.render(T_W_C, camera(), nullptr, &depth, 0);
      map.insertDepth(depth, T_W_C, camera());
    }
  int freed = 0;
  for (double x = 3.05; x < 7; x += 0.1)
    for (double y = 8.25; y < 9.2; y += 0.1) freed += map.stateAt(Vec3(x, y, 2.35)) == VoxelState::kFree;
  return freed;
}

TEST(OccupancyMapTest, APlateSkimmedFromJustBelowIsNotCarvedFree) {
  OccupancyMapParams p;
  OccupancyMapParams plain = p;
  plain.free_requires_whole_voxel_seen = false;
  const int carved = plateVoxelsFreedFromJustBelow(plain);
  const int kept = plateVoxelsFreedFromJustBelow(p);
  std::printf("plate voxels (of 400) freed by rays skimming under the plate: %d with plain misses, %d when the whole voxel must be seen\n",
              carved, kept);
  EXPECT_GT(carved, 100) << "the scene no longer shows the problem";
  EXPECT_EQ(kept, 0);
}

TEST(OccupancyMapTest, FreeSpaceInFrontOfAWallIsSeenWholeInOneView) {
  WallFixture f;  // one view: every voxel in view on the way to the wall is free
  const double tan_half_vfov = 0.45;  // the camera's is 0.52; voxels well inside the view
  int free = 0, total = 0;
  for (double x = 1.85; x < 4.95; x += 0.1)
    for (double z = 1.05; z < 2.0; z += 0.1) {
      if (std::abs(z - 1.5) + 0.05 > (x - 0.05 - 1.3) * tan_half_vfov) continue;
      ++total;
      free += f.map.stateAt(Vec3(x, 0.05, z)) == VoxelState::kFree;
    }
  EXPECT_GT(total, 100);
  EXPECT_EQ(free, total);
}

TEST(OccupancyMapTest, ChangesListEveryStateTransitionInsideTheTouchedBox) {
  WallFixture f;
  EXPECT_EQ(static_cast<std::int64_t>(f.changes.changed.size()),
            f.map.count(VoxelState::kFree) + f.map.count(VoxelState::kOccupied));
  for (const auto& c : f.changes.changed) {
    EXPECT_EQ(c.before, VoxelState::kUnknown);
    EXPECT_TRUE(f.changes.touched.contains(f.map.grid().fromAddress(c.address)));
  }
}

TEST(OccupancyMapTest, SavesBtAndPly) {
  WallFixture f;
  const auto dir = std::filesystem::temp_directory_path() / ("parallax_map_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  f.map.tree().saveBinary(dir / "map.bt");
  saveOccupiedPly(f.map, dir / "map.ply");
  EXPECT_GT(std::filesystem::file_size(dir / "map.bt"), 100u);
  std::ifstream ply(dir / "map.ply");
  std::string first;
  std::getline(ply, first);
  EXPECT_EQ(first, "ply");
  EXPECT_THROW(f.map.tree().saveBinary("/nonexistent/dir/map.bt"), FileError);
  std::filesystem::remove_all(dir);
}

// A one-voxel unknown layer nearer than the probe radius (a wall face on a voxel boundary
// whose voxel was never seen whole) must count: probing only at the radius steps over it.
TEST(OccupancyMapTest, UnknownWithinSeesAThinUnknownLayerInsideTheRadius) {
  OccupancyMap map(Vec3(0, 0, 0), Vec3(10, 6, 3), OccupancyMapParams{.max_ray_length_m = 20.0});
  for (double y = 0.05; y < 6; y += 0.1) {
    if (std::abs(y - 2.05) < 0.01) continue;  // the layer y in [2.0, 2.1) stays unknown
    for (double z = 0.05; z < 3; z += 0.1) map.insertPointCloud(std::vector<Vec3>{Vec3(30, y, z)}, Vec3(0.01, y, z));
  }
  ASSERT_EQ(map.stateAt(Vec3(5, 2.05, 1.5)), VoxelState::kUnknown);
  ASSERT_EQ(map.stateAt(Vec3(5, 1.95, 1.5)), VoxelState::kFree);
  EXPECT_TRUE(map.unknownWithin(Vec3(5, 2.25, 1.55), 0.3)) << "the layer 0.15-0.25 m away";
  EXPECT_TRUE(map.unknownWithin(Vec3(5.02, 2.27, 1.55), 0.3)) << "and off the voxel centres";
  EXPECT_FALSE(map.unknownWithin(Vec3(5, 2.45, 1.55), 0.3)) << "the layer 0.35 m away is beyond the radius";
  EXPECT_TRUE(map.unknownWithin(Vec3(5, 2.45, 1.55), 0.4));
}

// unknownWithin answers "none" from per-block counts of unknown voxels when it can: the same
// answer as its rays, on a map whose states changed through hits, misses and a traversal.
TEST(OccupancyMapTest, UnknownWithinFromTheBlockCountsEqualsTheRays) {
  OccupancyMap map(Vec3(0, 0, 0), Vec3(10, 6, 3), OccupancyMapParams{.max_ray_length_m = 20.0});
  for (double y = 0.05; y < 4.0; y += 0.1)
    for (double z = 0.05; z < 3; z += 0.1) map.insertPointCloud(std::vector<Vec3>{Vec3(6.05, y, z)}, Vec3(0.01, y, z));
  map.markTraversed(Vec3(8, 5, 0.5), Vec3(8, 5, 1.5), 0.3);
  const std::array<Vec3, 18> directions = [] {
    std::array<Vec3, 18> d;
    int k = 0;
    for (int axis = 0; axis < 3; ++axis)
      for (int s : {-1, 1}) d[k++] = double(s) * Vec3::Unit(axis);
    for (int i = 0; i < 3; ++i)
      for (int si : {-1, 1})
        for (int sj : {-1, 1}) d[k++] = std::sqrt(0.5) * (double(si) * Vec3::Unit(i) + double(sj) * Vec3::Unit((i + 1) % 3));
    return d;
  }();
  auto rays = [&](const Vec3& p, double radius) {  // the definition, voxel by voxel
    if (map.stateAt(p) == VoxelState::kUnknown) return true;
    for (const Vec3& u : directions)
      for (int n = 1; n <= int(std::ceil(radius / 0.1 - 1e-9)); ++n)
        if (map.stateAt(p + std::min(n * 0.1, radius) * u) == VoxelState::kUnknown) return true;
    return false;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(0.0, 10.0), y(0.0, 6.0), z(0.0, 3.0);
  int unknown = 0, known = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const Vec3 p(x(rng), y(rng), z(rng));
    const bool expected = rays(p, 0.25);
    ASSERT_EQ(map.unknownWithin(p, 0.25), expected) << p.transpose();
    (expected ? unknown : known)++;
  }
  EXPECT_GT(unknown, 500);  // both answers were asked
  EXPECT_GT(known, 500);
}

TEST(OccupancyMapTest, InvalidParamsAreRejected) {
  OccupancyMapParams p;
  p.prob_hit = 0.4;
  EXPECT_THROW(validateParams(p), ConfigError);
}

// ---- ESDF ----

double bruteForceDistance(const OccupancyMap& map, const VoxelIndex& v, double max_d) {
  double best = max_d;
  for (std::int64_t a = 0; a < map.grid().size(); ++a) {
    if (map.stateAtAddress(a) != VoxelState::kOccupied) continue;
    best = std::min(best, (map.grid().center(map.grid().fromAddress(a)) - map.grid().center(v)).norm());
  }
  return best;
}

TEST(EsdfTest, MatchesBruteForceDistancesInFreeSpace) {
  WallFixture f;
  Esdf esdf(f.map, EsdfParams{});
  std::mt19937 rng(3);
  int checked = 0;
  for (int i = 0; i < 3000 && checked < 150; ++i) {
    const VoxelIndex v(rng() % f.map.grid().dims().x(), rng() % f.map.grid().dims().y(), rng() % f.map.grid().dims().z());
    if (f.map.state(v) != VoxelState::kFree) continue;
    EXPECT_NEAR(esdf.voxelDistance(v), bruteForceDistance(f.map, v, 2.0), 1e-4);
    ++checked;
  }
  EXPECT_GE(checked, 100);
}

class EsdfIncrementalTest : public ::testing::TestWithParam<int> {};

TEST_P(EsdfIncrementalTest, IncrementalUpdateEqualsFullRecompute) {
  OccupancyMap map(Vec3(-6, -8, 0), Vec3(12, 8, 3), OccupancyMapParams{});
  EsdfParams params;
  params.min_occupied_neighbours = GetParam();  // a voxel's speckle state follows its neighbours' changes
  Esdf incremental(map, params);
  sim::Scene scene = test::boxScene(Vec3(3, -0.5, 0), Vec3(3.6, 0.5, 1.8));
  sim::EmbreeRenderer r(scene, sim::RenderParams{});
  for (double yaw : {0.0, 0.6, -0.6}) {
    const Pose T = cameraPoseFromBody(Vec3(0.5, 0, 1.2), yaw, 0.1);
    DepthImage depth;
    r.render(T, camera(), nullptr, &depth, 0);
    incremental.update(map.insertDepth(depth, T, camera()));
  }
  Esdf full(map, params);
  for (std::int64_t a = 0; a < map.grid().size(); a += 7) {
    const VoxelIndex v = map.grid().fromAddress(a);
    ASSERT_NEAR(incremental.voxelDistance(v), full.voxelDistance(v), 1e-5) << v.transpose();
  }
  EXPECT_LT(incremental.lastUpdateVolume(), map.grid().size());
}

INSTANTIATE_TEST_SUITE_P(SpeckleRule, EsdfIncrementalTest, ::testing::Values(0, 2));

TEST(EsdfTest, IsNegativeInsideObstaclesAndUnknownCanCountAsObstacle) {
  WallFixture f;
  Esdf optimistic(f.map, EsdfParams{});
  Esdf safe(f.map, EsdfParams{.max_distance_m = 2.0, .unknown_is_occupied = true});
  const Vec3 in_free(3.0, 0.0, 1.5);
  EXPECT_GT(optimistic.distance(in_free), 1.5);
  // Unknown space behind the camera (x < 1.3) and beside the frustum is near.
  EXPECT_LT(safe.distance(Vec3(1.6, 0.0, 1.5)), optimistic.distance(Vec3(1.6, 0.0, 1.5)));
  EXPECT_LE(optimistic.voxelDistance(f.map.grid().indexOf(Vec3(5.05, 0, 1.5))), 1e-6);  // surface voxel
}

TEST(EsdfTest, GradientMatchesFiniteDifferences) {
  WallFixture f;
  Esdf esdf(f.map, EsdfParams{});
  for (const Vec3& p : {Vec3(4.0, 0.1, 1.3), Vec3(3.53, -0.37, 1.71)}) {
    Vec3 g;
    esdf.distanceAndGradient(p, g);
    for (int i = 0; i < 3; ++i) {
      Vec3 dp = Vec3::Zero();
      dp[i] = 1e-4;
      const double numeric = (esdf.distance(p + dp) - esdf.distance(p - dp)) / 2e-4;
      EXPECT_NEAR(g[i], numeric, 1e-3) << i;
    }
    EXPECT_LT(g.x(), -0.5);  // distance falls towards the wall
  }
}

// ---- HGrid ----

TEST(HGridTest, CountsFollowTheMapIncrementally) {
  OccupancyMap map(Vec3(0, 0, 0), Vec3(15, 15, 3), OccupancyMapParams{});
  HGrid grid(map, HGridParams{});
  EXPECT_EQ(grid.activeCells().size(), 9u);  // 3 x 3 level-1 cells of 5 m
  sim::Scene scene = test::boxScene(Vec3(6, 6, 0), Vec3(7, 7, 2));
  sim::EmbreeRenderer r(scene, sim::RenderParams{});
  const Pose T = cameraPoseFromBody(Vec3(2, 2, 1.2), 0.7, 0.2);
  DepthImage depth;
  r.render(T, camera(), nullptr, &depth, 0);
  grid.update(map.insertDepth(depth, T, camera()));
  std::int64_t unknown = 0, free = 0, occupied = 0;
  for (int id = 0; id < 9; ++id) {
    const HGridCell& c = grid.cell(id);
    unknown += c.unknown;
    free += c.free;
    occupied += c.occupied;
    std::int64_t child_unknown = 0;
    for (int ch : c.children) child_unknown += grid.cell(ch).unknown;
    EXPECT_EQ(child_unknown, c.unknown);
  }
  EXPECT_EQ(unknown, map.count(VoxelState::kUnknown));
  EXPECT_EQ(free, map.count(VoxelState::kFree));
  EXPECT_EQ(occupied, map.count(VoxelState::kOccupied));
  // The cell around the camera has opened up beyond 3 m^3 of free space: it split.
  EXPECT_FALSE(grid.cell(0).active);
  EXPECT_TRUE(grid.cell(grid.cell(0).children[0]).active);
  EXPECT_EQ(grid.activeCellAt(Vec3(1, 1, 1)), grid.cell(0).children[0]);
  const HGridCell& far = grid.cell(8);
  EXPECT_TRUE(far.active);
  EXPECT_TRUE(grid.relevant(8));
  EXPECT_NEAR(far.unknownCentroid().x(), 12.5, 0.1);
}

TEST(HGridTest, FrontiersMakeACellRelevant) {
  OccupancyMap map(Vec3(0, 0, 0), Vec3(10, 5, 3), OccupancyMapParams{});
  HGrid grid(map, HGridParams{.cell_size_m = 5.0, .split_free_volume_m3 = 3.0, .min_unknown_volume_m3 = 1e9});
  EXPECT_TRUE(grid.relevantCells().empty());
  grid.assignFrontiers({{7, Vec3(7.5, 2.5, 1.0)}});
  ASSERT_EQ(grid.relevantCells().size(), 1u);
  EXPECT_EQ(grid.cell(grid.relevantCells()[0]).frontier_ids, std::vector<int>{7});
}

}  // namespace
}  // namespace parallax::map

namespace parallax::map {
namespace {

TEST(EsdfTest, ASpeckleIsNoObstacleWhenNeighboursAreRequiredAndAWallStillIs) {
  OccupancyMap map(Vec3(-2, -2, 0), Vec3(4, 2, 2), OccupancyMapParams{});
  std::vector<Vec3> points{Vec3(1.05, 0.05, 1.05)};  // one stray point in mid-air
  for (double y = -1.0; y <= 1.0; y += 0.05)
    for (double z = 0.3; z <= 1.7; z += 0.05) points.push_back(Vec3(3.05, y, z));  // a wall
  map.insertPointCloud(points, Vec3(-1.0, 0.0, 1.0));
  ASSERT_TRUE(map.stateAt(Vec3(1.05, 0.05, 1.05)) == VoxelState::kOccupied);
  EsdfParams all, speckles;
  speckles.min_occupied_neighbours = 2;
  const Esdf plain(map, all), filtered(map, speckles);
  EXPECT_LT(plain.distance(Vec3(1.05, 0.35, 1.05)), 0.35) << "next to the stray voxel";
  EXPECT_GT(filtered.distance(Vec3(1.05, 0.35, 1.05)), 1.5) << "a speckle: the wall 2 m away is the nearest obstacle";
  EXPECT_NEAR(filtered.distance(Vec3(2.55, 0.05, 1.05)), plain.distance(Vec3(2.55, 0.05, 1.05)), 1e-6) << "the wall stays";
}

}  // namespace
}  // namespace parallax::map
