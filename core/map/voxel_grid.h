#pragma once
// The dense voxel lattice of the exploration box. Voxel (i, j, k) covers
// [origin + i*res, origin + (i+1)*res) on each axis; its centre is at +res/2. The origin is
// the box minimum snapped down to the resolution, so voxel boundaries coincide with OctoMap's
// key grid (OctoMap keys are centred on multiples of the resolution from 0).

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "core/common/pose.h"

namespace parallax::map {

using VoxelIndex = Eigen::Vector3i;

class VoxelGrid {
 public:
  VoxelGrid() = default;
  VoxelGrid(const Vec3& box_min, const Vec3& box_max, double resolution_m) : res_(resolution_m) {
    for (int a = 0; a < 3; ++a) {
      const double lo = std::floor(box_min[a] / res_ + 1e-9);
      const double hi = std::ceil(box_max[a] / res_ - 1e-9);
      origin_[a] = lo * res_;
      dims_[a] = std::max(1, static_cast<int>(hi - lo));
    }
  }

  double resolution() const { return res_; }
  const Vec3& origin() const { return origin_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  Vec3 maxCorner() const { return origin_ + dims_.cast<double>() * res_; }
  std::int64_t size() const { return std::int64_t(dims_.x()) * dims_.y() * dims_.z(); }

  bool contains(const VoxelIndex& v) const {
    return (v.array() >= 0).all() && (v.array() < dims_.array()).all();
  }
  bool containsPoint(const Vec3& p) const {
    return (p.array() >= origin_.array()).all() && (p.array() < maxCorner().array()).all();
  }
  VoxelIndex indexOf(const Vec3& p) const {
    return VoxelIndex(static_cast<int>(std::floor((p.x() - origin_.x()) / res_)),
                      static_cast<int>(std::floor((p.y() - origin_.y()) / res_)),
                      static_cast<int>(std::floor((p.z() - origin_.z()) / res_)));
  }
  Vec3 center(const VoxelIndex& v) const { return origin_ + (v.cast<double>().array() + 0.5).matrix() * res_; }
  /// Linear address: x fastest.
  std::int64_t address(const VoxelIndex& v) const {
    return (std::int64_t(v.z()) * dims_.y() + v.y()) * dims_.x() + v.x();
  }
  VoxelIndex fromAddress(std::int64_t a) const {
    const int x = static_cast<int>(a % dims_.x());
    a /= dims_.x();
    return VoxelIndex(x, static_cast<int>(a % dims_.y()), static_cast<int>(a / dims_.y()));
  }

 private:
  double res_ = 0.1;
  Vec3 origin_ = Vec3::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
};

/// Inclusive voxel bounding box; empty when min > max on any axis.
struct VoxelBox {
  VoxelIndex min = VoxelIndex::Constant(std::numeric_limits<int>::max());
  VoxelIndex max = VoxelIndex::Constant(std::numeric_limits<int>::min());
  bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const VoxelIndex& v) {
    min = min.cwiseMin(v);
    max = max.cwiseMax(v);
  }
  void extend(const VoxelBox& b) {
    if (b.empty()) return;
    extend(b.min);
    extend(b.max);
  }
  VoxelBox inflated(int margin, const VoxelGrid& grid) const { return inflated(VoxelIndex::Constant(margin), grid); }
  VoxelBox inflated(const VoxelIndex& margin, const VoxelGrid& grid) const {
    if (empty()) return *this;
    VoxelBox b;
    b.min = (min - margin).cwiseMax(VoxelIndex::Zero());
    b.max = (max + margin).cwiseMin(grid.dims() - VoxelIndex::Ones());
    return b;
  }
  bool overlaps(const VoxelBox& o) const {
    return !empty() && !o.empty() && (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
  }
  bool contains(const VoxelIndex& v) const {
    return (v.array() >= min.array()).all() && (v.array() <= max.array()).all();
  }
};

}  // namespace parallax::map
