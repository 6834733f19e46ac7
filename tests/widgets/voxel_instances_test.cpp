#include "widgets/voxel_instances.h"

#include <gtest/gtest.h>

namespace parallax::widgets {
namespace {

std::array<float, 3> grey(const Vec3&) { return {0.5f, 0.5f, 0.5f}; }

std::vector<Vec3> row(int from, int to, double z = 0.05) {
  std::vector<Vec3> v;
  for (int i = from; i < to; ++i) v.push_back(Vec3(0.1 * i + 0.05, 0.05, z));
  return v;
}

TEST(VoxelInstancesTest, AGrowingMapUploadsOnlyTheNewSlots) {
  VoxelInstances vi;
  const auto first = vi.update(row(0, 100), 0.1, grey);
  EXPECT_TRUE(first.reallocate);
  EXPECT_EQ(vi.usedSlots(), 100);
  const auto same = vi.update(row(0, 100), 0.1, grey);
  EXPECT_FALSE(same.reallocate);
  EXPECT_EQ(same.slot_count, 0) << "an unchanged map uploads nothing";
  const auto grown = vi.update(row(0, 110), 0.1, grey);
  EXPECT_FALSE(grown.reallocate);
  EXPECT_EQ(grown.first_slot, 100);
  EXPECT_EQ(grown.slot_count, 10);
  EXPECT_EQ(vi.visible(), 110);
}

TEST(VoxelInstancesTest, AVanishedVoxelIsHiddenAndItsSlotReused) {
  VoxelInstances vi;
  vi.update(row(0, 50), 0.1, grey);
  std::vector<Vec3> without = row(0, 50);
  without.erase(without.begin() + 20);  // carved free by a later ray
  const auto removed = vi.update(without, 0.1, grey);
  EXPECT_EQ(removed.first_slot, 20);
  EXPECT_EQ(removed.slot_count, 1);
  EXPECT_EQ(vi.data()[20 * VoxelInstances::kFloats + 3], 0.0f) << "hidden";
  EXPECT_EQ(vi.visible(), 49);
  std::vector<Vec3> with_new = without;
  with_new.push_back(Vec3(0.05, 0.05, 1.05));
  const auto added = vi.update(with_new, 0.1, grey);
  EXPECT_EQ(added.first_slot, 20) << "the free slot is reused";
  EXPECT_EQ(vi.usedSlots(), 50);
  EXPECT_EQ(vi.data()[20 * VoxelInstances::kFloats + 3], 1.0f);
  EXPECT_FLOAT_EQ(vi.data()[20 * VoxelInstances::kFloats + 2], 1.05f);
}

TEST(VoxelInstancesTest, TheBufferGrowsByDoublingAndMergedUploadsCoverEveryChange) {
  VoxelInstances vi;
  vi.update(row(0, 1000), 0.1, grey);
  const int capacity = vi.capacity();
  EXPECT_GE(capacity, 1000);
  const auto grow = vi.update(row(0, capacity + 1), 0.1, grey);
  EXPECT_TRUE(grow.reallocate);
  EXPECT_GE(vi.capacity(), 2 * capacity);
  EXPECT_FALSE(vi.update(row(0, capacity + 100), 0.1, grey).reallocate) << "room to grow after a reallocation";
  VoxelInstances::Upload a{false, 10, 5}, b{false, 40, 2};
  a.merge(b);
  EXPECT_EQ(a.first_slot, 10);
  EXPECT_EQ(a.slot_count, 32);
  a.merge({true, 0, 0});
  EXPECT_TRUE(a.reallocate);
}

}  // namespace
}  // namespace parallax::widgets
