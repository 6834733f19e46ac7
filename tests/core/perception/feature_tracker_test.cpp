#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/perception/feature_tracker.h"
#include "drivers/sim/sim_world.h"
#include "tests/support/test_scenes.h"

namespace parallax::perception {
namespace {

TEST(FeatureTrackerTest, HammingDistanceCountsDifferingBits) {
  Descriptor a{}, b{};
  EXPECT_EQ(hammingDistance(a, b), 0);
  b[0] = 0b1011;
  b[31] = 0x80;
  EXPECT_EQ(hammingDistance(a, b), 4);
  a.fill(0xff);
  b.fill(0x00);
  EXPECT_EQ(hammingDistance(a, b), 256);
}

// The same corners seen again from a nearby pose must describe alike, and different corners
// must not: this is what lets the odometry recognise a landmark after its track was lost.
TEST(FeatureTrackerTest, DescriptorsRecogniseTheSameCornerAndTellOthersApart) {
  sim::SimParams sp;
  sp.start_airborne = true;
  sim::SimWorld world(test::roomScene(), sp, 1);
  const geometry::CameraIntrinsics k = world.streamIntrinsics();
  const Pose a = cameraPoseFromBody(Vec3(1.0, 2.0, 1.2), 0.0, 0.0);
  const Pose b = cameraPoseFromBody(Vec3(1.03, 2.02, 1.2), 0.02, 0.0);
  FeatureTracker tracker(FeatureTrackerParams{});
  const std::vector<FeatureTrack> first = tracker.track(world.renderRgb(a, 1, k));
  const std::vector<std::optional<Descriptor>> da = tracker.describe();
  ASSERT_EQ(da.size(), first.size());
  const std::vector<FeatureTrack> second = tracker.track(world.renderRgb(b, 2, k));
  const std::vector<std::optional<Descriptor>> db = tracker.describe();
  ASSERT_EQ(db.size(), second.size());

  std::vector<int> same, other;
  for (std::size_t j = 0; j < second.size(); ++j) {
    if (!db[j]) continue;
    for (std::size_t i = 0; i < first.size(); ++i) {
      if (!da[i]) continue;
      (first[i].id == second[j].id ? same : other).push_back(hammingDistance(*da[i], *db[j]));
    }
  }
  ASSERT_GT(same.size(), 40u) << "tracks away from the edge get descriptors";
  auto median = [](std::vector<int> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  std::printf("hamming: same corner median %d, other corners median %d\n", median(same), median(other));
  EXPECT_LT(median(same), 30);
  EXPECT_GT(median(other), 90);
  const auto described = std::count_if(db.begin(), db.end(), [](const auto& d) { return d.has_value(); });
  EXPECT_LT(described, static_cast<long>(db.size())) << "corners near the edge have no full patch";
}

}  // namespace
}  // namespace parallax::perception
