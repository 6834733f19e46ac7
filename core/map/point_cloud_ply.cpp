#include "core/map/point_cloud_ply.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/common/errors.h"

namespace parallax::map {

void writePointCloudPly(const std::filesystem::path& path, std::span<const Vec3> points, std::string_view comment,
                        double z_low, double z_high) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw FileError(path.string() + ": cannot write file");
  std::fprintf(f, "ply\nformat ascii 1.0\ncomment %.*s\n"
                  "element vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
                  "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n",
               int(comment.size()), comment.data(), points.size());
  const double span = std::max(1e-6, z_high - z_low);
  for (const Vec3& p : points) {
    const double t = std::clamp((p.z() - z_low) / span, 0.0, 1.0);
    const int r = int(255 * t), g = int(255 * (1 - std::abs(2 * t - 1))), b = int(255 * (1 - t));
    std::fprintf(f, "%.3f %.3f %.3f %d %d %d\n", p.x(), p.y(), p.z(), r, g, b);
  }
  // A full disk shows when the buffer is flushed: the close's result counts too.
  const bool ok = std::ferror(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) throw FileError(path.string() + ": write failed (disk full?)");
}

}  // namespace parallax::map
