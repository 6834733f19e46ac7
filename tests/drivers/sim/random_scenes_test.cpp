// The random sweep scenes: reproducible, loadable, and built as the generator promises —
// doorways and gates of 1.0-1.2 m that the drone can fly through, starts in free space, and
// every part of the scene reachable from the start.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "core/map/voxel_grid.h"
#include "drivers/sim/ground_truth.h"
#include "drivers/sim/random_scenes.h"
#include "drivers/sim/renderer.h"
#include "drivers/sim/scene.h"

namespace parallax::sim {
namespace {

namespace fs = std::filesystem;

class RandomScenesTest : public ::testing::TestWithParam<RandomSceneKind> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("parallax_random_scenes_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::map<std::string, std::string> filesOf(const fs::path& folder) {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::directory_iterator(folder)) {
      std::ifstream f(e.path());
      out[e.path().filename().string()] = std::string((std::istreambuf_iterator<char>(f)), {});
    }
    return out;
  }
  fs::path dir_;
};

TEST_P(RandomScenesTest, TheSameSeedWritesTheSameFilesAndAnotherSeedOthers) {
  const auto a = filesOf(writeRandomScene(GetParam(), 3, dir_ / "a"));
  const auto b = filesOf(writeRandomScene(GetParam(), 3, dir_ / "b"));
  const auto c = filesOf(writeRandomScene(GetParam(), 4, dir_ / "c"));
  EXPECT_EQ(a, b);
  EXPECT_NE(a.at("scene.yaml"), c.at("scene.yaml"));
  EXPECT_TRUE(fs::exists(dir_ / "a" / (GetParam() == RandomSceneKind::kIndoor ? "indoor-3" : "outdoor-3") / "scene.yaml"));
}

TEST_P(RandomScenesTest, PassagesAreNarrowButFlyableAndEveryStartIsFree) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const RandomScene generated = makeRandomScene(GetParam(), seed);
    const fs::path folder = writeRandomScene(GetParam(), seed, dir_);
    const Scene scene = loadScene(folder / "scene.yaml");  // strict: starts inside the box, not in an obstacle
    ASSERT_EQ(scene.starts.size(), 3u);
    ASSERT_FALSE(generated.passages.empty());
    const EmbreeRenderer renderer(scene, RenderParams{});
    // 0.8 m to anything on the floor; a beam overhead may be 0.6 m above the start.
    for (const StartPose& s : scene.starts) EXPECT_GE(renderer.distanceToSurface(s.position, 1.0), 0.55);
    for (std::size_t i = 0; i < scene.starts.size(); ++i)
      for (std::size_t j = i + 1; j < scene.starts.size(); ++j)
        EXPECT_GE((scene.starts[i].position - scene.starts[j].position).norm(), 1.4);

    // Through the middle of every opening at flight height there is half its width of room
    // (the opening's sides are the nearest surfaces: nothing stands in front of it, and a
    // lintel or a beam is at least 0.6 m higher), and beyond it on both sides there is room.
    const map::VoxelGrid grid(scene.box.min, scene.box.max, 0.1);
    const std::vector<std::uint8_t> reachable = reachableFreeVoxels(renderer, grid, scene.starts.front().position);
    for (const Passage& p : generated.passages) {
      EXPECT_GE(p.width_m, 1.0);
      EXPECT_LE(p.width_m, 1.2);
      const Vec3 centre = p.centre + Vec3(0, 0, 1.0);
      EXPECT_NEAR(renderer.distanceToSurface(centre, 2.0), 0.5 * p.width_m, 0.03);
      const Vec3 across = p.wall_along_x ? Vec3::UnitY() : Vec3::UnitX();
      for (const double side : {-1.0, 1.0}) {
        const Vec3 beyond = centre + side * 1.0 * across;
        EXPECT_GE(renderer.distanceToSurface(beyond, 2.0), 0.45) << beyond.transpose();
        EXPECT_TRUE(reachable[static_cast<std::size_t>(grid.address(grid.indexOf(beyond)))]) << "not reachable from the start: " << beyond.transpose();
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, RandomScenesTest, ::testing::Values(RandomSceneKind::kIndoor, RandomSceneKind::kOutdoor),
                         [](const auto& info) { return std::string(enumName<RandomSceneKind>(info.param, kRandomSceneKindNames)); });

}  // namespace
}  // namespace parallax::sim
