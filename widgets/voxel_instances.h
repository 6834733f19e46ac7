#pragma once
// The map view's voxels as GPU instances in stable slots. A new snapshot rewrites only the
// slots of voxels that appeared or vanished, and reports the range of slots to upload, so the
// instance buffer is updated in place (glBufferSubData) instead of re-uploaded: a depth image
// changes a few hundred voxels of tens of thousands. A vanished voxel's slot is hidden and
// reused by the next new one; the buffer grows by doubling.
//
// No Qt or OpenGL here: the class is tested on its own.

#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "core/common/pose.h"

namespace parallax::widgets {

class VoxelInstances {
 public:
  static constexpr int kFloats = 7;  // x y z visible(0|1) r g b

  /// What the GPU buffer needs after an update.
  struct Upload {
    bool reallocate = false;  // the buffer must be (re)allocated to capacity() and filled
    int first_slot = 0;       // otherwise: write slots [first_slot, first_slot + slot_count)
    int slot_count = 0;
    void merge(const Upload& later);
  };
  using Colour = std::function<std::array<float, 3>(const Vec3&)>;

  Upload update(const std::vector<Vec3>& occupied, double voxel_size_m, const Colour& colour);
  const std::vector<float>& data() const { return data_; }  // capacity() slots
  int usedSlots() const { return used_slots_; }  // draw this many ("slots" is a Qt macro)
  int capacity() const { return static_cast<int>(data_.size() / kFloats); }
  int visible() const { return static_cast<int>(slot_of_.size()); }

 private:
  static std::int64_t key(const Vec3& p, double voxel_size_m);
  std::unordered_map<std::int64_t, int> slot_of_;
  std::vector<int> free_;
  std::vector<float> data_;
  int used_slots_ = 0;
};

}  // namespace parallax::widgets
