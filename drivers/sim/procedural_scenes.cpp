#include "drivers/sim/procedural_scenes.h"

#include <functional>
#include <random>

#include "core/common/errors.h"
#include "drivers/sim/scene_writer.h"

namespace parallax::sim {
namespace {

// The paper's outdoor industrial yard, 15 x 15 x 3 m: a homogeneous open area (weakly
// textured ground), a narrow gate in a wall, crates and stacks of 0.4-2.5 m, and a big pipe
// whose inside cannot be entered.
SceneFiles industrial() {
  SceneFiles s;
  s.comment = "Outdoor industrial yard, 15 x 15 x 3 m (after the paper's Flightmare scene).";
  s.box_min = Vec3(0, 0, 0);
  s.box_max = Vec3(15, 15, 3);
  s.starts = {{1.0, 1.0, 1.0, 0.0}, {1.0, 2.5, 1.0, 0.0}, {2.5, 1.0, 1.0, 0.0}};

  ScenePart paved{"paved_ground.obj", "rich", Vec3(0.45, 0.45, 0.47), {}};
  paved.mesh.groundQuad(-0.5, -0.5, 8.0, 15.5).groundQuad(8.0, 6.5, 15.5, 15.5);

  ScenePart open{"open_area.obj", "weak", Vec3(0.62, 0.6, 0.55), {}};
  open.mesh.groundQuad(8.0, -0.5, 15.5, 6.5);  // homogeneous open area

  ScenePart walls{"walls.obj", "rich", Vec3(0.62, 0.36, 0.28), {}};
  addPerimeter(walls.mesh, 0, 0, 15, 15, 2.8, 0.3);
  // Dividing wall along y = 9.5 with a 1.1 m gate at x in [3.5, 4.6]; it ends at x = 9,
  // leaving a wide passage to the east.
  walls.mesh.box(Vec3(0.0, 9.35, 0), Vec3(3.5, 9.65, 2.4));
  walls.mesh.box(Vec3(4.6, 9.35, 0), Vec3(9.0, 9.65, 2.4));
  walls.mesh.box(Vec3(3.5, 9.35, 2.1), Vec3(4.6, 9.65, 2.4));  // lintel over the gate

  ScenePart crates{"crates.obj", "rich", Vec3(0.66, 0.5, 0.3), {}};
  crates.mesh.box(Vec3(4.0, 1.5, 0), Vec3(5.2, 2.3, 0.4));    // low pallet, 0.4 m
  crates.mesh.box(Vec3(6.0, 3.0, 0), Vec3(7.0, 4.0, 1.0));    // stack of two, 2.0 m
  crates.mesh.box(Vec3(6.05, 3.05, 1.0), Vec3(6.95, 3.95, 2.0));
  crates.mesh.box(Vec3(2.0, 5.0, 0), Vec3(3.2, 6.0, 0.8));    // 0.8 m
  crates.mesh.box(Vec3(2.0, 6.0, 0), Vec3(3.0, 7.0, 1.5));    // 1.5 m
  crates.mesh.box(Vec3(5.5, 6.5, 0), Vec3(6.5, 7.5, 1.2));    // stack of three, 2.5 m
  crates.mesh.box(Vec3(5.55, 6.55, 1.2), Vec3(6.45, 7.45, 2.0));
  crates.mesh.box(Vec3(5.6, 6.6, 2.0), Vec3(6.4, 7.4, 2.5));
  crates.mesh.box(Vec3(10.5, 7.5, 0), Vec3(11.7, 8.3, 0.6));  // 0.6 m
  crates.mesh.box(Vec3(12.8, 10.5, 0), Vec3(14.0, 11.5, 1.8));  // 1.8 m

  ScenePart container{"container.obj", "rich", Vec3(0.25, 0.42, 0.6), {}};
  container.mesh.box(Vec3(1.0, 12.2, 0), Vec3(7.0, 14.6, 2.5));

  // Big pipe lying on two saddles: outer radius 0.6 m, inner 0.5 m, open ends. The inside is
  // too narrow to enter with the planner's clearance, so its frontiers stay unobservable.
  ScenePart pipe{"pipe.obj", "rich", Vec3(0.55, 0.57, 0.6), {}};
  pipe.mesh.tube(Vec3(8.5, 12.5, 0.65), Vec3(14.0, 12.5, 0.65), 0.6, 0.5);
  pipe.mesh.box(Vec3(9.3, 11.8, 0), Vec3(9.7, 13.2, 0.15));
  pipe.mesh.box(Vec3(12.8, 11.8, 0), Vec3(13.2, 13.2, 0.15));

  ScenePart tank{"tank.obj", "rich", Vec3(0.7, 0.7, 0.65), {}};
  tank.mesh.cylinder(Vec3(11.5, 3.0, 0), Vec3(11.5, 3.0, 2.2), 0.7);  // at the open area's edge

  s.parts = {std::move(paved), std::move(open), std::move(walls), std::move(crates),
             std::move(container), std::move(pipe), std::move(tank)};
  return s;
}

// Indoor warehouse, 20 x 12 x 3.5 m: three rows of open racks, and a 1.2 m wide corridor.
SceneFiles warehouse() {
  SceneFiles s;
  s.comment = "Indoor warehouse, 20 x 12 x 3.5 m: racks in rows and a narrow corridor.";
  s.box_min = Vec3(0, 0, 0);
  s.box_max = Vec3(20, 12, 3.5);
  s.starts = {{1.0, 1.0, 1.2, 0.0}, {1.0, 2.5, 1.2, 0.0}, {2.5, 1.0, 1.2, 0.0}};

  ScenePart floor{"floor.obj", "rich", Vec3(0.5, 0.5, 0.5), {}};
  floor.mesh.groundQuad(-0.3, -0.3, 20.3, 12.3);
  ScenePart shell{"shell.obj", "rich", Vec3(0.75, 0.72, 0.66), {}};
  addPerimeter(shell.mesh, 0, 0, 20, 12, 3.8, 0.3);
  shell.mesh.box(Vec3(-0.3, -0.3, 3.8), Vec3(20.3, 12.3, 4.0));  // roof
  // Corridor: interior wall at y in [10.6, 10.8] from x = 4 to 16; the corridor is
  // y in [10.8, 12] (1.2 m wide), open at both ends.
  shell.mesh.box(Vec3(4.0, 10.6, 0), Vec3(16.0, 10.8, 3.8));

  ScenePart racks{"racks.obj", "rich", Vec3(0.2, 0.35, 0.65), {}};
  ScenePart goods{"goods.obj", "rich", Vec3(0.7, 0.55, 0.35), {}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> fill(0.0, 1.0);
  for (int row = 0; row < 3; ++row) {
    const double y0 = 3.0 + row * 2.6;  // rack 1 m deep, aisles 1.6 m
    const double x0 = 4.0, length = 12.0;
    for (int bay = 0; bay <= 6; ++bay) {  // posts every 2 m
      const double x = x0 + bay * length / 6;
      racks.mesh.box(Vec3(x, y0, 0), Vec3(x + 0.08, y0 + 0.08, 2.4));
      racks.mesh.box(Vec3(x, y0 + 0.92, 0), Vec3(x + 0.08, y0 + 1.0, 2.4));
    }
    for (double z : {0.1, 0.9, 1.7, 2.35}) {
      racks.mesh.box(Vec3(x0, y0, z), Vec3(x0 + length + 0.08, y0 + 1.0, z + 0.05));
      if (z > 2.0) continue;
      for (int slot = 0; slot < 12; ++slot) {
        if (fill(rng) < 0.35) continue;
        const double x = x0 + 0.15 + slot * 1.0;
        goods.mesh.box(Vec3(x, y0 + 0.1, z + 0.05), Vec3(x + 0.7, y0 + 0.9, z + 0.05 + 0.4 + 0.3 * fill(rng)));
      }
    }
  }
  s.parts = {std::move(floor), std::move(shell), std::move(racks), std::move(goods)};
  return s;
}

// Pillar field, 15 x 15 x 3 m (RACER's benchmark shape): columns on a jittered grid.
SceneFiles pillars() {
  SceneFiles s;
  s.comment = "Pillar field, 15 x 15 x 3 m: columns of 0.25-0.4 m radius on a jittered grid.";
  s.box_min = Vec3(0, 0, 0);
  s.box_max = Vec3(15, 15, 3);
  s.starts = {{1.0, 1.0, 1.0, 0.0}, {1.0, 2.5, 1.0, 0.0}, {2.5, 1.0, 1.0, 0.0}};
  ScenePart ground{"ground.obj", "rich", Vec3(0.42, 0.5, 0.38), {}};
  ground.mesh.groundQuad(-0.5, -0.5, 15.5, 15.5);
  ScenePart fence{"fence.obj", "rich", Vec3(0.6, 0.6, 0.62), {}};
  addPerimeter(fence.mesh, 0, 0, 15, 15, 1.2, 0.2);
  ScenePart columns{"pillars.ply", "rich", Vec3(0.7, 0.68, 0.64), {}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.6, 0.6), radius(0.25, 0.4);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      const double x = 2.5 + 2.6 * i + jitter(rng), y = 2.5 + 2.6 * j + jitter(rng);
      const double r = radius(rng);
      if (i == 0 && j == 0) continue;  // keep the start area clear
      columns.mesh.cylinder(Vec3(x, y, 0), Vec3(x, y, 3.2), r, 24);
    }
  }
  s.parts = {std::move(ground), std::move(fence), std::move(columns)};
  return s;
}

const std::vector<std::pair<std::string, std::function<SceneFiles()>>>& generators() {
  static const std::vector<std::pair<std::string, std::function<SceneFiles()>>> g = {
      {"industrial", industrial}, {"pillars", pillars}, {"warehouse", warehouse}};
  return g;
}

}  // namespace

std::vector<std::string> proceduralSceneNames() {
  std::vector<std::string> names;
  for (const auto& [n, f] : generators()) names.push_back(n);
  return names;
}

void writeProceduralScene(const std::string& name, const std::filesystem::path& dir) {
  for (const auto& [n, make] : generators()) {
    if (n == name) {
      writeSceneFiles(make(), dir / name);
      return;
    }
  }
  throw FileError("no procedural scene named '" + name + "'");
}

}  // namespace parallax::sim
