#include "drivers/sim/scene.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>

#include "core/common/errors.h"
#include "core/common/yaml_params.h"

namespace parallax::sim {

void MeshSpec::visit(ParamVisitor& v) {
  v.value("file", file);
  visitEnum(v, "up", up, {{"z", UpAxis::kZ}, {"y", UpAxis::kY}});
  visitEnum(v, "texture", texture, {{"rich", TextureKind::kRich}, {"weak", TextureKind::kWeak}});
  v.value("color", color);
}

void MeshSpec::validate() const {
  checkThat(!file.empty(), "file", "a mesh needs a file");
  checkSize("color", color.size(), 3);
  for (double c : color) checkRange("color", c, 0.0, 1.0);
}

void BoxSpec::visit(ParamVisitor& v) {
  v.value("min", min);
  v.value("max", max);
}

void BoxSpec::validate() const {
  checkSize("box.min", min.size(), 3);
  checkSize("box.max", max.size(), 3);
  for (int i = 0; i < 3; ++i) checkThat(max[i] > min[i], "box", "max must exceed min on every axis");
}

void SceneSpec::visit(ParamVisitor& v) {
  v.value("name", name);
  visitList(v, "meshes", meshes);
  visitGroup(v, "box", box);
  v.value("starts", starts);
}

void SceneSpec::validate() const {
  checkThat(!meshes.empty(), "meshes", "a scene needs at least one mesh");
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    try {
      meshes[i].validate();
    } catch (const ConfigError& e) {
      throw ConfigError("meshes[" + std::to_string(i) + "]." + e.what());
    }
  }
  box.validate();
  checkThat(!starts.empty(), "starts", "a scene needs at least one start pose");
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto& s = starts[i];
    const std::string key = "starts[" + std::to_string(i) + "]";
    checkSize(key, s.size(), 4);
    for (int a = 0; a < 3; ++a) {
      checkThat(s[a] >= box.min[a] && s[a] <= box.max[a], key, "start lies outside the box");
    }
  }
}

std::size_t Scene::triangleCount() const {
  std::size_t n = 0;
  for (const auto& m : meshes) n += m.triangles.size();
  return n;
}

TriangleMesh loadMeshFile(const std::filesystem::path& path, UpAxis up) {
  if (!std::filesystem::exists(path)) throw FileError(path.string() + ": mesh file not found");
  Assimp::Importer importer;
  const aiScene* ai = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_PreTransformVertices | aiProcess_FindDegenerates |
                         aiProcess_SortByPType);
  if (ai == nullptr) {
    throw FileError(path.string() + ": cannot read mesh: " + importer.GetErrorString());
  }
  TriangleMesh mesh;
  mesh.name = path.stem().string();
  for (unsigned m = 0; m < ai->mNumMeshes; ++m) {
    const aiMesh* am = ai->mMeshes[m];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned i = 0; i < am->mNumVertices; ++i) {
      const aiVector3D& v = am->mVertices[i];
      // y-up files (most DCC exports) are rotated +90 deg about x so that +y becomes +z.
      mesh.vertices.emplace_back(up == UpAxis::kZ ? Eigen::Vector3f(v.x, v.y, v.z)
                                                  : Eigen::Vector3f(v.x, -v.z, v.y));
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(base + int(face.mIndices[0]), base + int(face.mIndices[1]),
                                  base + int(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) throw FileError(path.string() + ": mesh has no triangles");
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw FileError(path.string() + ": mesh has non-finite vertices");
  }
  return mesh;
}

Scene loadScene(const std::filesystem::path& yaml_path) {
  const ParamDocument doc = ParamDocument::fromFile(yaml_path);
  SceneSpec spec;
  try {
    spec = readParams<SceneSpec>(doc);
  } catch (const ConfigError& e) {
    throw FileError(e.what());
  }
  Scene scene;
  scene.source = yaml_path;
  scene.name = spec.name.empty() ? yaml_path.parent_path().filename().string() : spec.name;
  scene.box = AxisAlignedBox{Vec3(spec.box.min[0], spec.box.min[1], spec.box.min[2]),
                             Vec3(spec.box.max[0], spec.box.max[1], spec.box.max[2])};
  for (const auto& s : spec.starts) scene.starts.push_back(StartPose{Vec3(s[0], s[1], s[2]), s[3]});
  const auto dir = yaml_path.parent_path();
  for (const MeshSpec& m : spec.meshes) {
    TriangleMesh mesh;
    try {
      mesh = loadMeshFile(dir / m.file, m.up);
    } catch (const FileError& e) {
      throw FileError(yaml_path.string() + ": " + e.what());
    }
    mesh.texture = m.texture;
    mesh.color = Eigen::Vector3f(float(m.color[0]), float(m.color[1]), float(m.color[2]));
    scene.meshes.push_back(std::move(mesh));
  }
  return scene;
}

std::filesystem::path resolveScenePath(const std::string& name_or_path,
                                       const std::filesystem::path& resource_dir) {
  const auto builtin = resource_dir / "scenes" / name_or_path / "scene.yaml";
  if (name_or_path.find('/') == std::string::npos && name_or_path.find('.') == std::string::npos) {
    if (std::filesystem::exists(builtin)) return builtin;
    std::string known;
    for (const auto& n : builtinSceneNames(resource_dir)) known += " " + n;
    throw FileError("unknown scene '" + name_or_path + "' (built-in scenes:" + known +
                    "; or give a path to a scene YAML file)");
  }
  std::filesystem::path p(name_or_path);
  if (std::filesystem::is_directory(p)) p /= "scene.yaml";
  if (!std::filesystem::exists(p)) throw FileError(p.string() + ": scene file not found");
  return p;
}

std::vector<std::string> builtinSceneNames(const std::filesystem::path& resource_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(resource_dir / "scenes", ec)) {
    if (std::filesystem::exists(entry.path() / "scene.yaml")) {
      names.push_back(entry.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace parallax::sim
