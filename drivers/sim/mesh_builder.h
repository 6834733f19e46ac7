#pragma once
// Builds triangle meshes from primitives (for the procedural built-in scenes and tests) and
// writes them as OBJ or PLY. Reading always goes through assimp (scene.h).

#include <filesystem>

#include "drivers/sim/scene.h"

namespace parallax::sim {

class MeshBuilder {
 public:
  /// Axis-aligned box, outward-facing triangles.
  MeshBuilder& box(const Vec3& min, const Vec3& max);
  /// Horizontal rectangle at height z (normal +z).
  MeshBuilder& groundQuad(double x0, double y0, double x1, double y1, double z = 0.0);
  /// Solid cylinder with caps; axis from `a` to `b`.
  MeshBuilder& cylinder(const Vec3& a, const Vec3& b, double radius, int segments = 32);
  /// Open tube: outer and inner walls plus annular rims at both ends; the inside is hollow.
  MeshBuilder& tube(const Vec3& a, const Vec3& b, double outer_radius, double inner_radius,
                    int segments = 48);

  TriangleMesh build(std::string name) const;
  std::size_t triangleCount() const { return triangles_.size(); }

 private:
  int vertex(const Vec3& p);
  void triangle(int a, int b, int c) { triangles_.emplace_back(a, b, c); }
  void quad(int a, int b, int c, int d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
  std::vector<Eigen::Vector3f> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
};

/// Writes an OBJ (vertices and faces only). Throws FileError when the file cannot be written.
void writeObj(const TriangleMesh& mesh, const std::filesystem::path& path);
/// Writes an ASCII PLY (vertices and faces only).
void writePly(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace parallax::sim
