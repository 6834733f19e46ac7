// The look-around scan's sequence: every heading once, heights alternating, back at the end.

#include "core/mission/look_around.h"

#include <gtest/gtest.h>

#include <numbers>

namespace parallax::mission {
namespace {

TEST(LookAroundTest, EveryHeadingGetsAVerticalPairAndTheScanEndsAtItsHeight) {
  LookAroundParams params;  // 6 headings, 0.45 m
  const Vec3 centre(2.0, 3.0, 1.0);
  LookAround scan(centre, 0.3, /*skip_first=*/true, /*floor_z=*/0.25, params);
  Vec3 at = centre;
  std::vector<double> yaws;
  int hops_down = 0, hops_up = 0;
  while (scan.step() != LookAround::Step::kDone) {
    ASSERT_EQ(scan.step(), LookAround::Step::kTurn);
    yaws.push_back(scan.yaw());
    scan.next();  // turned
    ASSERT_EQ(scan.step(), LookAround::Step::kCaptureFirst);
    scan.next();
    const Vec3 goal = scan.hopGoal(at);
    EXPECT_EQ(goal.head<2>(), at.head<2>()) << "straight up or down";
    EXPECT_GE(goal.z(), 0.25 + params.min_height_m - 1e-9);
    (goal.z() < at.z() ? hops_down : hops_up) += 1;
    at = goal;
    scan.next();  // arrived
    ASSERT_EQ(scan.step(), LookAround::Step::kCaptureSecond);
    scan.next();
  }
  ASSERT_EQ(yaws.size(), 5u) << "the take-off pair looked along the first heading";
  for (std::size_t i = 0; i < yaws.size(); ++i) EXPECT_NEAR(angleDiff(yaws[i], 0.3 + double(i + 1) * std::numbers::pi / 3), 0.0, 1e-9);
  EXPECT_EQ(hops_down, 3);
  EXPECT_EQ(hops_up, 2);
  EXPECT_TRUE(scan.awayFromHeight(at)) << "the last hop went down: the agent flies back";
  EXPECT_DOUBLE_EQ(scan.backGoal(at).z(), centre.z());
}

TEST(LookAroundTest, NearTheFloorTheHopClimbs) {
  LookAroundParams params;
  const Vec3 centre(0.0, 0.0, 0.6);  // 0.35 m above a take-off spot at 0.25 m
  const LookAround scan(centre, 0.0, false, 0.25, params);
  EXPECT_NEAR(scan.hopGoal(centre).z(), 0.6 + params.vertical_baseline_m, 1e-9);
}

}  // namespace
}  // namespace parallax::mission
