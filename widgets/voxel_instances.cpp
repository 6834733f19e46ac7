#include "widgets/voxel_instances.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace parallax::widgets {

void VoxelInstances::Upload::merge(const Upload& later) {
  if (later.reallocate) reallocate = true;
  if (reallocate || later.slot_count == 0) return;
  if (slot_count == 0) {
    first_slot = later.first_slot;
    slot_count = later.slot_count;
    return;
  }
  const int end = std::max(first_slot + slot_count, later.first_slot + later.slot_count);
  first_slot = std::min(first_slot, later.first_slot);
  slot_count = end - first_slot;
}

std::int64_t VoxelInstances::key(const Vec3& p, double voxel_size_m) {
  // 21 bits per axis around zero: +-1e6 voxels, far beyond any exploration box.
  constexpr std::int64_t kOffset = 1 << 20, kMask = (1 << 21) - 1;
  auto q = [&](double v) { return (static_cast<std::int64_t>(std::floor(v / voxel_size_m)) + kOffset) & kMask; };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

VoxelInstances::Upload VoxelInstances::update(const std::vector<Vec3>& occupied, double voxel_size_m, const Colour& colour) {
  Upload out;
  int lo = capacity(), hi = -1;
  auto touched = [&](int slot) {
    lo = std::min(lo, slot);
    hi = std::max(hi, slot);
  };
  std::unordered_set<std::int64_t> now;
  now.reserve(occupied.size());
  for (const Vec3& p : occupied) now.insert(key(p, voxel_size_m));
  for (auto it = slot_of_.begin(); it != slot_of_.end();) {
    if (now.contains(it->first)) {
      ++it;
      continue;
    }
    data_[std::size_t(it->second) * kFloats + 3] = 0.0f;  // hidden until reused
    free_.push_back(it->second);
    touched(it->second);
    it = slot_of_.erase(it);
  }
  // Room for twice what is needed now: a growing map reallocates O(log n) times.
  const int needed = used_slots_ + std::max(0, static_cast<int>(occupied.size()) - visible() - static_cast<int>(free_.size()));
  if (needed > capacity()) {
    data_.resize(std::size_t(std::max({1024, 2 * capacity(), 2 * needed})) * kFloats, 0.0f);
    out.reallocate = true;
  }
  for (const Vec3& p : occupied) {
    const std::int64_t k = key(p, voxel_size_m);
    if (slot_of_.contains(k)) continue;
    int slot;
    if (!free_.empty()) {
      slot = free_.back();
      free_.pop_back();
    } else {
      slot = used_slots_++;
    }
    slot_of_.emplace(k, slot);
    const auto c = colour(p);
    float* d = data_.data() + std::size_t(slot) * kFloats;
    d[0] = float(p.x());
    d[1] = float(p.y());
    d[2] = float(p.z());
    d[3] = 1.0f;
    d[4] = c[0];
    d[5] = c[1];
    d[6] = c[2];
    touched(slot);
  }
  if (!out.reallocate && hi >= lo) {
    out.first_slot = lo;
    out.slot_count = hi - lo + 1;
  }
  return out;
}

}  // namespace parallax::widgets
