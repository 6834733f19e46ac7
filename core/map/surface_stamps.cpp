#include "core/map/surface_stamps.h"

#include <algorithm>
#include <cmath>

namespace parallax::map {

SurfaceStamps::SurfaceStamps(const OccupancyMap& map)
    : map_(map), odometer_(static_cast<std::size_t>(map.grid().size()), std::numeric_limits<float>::quiet_NaN()) {}

void SurfaceStamps::stampDepth(const DepthImage& depth, const Pose& T_W_C, const geometry::CameraIntrinsics& K,
                               double odometer_m) {
  const OccupancyMapParams& p = map_.params();
  const VoxelGrid& grid = map_.grid();
  const Mat3 R = T_W_C.linear();
  const Vec3 origin = T_W_C.translation();
  const float stamp = static_cast<float>(odometer_m);
  for (int v = 0; v < depth.height(); v += p.pixel_step) {
    for (int u = 0; u < depth.width(); u += p.pixel_step) {
      const float d = depth.at(u, v);
      if (!(d > 0.0f) || !std::isfinite(d) || d < p.min_depth_m) continue;
      const Vec3 ray = R * Vec3((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      const double length = ray.norm() * double(d);
      if (length > p.max_ray_length_m) continue;  // a shortened ray ends in a miss
      const Vec3 end = origin + ray * (double(d) + p.hit_nudge_m / ray.norm());
      const VoxelIndex v_index = grid.indexOf(end);
      if (!grid.contains(v_index)) continue;
      float& s = odometer_[static_cast<std::size_t>(grid.address(v_index))];
      if (std::isnan(s) || s < stamp) s = stamp;
    }
  }
}

std::optional<double> SurfaceStamps::latestNear(const Vec3& p) const {
  const VoxelGrid& grid = map_.grid();
  const VoxelIndex c = grid.indexOf(p);
  std::optional<double> latest;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const VoxelIndex v = c + VoxelIndex(dx, dy, dz);
        if (!grid.contains(v) || map_.state(v) != VoxelState::kOccupied) continue;
        const float s = odometer_[static_cast<std::size_t>(grid.address(v))];
        if (!std::isnan(s) && (!latest || s > *latest)) latest = s;
      }
  return latest;
}

void SurfaceStamps::clear() { std::fill(odometer_.begin(), odometer_.end(), std::numeric_limits<float>::quiet_NaN()); }

}  // namespace parallax::map
