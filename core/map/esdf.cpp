#include "core/map/esdf.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace parallax::map {

void EsdfParams::visit(ParamVisitor& v) {
  v.value("max_distance_m", max_distance_m, ParamRange::between(0.1, 20.0));
  v.value("unknown_is_occupied", unknown_is_occupied);
  v.value("min_occupied_neighbours", min_occupied_neighbours, ParamRange::between(0, 26));
}

void EsdfParams::validate() const {}

namespace {
// A finite "infinity" in squared cells: 1e20 breaks the lower-envelope arithmetic in float.
constexpr float kInf = 1e6f;

// 1-D squared distance transform of f over n samples (Felzenszwalb & Huttenlocher 2012):
// d[q] = min_p (q - p)^2 + f[p]. v, z are scratch of size n and n + 1.
void transform1d(const float* f, float* d, int n, int* v, float* z) {
  constexpr float kBoundary = std::numeric_limits<float>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -kBoundary;
  z[1] = kBoundary;
  for (int q = 1; q < n; ++q) {
    float s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + float(q) * q) - (f[p] + float(p) * p)) / (2.0f * float(q - p));
      if (s > z[k]) break;
      --k;  // z[0] = -inf, so k never drops below 0
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kBoundary;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < float(q)) ++k;
    const float dq = float(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}
}  // namespace

Esdf::Esdf(const OccupancyMap& map, const EsdfParams& params) : map_(map), params_(params) {
  validateParams(params_);
  distance_.assign(static_cast<std::size_t>(map_.grid().size()), float(params_.max_distance_m));
  recomputeAll();
}

bool Esdf::isObstacle(VoxelState s) const {
  return s == VoxelState::kOccupied || (params_.unknown_is_occupied && s == VoxelState::kUnknown);
}

bool Esdf::isObstacleAt(const VoxelIndex& v) const {
  const VoxelState s = map_.state(v);
  if (!isObstacle(s)) return false;
  if (s != VoxelState::kOccupied || params_.min_occupied_neighbours == 0) return true;
  int neighbours = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx | dy | dz) == 0) continue;
        if (map_.state(v + VoxelIndex(dx, dy, dz)) == VoxelState::kOccupied && ++neighbours >= params_.min_occupied_neighbours) {
          return true;
        }
      }
  return false;
}

void Esdf::recomputeAll() {
  VoxelBox all;
  all.extend(VoxelIndex::Zero());
  all.extend(map_.grid().dims() - VoxelIndex::Ones());
  recompute(all, all);
}

void Esdf::update(const MapChanges& changes) {
  VoxelBox changed;
  for (const auto& c : changes.changed) {
    if (isObstacle(c.before) != isObstacle(c.after)) changed.extend(map_.grid().fromAddress(c.address));
  }
  last_volume_ = 0;
  if (changed.empty()) return;
  const int margin = static_cast<int>(std::ceil(params_.max_distance_m / map_.grid().resolution()));
  recompute(changed.inflated(2 * margin, map_.grid()), changed.inflated(margin, map_.grid()));
}

