#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/errors.h"
#include "drivers/sim/mesh_builder.h"
#include "drivers/sim/procedural_scenes.h"
#include "drivers/sim/scene.h"

namespace parallax::sim {
namespace {

namespace fs = std::filesystem;

class SceneFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("parallax_scene_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    MeshBuilder b;
    b.box(Vec3(0, 0, 0), Vec3(1, 2, 3));
    writeObj(b.build("cube"), dir_ / "cube.obj");
    writePly(b.build("cube"), dir_ / "cube.ply");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path writeYaml(const std::string& text) {
    const auto p = dir_ / "scene.yaml";
    std::ofstream(p) << text;
    return p;
  }
  std::string errorOf(const std::string& yaml) {
    try {
      loadScene(writeYaml(yaml));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

constexpr const char* kGood =
    "meshes:\n  - file: cube.obj\n  - file: cube.ply\n    up: y\n    texture: weak\n"
    "box: {min: [0, 0, 0], max: [15, 15, 3]}\nstarts: [[5.0, 5.0, 1.0, 0.5]]\n";

TEST_F(SceneFilesTest, LoadsObjAndPlyMeshesWithTheirOptions) {
  const Scene s = loadScene(writeYaml(kGood));
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].triangles.size(), 12u);
  EXPECT_EQ(s.meshes[1].texture, TextureKind::kWeak);
  EXPECT_EQ(s.starts.size(), 1u);
  EXPECT_DOUBLE_EQ(s.starts[0].yaw_rad, 0.5);
  EXPECT_EQ(s.box.max, Vec3(15, 15, 3));
}

TEST_F(SceneFilesTest, YUpMeshesAreRotatedToZUp) {
  const Scene s = loadScene(writeYaml(kGood));
  // The cube is 3 high along its file's z; with up: y that axis becomes -y in the world,
  // and its file y extent (2) becomes the world's height.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9), hi = -lo;
  for (const auto& v : s.meshes[1].vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_FLOAT_EQ(hi.z() - lo.z(), 2.0f);
  EXPECT_FLOAT_EQ(hi.y() - lo.y(), 3.0f);
  EXPECT_FLOAT_EQ(lo.y(), -3.0f);
}

TEST_F(SceneFilesTest, MissingMeshFileIsAnErrorNamingTheFile) {
  const auto msg = errorOf("meshes: [{file: nothere.obj}]\nbox: {min: [0,0,0], max: [1,1,1]}\nstarts: [[0.5,0.5,0.5,0]]\n");
  EXPECT_NE(msg.find("nothere.obj: mesh file not found"), std::string::npos) << msg;
}

TEST_F(SceneFilesTest, CorruptMeshFileIsAnError) {
  std::ofstream(dir_ / "broken.obj") << "v 1 2\nf 1 2 9 x\ngarbage\n";
  const auto msg = errorOf("meshes: [{file: broken.obj}]\nbox: {min: [0,0,0], max: [1,1,1]}\nstarts: [[0.5,0.5,0.5,0]]\n");
  EXPECT_NE(msg.find("broken.obj"), std::string::npos) << msg;
}

TEST_F(SceneFilesTest, MalformedYamlIsAnError) {
  const auto msg = errorOf("meshes: [{file: cube.obj}\nbox: {");
  EXPECT_NE(msg.find("invalid YAML"), std::string::npos) << msg;
}

TEST_F(SceneFilesTest, UnknownKeyIsAnError) {
  const auto msg = errorOf(std::string(kGood) + "gravity: 9.81\n");
  EXPECT_NE(msg.find("gravity: unknown key"), std::string::npos) << msg;
}

TEST_F(SceneFilesTest, BadUpAxisIsAnError) {
  const auto msg = errorOf("meshes: [{file: cube.obj, up: x}]\nbox: {min: [0,0,0], max: [1,1,1]}\nstarts: [[0.5,0.5,0.5,0]]\n");
  EXPECT_NE(msg.find("meshes[0].up = 'x'"), std::string::npos) << msg;
}

TEST_F(SceneFilesTest, StartOutsideTheBoxIsAnError) {
  const auto msg = errorOf("meshes: [{file: cube.obj}]\nbox: {min: [0,0,0], max: [1,1,1]}\nstarts: [[2,0.5,0.5,0]]\n");
  EXPECT_NE(msg.find("starts[0]: start lies outside the box"), std::string::npos) << msg;
}

TEST_F(SceneFilesTest, InvertedBoxIsAnError) {
  const auto msg = errorOf("meshes: [{file: cube.obj}]\nbox: {min: [0,0,2], max: [1,1,1]}\nstarts: [[0.5,0.5,0.5,0]]\n");
  EXPECT_NE(msg.find("box"), std::string::npos) << msg;
}

TEST_F(SceneFilesTest, MissingSceneFileIsAnError) {
  EXPECT_THROW(loadScene(dir_ / "absent.yaml"), FileError);
  EXPECT_THROW(resolveScenePath((dir_ / "absent.yaml").string(), PARALLAX_TEST_RESOURCE_DIR), FileError);
  EXPECT_THROW(resolveScenePath("atlantis", PARALLAX_TEST_RESOURCE_DIR), FileError);
}

TEST(BuiltinScenesTest, AllLoadWithThreeStartsInsideTheBox) {
  const auto names = builtinSceneNames(PARALLAX_TEST_RESOURCE_DIR);
  ASSERT_GE(names.size(), 3u);
  for (const auto& name : names) {
    const Scene s = loadScene(resolveScenePath(name, PARALLAX_TEST_RESOURCE_DIR));
    EXPECT_GE(s.starts.size(), 3u) << name;
    EXPECT_GT(s.triangleCount(), 50u) << name;
    for (const auto& st : s.starts) EXPECT_TRUE(s.box.contains(st.position)) << name;
  }
}

TEST(BuiltinScenesTest, IndustrialYardHasTheWeakOpenAreaAndTheHollowPipe) {
  const Scene s = loadScene(resolveScenePath("industrial", PARALLAX_TEST_RESOURCE_DIR));
  EXPECT_EQ(s.box.size(), Vec3(15, 15, 3));
  int weak = 0;
  bool pipe = false;
  for (const auto& m : s.meshes) {
    weak += m.texture == TextureKind::kWeak;
    pipe |= m.name == "pipe";
  }
  EXPECT_EQ(weak, 1);
  EXPECT_TRUE(pipe);
}

TEST(BuiltinScenesTest, CommittedFilesMatchTheGenerator) {
  const fs::path tmp = fs::temp_directory_path() / ("parallax_gen_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  for (const auto& name : proceduralSceneNames()) {
    writeProceduralScene(name, tmp);
    for (const auto& entry : fs::directory_iterator(tmp / name)) {
      const fs::path committed = fs::path(PARALLAX_TEST_RESOURCE_DIR) / "scenes" / name / entry.path().filename();
      ASSERT_TRUE(fs::exists(committed)) << committed << " missing: run `parallax make-scenes --out resources/scenes`";
      std::ifstream a(entry.path()), b(committed);
      const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
      EXPECT_EQ(sa, sb) << committed << " differs from the generator output";
    }
  }
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace parallax::sim
