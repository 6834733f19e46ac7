#pragma once
// A scene as the generators build it (the built-in scenes, the random sweep scenes), and its
// writer: `scene.yaml` beside one mesh file per part, in the format loadScene reads.

#include <filesystem>
#include <string>
#include <vector>

#include "drivers/sim/mesh_builder.h"

namespace parallax::sim {

struct ScenePart {
  std::string file;  // .obj or .ply
  const char* texture = "rich";  // the scene YAML's texture name: "rich" or "weak"
  Vec3 color = Vec3(0.6, 0.6, 0.6);
  MeshBuilder mesh;
};

struct SceneFiles {
  std::string comment;  // the YAML's first line; may hold several lines, each becomes a comment
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();
  std::vector<std::vector<double>> starts;  // x, y, z, yaw (rad)
  std::vector<ScenePart> parts;
};

/// Writes `<dir>/scene.yaml` and the parts' mesh files, creating `dir`. Throws FileError.
void writeSceneFiles(const SceneFiles& scene, const std::filesystem::path& dir);

/// Walls of thickness `t` and height `h` around [x0,x1] x [y0,y1], standing just outside it.
void addPerimeter(MeshBuilder& m, double x0, double y0, double x1, double y1, double h, double t);

}  // namespace parallax::sim