void Esdf::recompute(const VoxelBox& box, const VoxelBox& write) {
  const VoxelGrid& g = map_.grid();
  const VoxelIndex size = box.max - box.min + VoxelIndex::Ones();
  const std::int64_t n = std::int64_t(size.x()) * size.y() * size.z();
  last_volume_ = n;
  pos_.resize(n);
  neg_.resize(n);
  const int longest = size.maxCoeff();
  f_.resize(longest);
  d_.resize(longest);
  z_.resize(longest + 1);
  v_.resize(longest);
  auto local = [&](int x, int y, int z) { return (std::int64_t(z) * size.y() + y) * size.x() + x; };

  for (int z = 0; z < size.z(); ++z) {
    for (int y = 0; y < size.y(); ++y) {
      for (int x = 0; x < size.x(); ++x) {
        const bool obstacle = isObstacleAt(box.min + VoxelIndex(x, y, z));
        pos_[local(x, y, z)] = obstacle ? 0.0f : kInf;  // distance to obstacles
        neg_[local(x, y, z)] = obstacle ? kInf : 0.0f;  // distance to free space
      }
    }
  }
  // Separable passes along x, y and z on both fields.
  for (std::vector<float>* field : {&pos_, &neg_}) {
    std::vector<float>& F = *field;
    for (int z = 0; z < size.z(); ++z) {
      for (int y = 0; y < size.y(); ++y) {
        float* row = &F[local(0, y, z)];
        std::copy(row, row + size.x(), f_.begin());
        transform1d(f_.data(), row, size.x(), v_.data(), z_.data());
      }
    }
    for (int z = 0; z < size.z(); ++z) {
      for (int x = 0; x < size.x(); ++x) {
        for (int y = 0; y < size.y(); ++y) f_[y] = F[local(x, y, z)];
        transform1d(f_.data(), d_.data(), size.y(), v_.data(), z_.data());
        for (int y = 0; y < size.y(); ++y) F[local(x, y, z)] = d_[y];
      }
    }
    for (int y = 0; y < size.y(); ++y) {
      for (int x = 0; x < size.x(); ++x) {
        for (int z = 0; z < size.z(); ++z) f_[z] = F[local(x, y, z)];
        transform1d(f_.data(), d_.data(), size.z(), v_.data(), z_.data());
        for (int z = 0; z < size.z(); ++z) F[local(x, y, z)] = d_[z];
      }
    }
  }
  const float res = float(g.resolution());
  const float max_d = float(params_.max_distance_m);
  for (int z = write.min.z(); z <= write.max.z(); ++z) {
    for (int y = write.min.y(); y <= write.max.y(); ++y) {
      for (int x = write.min.x(); x <= write.max.x(); ++x) {
        const std::int64_t l = local(x - box.min.x(), y - box.min.y(), z - box.min.z());
        // Signed distance as FUEL: outside = distance to obstacles; inside = -(distance to
        // free space) + one voxel, so the boundary voxels sit at 0.
        float d = std::sqrt(pos_[l]) * res;
        if (neg_[l] > 0.0f) d += -std::sqrt(neg_[l]) * res + res;
        distance_[g.address(VoxelIndex(x, y, z))] = std::clamp(d, -max_d, max_d);
      }
    }
  }
}

double Esdf::voxelDistance(const VoxelIndex& v) const {
  if (!map_.grid().contains(v)) return -params_.max_distance_m;
  return distance_[map_.grid().address(v)];
}

double Esdf::distance(const Vec3& p) const {
  Vec3 unused;
  return distanceAndGradient(p, unused);
}

double Esdf::distanceAndGradient(const Vec3& p, Vec3& gradient) const {
  const VoxelGrid& g = map_.grid();
  const double res = g.resolution();
  // Interpolate between the eight surrounding voxel centres.
  const Vec3 q = (p - g.origin()) / res - Vec3::Constant(0.5);
  const Eigen::Vector3i base(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())),
                             static_cast<int>(std::floor(q.z())));
  const Vec3 t = q - base.cast<double>();
  double c[2][2][2];
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy)
      for (int dz = 0; dz < 2; ++dz) c[dx][dy][dz] = voxelDistance(base + VoxelIndex(dx, dy, dz));
  const double c00 = c[0][0][0] * (1 - t.x()) + c[1][0][0] * t.x();
  const double c01 = c[0][0][1] * (1 - t.x()) + c[1][0][1] * t.x();
  const double c10 = c[0][1][0] * (1 - t.x()) + c[1][1][0] * t.x();
  const double c11 = c[0][1][1] * (1 - t.x()) + c[1][1][1] * t.x();
  const double c0 = c00 * (1 - t.y()) + c10 * t.y();
  const double c1 = c01 * (1 - t.y()) + c11 * t.y();
  const double value = c0 * (1 - t.z()) + c1 * t.z();
  gradient.z() = (c1 - c0) / res;
  gradient.y() = ((c10 - c00) * (1 - t.z()) + (c11 - c01) * t.z()) / res;
  gradient.x() = ((1 - t.y()) * (1 - t.z()) * (c[1][0][0] - c[0][0][0]) + t.y() * (1 - t.z()) * (c[1][1][0] - c[0][1][0]) +
                  (1 - t.y()) * t.z() * (c[1][0][1] - c[0][0][1]) + t.y() * t.z() * (c[1][1][1] - c[0][1][1])) /
                 res;
  return value;
}

}  // namespace parallax::map
