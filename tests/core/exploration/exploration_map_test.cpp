#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/common/errors.h"
#include "core/exploration/exploration_map.h"
#include "drivers/sim/renderer.h"
#include "tests/support/test_scenes.h"

namespace parallax::exploration {
namespace {

constexpr double kPitch = 0.3;

geometry::CameraIntrinsics camera() { return geometry::CameraParams{}.intrinsics(); }

// The room seen from three yaws, as a mission would keep its inputs: depth images with their
// poses and the body's traversed space, in order.
struct RoomInputs {
  sim::Scene scene = test::roomScene();
  sim::EmbreeRenderer renderer{scene, sim::RenderParams{}};
  std::vector<MapInput> inputs;
  RoomInputs() {
    for (const double yaw : {0.0, 1.2, 2.4}) {
      const Vec3 body(2.5, 2.0, 1.2);
      MapInput in;
      in.T_W_C = cameraPoseFromBody(body, yaw, kPitch);
      auto depth = std::make_shared<DepthImage>();
      renderer.render(in.T_W_C, camera(), nullptr, depth.get(), 0);
      in.depth = std::move(depth);
      inputs.push_back(in);
      MapInput body_space;
      body_space.kind = MapInput::Kind::kTraversed;
      body_space.bottom = body_space.top = body;
      body_space.radius_m = 0.3;
      inputs.push_back(body_space);
    }
  }
  static ExplorationMap makeMap(bool keeps_free = true) {
    ExplorationMapParams p;
    p.rebuild_keeps_free = keeps_free;
    return ExplorationMap(Vec3(-0.5, -0.5, -0.3), Vec3(6.5, 4.5, 2.8), camera(), kPitch, p);
  }
  void integrate(ExplorationMap& m) const {
    for (const MapInput& in : inputs) {
      if (in.kind == MapInput::Kind::kDepth) {
        m.integrateDepth(*in.depth, in.T_W_C, camera());
      } else {
        m.integrateTraversed(in.bottom, in.top, in.radius_m);
      }
    }
  }
};

Vec3 occupiedMean(const map::OccupancyMap& m) {
  Vec3 sum = Vec3::Zero();
  const std::vector<Vec3> c = m.occupiedCenters();
  for (const Vec3& p : c) sum += p;
  return sum / static_cast<double>(std::max<std::size_t>(1, c.size()));
}

TEST(ExplorationMapTest, ARebuildFromTheSameInputsGivesTheSameMap) {
  RoomInputs room;
  ExplorationMap incremental = RoomInputs::makeMap();
  room.integrate(incremental);
  ExplorationMap rebuilt = RoomInputs::makeMap();
  room.integrate(rebuilt);
  const std::uint64_t before = rebuilt.depthIntegrations();
  const IntegrationTiming t = rebuilt.rebuild(room.inputs, camera());
  EXPECT_EQ(t.changed_voxels, 0u);
  EXPECT_TRUE(incremental.map().differenceTo(rebuilt.map()).changed.empty());
  EXPECT_EQ(rebuilt.frontiers().frontiers().size(), incremental.frontiers().frontiers().size());
  EXPECT_GT(rebuilt.depthIntegrations(), before) << "planners must see that the map was replaced";
}

TEST(ExplorationMapTest, ARebuildWithCorrectedPosesMovesTheSurfacesAndUpdatesTheEsdf) {
  RoomInputs room;
  ExplorationMap m = RoomInputs::makeMap(/*keeps_free=*/false);
  room.integrate(m);
  const Vec3 mean_before = occupiedMean(m.map());
  // A loop closure found the poses 0.3 m off in x: the map is rebuilt with the corrected ones.
  const Vec3 shift(0.3, 0.0, 0.0);
  std::vector<MapInput> corrected = room.inputs;
  for (MapInput& in : corrected) in.shift(shift);
  const IntegrationTiming t = m.rebuild(corrected, camera());
  EXPECT_GT(t.changed_voxels, 1000u);
  // Not exactly the shift: the box clips the surfaces that moved out of it.
  EXPECT_NEAR(occupiedMean(m.map()).x() - mean_before.x(), 0.3, 0.1);
  ExplorationMap direct = RoomInputs::makeMap(false);
  for (MapInput& in : room.inputs) in.shift(shift);
  room.integrate(direct);
  EXPECT_TRUE(direct.map().differenceTo(m.map()).changed.empty()) << "as if integrated with the corrected poses";
  // The ESDF follows the rebuilt map, not the old one.
  for (const Vec3& p : {Vec3(1.0, 1.0, 1.0), Vec3(3.0, 2.0, 1.5), Vec3(5.0, 3.0, 1.0)}) {
    EXPECT_NEAR(m.esdf().distance(p), direct.esdf().distance(p), 1e-6) << p.transpose();
  }
}

TEST(ExplorationMapTest, ARebuildKeepsFreeWhatWasFreeButNotTheOldSurfaces) {
  RoomInputs room;
  ExplorationMap m = RoomInputs::makeMap(/*keeps_free=*/true);
  room.integrate(m);
  ExplorationMap before = RoomInputs::makeMap();  // the map as it was, kept to compare with
  room.integrate(before);
  std::vector<MapInput> corrected = room.inputs;
  for (MapInput& in : corrected) in.shift(Vec3(0.0, 0.25, -0.05));
  m.rebuild(corrected, camera());
  int free_lost = 0, surfaces_moved = 0;
  for (const auto& c : before.map().differenceTo(m.map()).changed) {
    free_lost += c.before == map::VoxelState::kFree && c.after == map::VoxelState::kUnknown;
    surfaces_moved += c.before == map::VoxelState::kOccupied && c.after != map::VoxelState::kOccupied;
  }
  EXPECT_EQ(free_lost, 0);
  EXPECT_GT(surfaces_moved, 100) << "the walls mapped with the old poses are gone";
}

TEST(ExplorationMapTest, ChangesApartArePropagatedAsSeparateRegions) {
  const map::VoxelGrid grid(Vec3(0, 0, 0), Vec3(10, 10, 3), 0.1);
  map::MapChanges changes;
  auto add = [&](const Vec3& p) {
    changes.changed.push_back({grid.address(grid.indexOf(p)), map::VoxelState::kUnknown, map::VoxelState::kFree});
  };
  add(Vec3(1.05, 1.05, 1.05));
  add(Vec3(1.55, 1.05, 1.05));  // the next block of 1 m: the same region
  add(Vec3(8.05, 8.05, 1.05));  // far away: a region of its own
  const std::vector<map::MapChanges> regions = map::splitByRegion(changes, grid, 10);
  ASSERT_EQ(regions.size(), 2u);
  EXPECT_EQ(regions[0].changed.size(), 2u);
  EXPECT_EQ(regions[1].changed.size(), 1u);
  EXPECT_LT(regions[0].touched.max.x(), 20) << "each region's box is its own, not the whole change's";
  EXPECT_THROW((void)map::splitByRegion(changes, grid, 0), ConfigError);
}

TEST(ExplorationMapTest, MapsOfOtherBoxesCannotBeCompared) {
  const map::OccupancyMap a(Vec3(0, 0, 0), Vec3(2, 2, 2), map::OccupancyMapParams{});
  const map::OccupancyMap b(Vec3(0, 0, 0), Vec3(3, 2, 2), map::OccupancyMapParams{});
  EXPECT_THROW((void)a.differenceTo(b), ConfigError);
}

}  // namespace
}  // namespace parallax::exploration
