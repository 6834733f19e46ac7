// A drone's writes into its map (core/exploration/map_writer.h): depth moved by the loop
// closures that came while it was computed, and the kept inputs rebuilt in the corrected frame.
#include <gtest/gtest.h>

#include "core/exploration/map_writer.h"

namespace parallax::exploration {
namespace {

constexpr double kPitch = 0.0;
TimePoint at(double s) { return TimePoint{} + fromSeconds(s); }

geometry::CameraIntrinsics camera() {
  return geometry::CameraIntrinsics{.width = 80, .height = 60, .fx = 60.0, .fy = 60.0, .cx = 39.5, .cy = 29.5};
}

ExplorationMap emptyMap() { return ExplorationMap(Vec3(-0.5, -2.5, -0.3), Vec3(6.5, 2.5, 2.8), camera(), kPitch, {}); }

// A wall 2 m in front of a camera at (1, 0, 1.2) looking along +x: the plane x = 3.
perception::DepthResult wallAhead(std::uint64_t id) {
  perception::DepthResult r;
  r.request_id = id;
  r.status = perception::DepthStatus::kOk;
  r.depth = DepthImage(camera().width, camera().height, 1, 2.0f);
  r.T_W_C = cameraPoseFromBody(Vec3(1.0, 0.0, 1.2), 0.0, kPitch);
  r.valid_fraction = 1.0;
  return r;
}

map::VoxelState stateAt(const ExplorationMap& map, const Vec3& p) { return map.map().state(map.map().grid().indexOf(p)); }

perception::LoopClosure closure(const Vec3& shift) {
  perception::LoopClosure c;
  c.from = at(0.0);
  c.to = at(1.0);
  c.shift_W = shift;
  return c;
}

TEST(MapWriterTest, DepthGoesInWithTheClosuresThatCameWhileItWasComputed) {
  ExplorationMap map = emptyMap();
  MapWriter writer(map, camera(), false);
  std::vector<perception::LoopClosure> loops;
  writer.expect(1, loops, at(5.0));  // sent before the closure
  loops.push_back(closure(Vec3(0.5, 0.0, 0.0)));
  const perception::DepthResult r = wallAhead(1);
  const MapWriter::DepthWrite w = writer.writeDepth(r, loops);
  EXPECT_TRUE(w.T_W_C.translation().isApprox(r.T_W_C.translation() + Vec3(0.5, 0.0, 0.0)));
  EXPECT_EQ(stateAt(map, Vec3(3.55, 0.0, 1.2)), map::VoxelState::kOccupied);
  EXPECT_EQ(stateAt(map, Vec3(2.5, 0.0, 1.2)), map::VoxelState::kFree);
}

TEST(MapWriterTest, DepthSentAfterAClosureIsNotMovedByIt) {
  ExplorationMap map = emptyMap();
  MapWriter writer(map, camera(), false);
  const std::vector<perception::LoopClosure> loops{closure(Vec3(0.5, 0.0, 0.0))};
  writer.expect(1, loops, at(5.0));
  const perception::DepthResult r = wallAhead(1);
  EXPECT_TRUE(writer.writeDepth(r, loops).T_W_C.translation().isApprox(r.T_W_C.translation()));
  // A result whose request it was never told of goes in as it came.
  const perception::DepthResult unknown = wallAhead(7);
  EXPECT_TRUE(writer.writeDepth(unknown, loops).T_W_C.translation().isApprox(unknown.T_W_C.translation()));
}

TEST(MapWriterTest, ARebuildMovesTheKeptInputsIntoTheCorrectedFrame) {
  ExplorationMap map = emptyMap();
  MapWriter writer(map, camera(), true);
  std::vector<perception::LoopClosure> loops;
  writer.expect(1, loops, at(5.0));
  writer.writeDepth(wallAhead(1), loops);
  writer.writeTraversed(Vec3(1.0, 0.0, 0.0), Vec3(1.0, 0.0, 1.5), 0.4, at(5.0), loops);
  writer.writeBodyClear(Vec3(1.0, 0.0, 1.2), 0.15, at(5.0), loops);
  EXPECT_EQ(writer.keptInputs(), 3u);
  EXPECT_EQ(stateAt(map, Vec3(3.05, 0.0, 1.2)), map::VoxelState::kOccupied);
  loops.push_back(closure(Vec3(0.5, 0.0, 0.0)));
  const std::optional<MapWriter::Rebuild> rebuilt = writer.rebuild(loops);
  ASSERT_TRUE(rebuilt);
  EXPECT_EQ(rebuilt->inputs, 3u);
  EXPECT_GT(rebuilt->timing.changed_voxels, 0);
  EXPECT_EQ(stateAt(map, Vec3(3.55, 0.0, 1.2)), map::VoxelState::kOccupied);
  EXPECT_NE(stateAt(map, Vec3(3.05, 0.0, 1.2)), map::VoxelState::kOccupied);
  // The same closure again corrects nothing more: each input knows the closures it has had.
  ASSERT_TRUE(writer.rebuild(loops));
  EXPECT_EQ(stateAt(map, Vec3(3.55, 0.0, 1.2)), map::VoxelState::kOccupied);
  EXPECT_NE(stateAt(map, Vec3(4.05, 0.0, 1.2)), map::VoxelState::kOccupied);
}

TEST(MapWriterTest, AWriterThatKeepsNothingDoesNotRebuild) {
  ExplorationMap map = emptyMap();
  MapWriter writer(map, camera(), false);
  std::vector<perception::LoopClosure> loops;
  writer.writeDepth(wallAhead(1), loops);
  EXPECT_EQ(writer.keptInputs(), 0u);
  loops.push_back(closure(Vec3(0.5, 0.0, 0.0)));
  EXPECT_FALSE(writer.rebuild(loops));
  EXPECT_EQ(stateAt(map, Vec3(3.05, 0.0, 1.2)), map::VoxelState::kOccupied);
}

TEST(MapWriterTest, TheCorrectionOfATimeSumsTheClosuresItHasNotHad) {
  const std::vector<perception::LoopClosure> loops{closure(Vec3(1.0, 0.0, 0.0)), closure(Vec3(0.0, 2.0, 0.0))};
  EXPECT_TRUE(correctionSince(loops, 0, at(0.5)).isApprox(Vec3(0.5, 1.0, 0.0)));  // halfway through both
  EXPECT_TRUE(correctionSince(loops, 1, at(2.0)).isApprox(Vec3(0.0, 2.0, 0.0)));
  EXPECT_TRUE(correctionSince(loops, 2, at(2.0)).isZero());
}

}  // namespace
}  // namespace parallax::exploration
