#pragma once
// Analytic scenes built in memory for tests: known geometry, no files.

#include "drivers/sim/mesh_builder.h"
#include "drivers/sim/scene.h"

namespace parallax::test {

/// A wall: the plane x = wall_x facing -x, spanning y, z in [-20, 20], plus a ground plane at
/// z = 0 far below nothing else. Box [-5, wall_x] x [-5, 5] x [0, 3].
inline sim::Scene wallScene(double wall_x = 5.0) {
  sim::Scene s;
  s.name = "wall";
  sim::MeshBuilder wall;
  wall.box(Vec3(wall_x, -20, -20), Vec3(wall_x + 0.5, 20, 20));
  s.meshes.push_back(wall.build("wall"));
  sim::MeshBuilder ground;
  ground.groundQuad(-20, -20, wall_x, 20, 0.0);
  s.meshes.push_back(ground.build("ground"));
  s.box = sim::AxisAlignedBox{Vec3(-5, -5, 0), Vec3(wall_x, 5, 3)};
  s.starts = {{Vec3(0, 0, 1), 0.0}, {Vec3(0, 2, 1), 0.0}, {Vec3(0, -2, 1), 0.0}};
  return s;
}

/// An open field: a ground plane only, with a single box obstacle at `box_min`-`box_max`.
inline sim::Scene boxScene(const Vec3& box_min, const Vec3& box_max) {
  sim::Scene s;
  s.name = "box";
  sim::MeshBuilder obstacle;
  obstacle.box(box_min, box_max);
  s.meshes.push_back(obstacle.build("box"));
  sim::MeshBuilder ground;
  ground.groundQuad(-50, -50, 50, 50, 0.0);
  s.meshes.push_back(ground.build("ground"));
  s.box = sim::AxisAlignedBox{Vec3(-10, -10, 0), Vec3(10, 10, 3)};
  s.starts = {{Vec3(0, 0, 1), 0.0}, {Vec3(0, 2, 1), 0.0}, {Vec3(2, 0, 1), 0.0}};
  return s;
}

/// A closed room for short missions: floor, four walls just outside the box [0, 6] x [0, 4] x
/// [0, 2.5], and one crate in the middle; the drone starts at (1, 2, 1) facing +x (a fleet's
/// other two drones 1.3 m to either side).
inline sim::Scene roomScene() {
  sim::Scene s;
  s.name = "room";
  sim::MeshBuilder walls;
  walls.box(Vec3(-0.3, -0.3, 0), Vec3(0.0, 4.3, 2.5));
  walls.box(Vec3(6.0, -0.3, 0), Vec3(6.3, 4.3, 2.5));
  walls.box(Vec3(0, -0.3, 0), Vec3(6, 0.0, 2.5));
  walls.box(Vec3(0, 4.0, 0), Vec3(6, 4.3, 2.5));
  s.meshes.push_back(walls.build("walls"));
  sim::MeshBuilder crate;
  crate.box(Vec3(3.2, 1.5, 0), Vec3(4.0, 2.5, 0.8));
  s.meshes.push_back(crate.build("crate"));
  sim::MeshBuilder ground;
  ground.groundQuad(-1, -1, 7, 5, 0.0);
  s.meshes.push_back(ground.build("ground"));
  s.box = sim::AxisAlignedBox{Vec3(0, 0, 0), Vec3(6, 4, 2.5)};
  s.starts = {{Vec3(1, 2, 1), 0.0}, {Vec3(1, 0.7, 1), 0.0}, {Vec3(1, 3.3, 1), 0.0}};  // 1.3 m apart
  return s;
}

/// A corridor 1.2 m wide (y in [-0.6, 0.6]) and 3 m high from x = 0 to 10, its walls solid to
/// the box's sides, opening at x = 0 onto a hall x in [-4, 0]. Box [-4, 10] x [-3, 3] x [0, 3].
inline sim::Scene corridorScene() {
  sim::Scene s;
  s.name = "corridor";
  sim::MeshBuilder walls;
  walls.box(Vec3(0, 0.6, 0), Vec3(10, 3.5, 3.0));
  walls.box(Vec3(0, -3.5, 0), Vec3(10, -0.6, 3.0));
  walls.box(Vec3(10, -3.5, 0), Vec3(10.5, 3.5, 3.0));  // the corridor's far end
  s.meshes.push_back(walls.build("walls"));
  sim::MeshBuilder ground;
  ground.groundQuad(-5, -4, 11, 4, 0.0);
  s.meshes.push_back(ground.build("ground"));
  s.box = sim::AxisAlignedBox{Vec3(-4, -3, 0), Vec3(10, 3, 3)};
  s.starts = {{Vec3(-2.5, 0, 1.5), 0.0}};
  return s;
}

/// The room of roomScene() with a second room behind its east wall, x in [6.3, 10], seen only
/// through a slot `slot_width` wide in that wall (centred at y = 2, floor to ceiling): too
/// narrow for the drone below about 0.8 m. Box [0, 10] x [0, 4] x [0, 2.5].
inline sim::Scene slotScene(double slot_width = 0.5) {
  sim::Scene s;
  s.name = "slot";
  const double y0 = 2.0 - slot_width / 2.0, y1 = 2.0 + slot_width / 2.0;
  sim::MeshBuilder walls;
  walls.box(Vec3(-0.3, -0.3, 0), Vec3(0.0, 4.3, 2.5));
  walls.box(Vec3(0, -0.3, 0), Vec3(10, 0.0, 2.5));
  walls.box(Vec3(0, 4.0, 0), Vec3(10, 4.3, 2.5));
  walls.box(Vec3(6.0, 0.0, 0), Vec3(6.3, y0, 2.5));  // the wall between the rooms, cut by the slot
  walls.box(Vec3(6.0, y1, 0), Vec3(6.3, 4.0, 2.5));
  walls.box(Vec3(10.0, -0.3, 0), Vec3(10.3, 4.3, 2.5));
  s.meshes.push_back(walls.build("walls"));
  sim::MeshBuilder crate;
  crate.box(Vec3(3.2, 1.5, 0), Vec3(4.0, 2.5, 0.8));
  s.meshes.push_back(crate.build("crate"));
  sim::MeshBuilder ground;
  ground.groundQuad(-1, -1, 11, 5, 0.0);
  s.meshes.push_back(ground.build("ground"));
  s.box = sim::AxisAlignedBox{Vec3(0, 0, 0), Vec3(10, 4, 2.5)};
  s.starts = {{Vec3(1, 2, 1), 0.0}};
  return s;
}

}  // namespace parallax::test
