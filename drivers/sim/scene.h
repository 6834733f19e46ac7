#pragma once
// A simulator scene: triangle meshes, the exploration box and the drones' start poses,
// described by a YAML file (docs/simulator.md):
//
//   meshes:
//     - file: yard.obj        # relative to the YAML file; OBJ, PLY, or anything assimp reads
//       up: z                 # z (default) or y
//       texture: rich         # rich (default) or weak
//       color: [0.6, 0.6, 0.6]  # optional base albedo
//   box: {min: [0, 0, 0], max: [15, 15, 3]}
//   starts: [[1.0, 1.0, 1.0, 0.0]]   # x, y, z, yaw (rad), one per drone
//
// All geometry is converted to the world frame of core/common/pose.h (z up) on load.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/params.h"
#include "core/common/pose.h"

namespace parallax::sim {

enum class TextureKind { kRich, kWeak };
enum class UpAxis { kZ, kY };

struct MeshSpec {
  std::string file;
  UpAxis up = UpAxis::kZ;
  TextureKind texture = TextureKind::kRich;
  std::vector<double> color = {0.6, 0.6, 0.6};
  void visit(ParamVisitor& v);
  void validate() const;
};

struct BoxSpec {
  std::vector<double> min = {0, 0, 0};
  std::vector<double> max = {10, 10, 3};
  void visit(ParamVisitor& v);
  void validate() const;
};

struct SceneSpec {
  std::string name;  // optional; defaults to the folder name
  std::vector<MeshSpec> meshes;
  BoxSpec box;
  std::vector<std::vector<double>> starts;
  void visit(ParamVisitor& v);
  void validate() const;
};

struct TriangleMesh {
  std::string name;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  TextureKind texture = TextureKind::kRich;
  Eigen::Vector3f color{0.6f, 0.6f, 0.6f};
};

struct AxisAlignedBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  bool contains(const Vec3& p, double margin = 0.0) const {
    return (p.array() >= min.array() + margin).all() && (p.array() <= max.array() - margin).all();
  }
  Vec3 size() const { return max - min; }
};

struct StartPose {
  Vec3 position = Vec3::Zero();
  double yaw_rad = 0.0;
};

struct Scene {
  std::string name;
  std::filesystem::path source;  // the YAML file
  std::vector<TriangleMesh> meshes;
  AxisAlignedBox box;
  std::vector<StartPose> starts;
  std::size_t triangleCount() const;
};

/// Loads a scene YAML and its meshes. Throws FileError or ConfigError naming the file and
/// the problem (missing file, unreadable mesh, unknown key, start outside the box, ...).
Scene loadScene(const std::filesystem::path& yaml_path);

/// Reads one mesh file with assimp, converting to z up. Throws FileError.
TriangleMesh loadMeshFile(const std::filesystem::path& path, UpAxis up);

/// Resolves `--scene` arguments: a built-in name ("industrial") is looked up in
/// `<resource_dir>/scenes/<name>/scene.yaml`; anything else is a path to a YAML file.
std::filesystem::path resolveScenePath(const std::string& name_or_path,
                                       const std::filesystem::path& resource_dir);

/// Names of the built-in scenes found under `<resource_dir>/scenes`.
std::vector<std::string> builtinSceneNames(const std::filesystem::path& resource_dir);

}  // namespace parallax::sim
