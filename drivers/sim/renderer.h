#pragma once
// Embree ray caster for the simulator: RGB and metric z-depth images of a pinhole camera,
// closest-surface distance queries for collision detection, and single rays.
//
// Thread contract: thread-safe after construction (all queries are const); render() itself
// splits the image over `threads` worker threads.

#include <memory>
#include <optional>

#include "core/common/image.h"
#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/geometry/camera_model.h"
#include "drivers/sim/scene.h"

namespace parallax::sim {

struct RenderParams {
  int threads = 2;                   // the target machine has two cores
  double image_noise_std_dn = 1.5;   // Gaussian sensor noise, 8-bit digital numbers
  double ambient = 0.35;             // Lambertian shading: I = albedo (ambient + diffuse |n.l|)
  double diffuse = 0.65;
  std::vector<double> sun_direction = {0.4, 0.25, 0.88};  // towards the light, world frame

  void visit(ParamVisitor& v);
  void validate() const;
};

class EmbreeRenderer {
 public:
  EmbreeRenderer(const Scene& scene, const RenderParams& params);
  ~EmbreeRenderer();
  EmbreeRenderer(const EmbreeRenderer&) = delete;
  EmbreeRenderer& operator=(const EmbreeRenderer&) = delete;

  /// Renders the view of a camera with optical-frame pose T_W_C. Either output may be null.
  /// Depth is z-depth in metres (0 where no surface is hit). `noise_seed` makes the image
  /// noise reproducible; it does not depend on the thread count.
  void render(const Pose& T_W_C, const geometry::CameraIntrinsics& intrinsics, RgbImage* rgb,
              DepthImage* depth, std::uint64_t noise_seed) const;

  /// Distance from p to the nearest surface, or `max_distance` if none is closer.
  double distanceToSurface(const Vec3& p, double max_distance) const;

  /// True when p is enclosed by closed, outward-facing geometry: most of 14 rays (axes and
  /// diagonals) hit the back of a surface. Used to reject start poses inside obstacles.
  bool insideGeometry(const Vec3& p) const;

  /// Distance along a unit direction to the first surface, if any within max_range.
  std::optional<double> castRay(const Vec3& origin, const Vec3& direction,
                                double max_range) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace parallax::sim
