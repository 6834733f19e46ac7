// The dormant frontier a drone looks at before its exploration ends
// (core/planning/dormant_look.h), in the room seen from its middle.
#include <gtest/gtest.h>

#include <memory>

#include "core/planning/dormant_look.h"
#include "tests/support/room_planner_suite.h"

namespace parallax::planning {
namespace {

class DormantLookTest : public test::RoomPlannerSuite {
 protected:
  static constexpr double kClearance = 0.4;
};

TEST_F(DormantLookTest, TheLargestOpenDormantFrontierIsLookedAtFromItsKnownSide) {
  ASSERT_FALSE(room_->frontiers().dormant().empty());
  const std::optional<DormantLook> look = chooseDormantLook(*room_, nullptr, kClearance, 0, {}, 1.0, *planner_);
  ASSERT_TRUE(look) << "some dormant frontier of the room has cells where a drone could be";
  const exploration::Frontier* f = room_->frontiers().find(look->frontier_id);
  ASSERT_NE(f, nullptr);
  EXPECT_TRUE(f->dormant);
  EXPECT_GT(look->open_cells, 0u);
  EXPECT_LE(look->open_cells, f->cells.size());
  ASSERT_FALSE(look->goals.empty());
  EXPECT_LE(look->goals.size(), 3u);
  for (const Vec3& goal : look->goals) {
    EXPECT_TRUE(planner_->traversable(goal) || look->goals.size() == 1);
    if (look->yaw) {
      const Vec3 facing(std::cos(*look->yaw), std::sin(*look->yaw), 0.0);
      EXPECT_LT((goal - look->mean).dot(facing), 0.5) << "a place to look from is on the known side";
    }
  }
  // None of the room's dormant frontiers has more open cells than the chosen one.
  EXPECT_FALSE(chooseDormantLook(*room_, nullptr, kClearance, static_cast<int>(look->open_cells), {}, 1.0, *planner_));
}

TEST_F(DormantLookTest, AFrontierLookedAtIsNotChosenAgain) {
  const std::optional<DormantLook> first = chooseDormantLook(*room_, nullptr, kClearance, 0, {}, 1.0, *planner_);
  ASSERT_TRUE(first);
  const std::optional<DormantLook> second = chooseDormantLook(*room_, nullptr, kClearance, 0, {first->mean}, 1.0, *planner_);
  if (second) {
    EXPECT_NE(second->frontier_id, first->frontier_id);
    EXPECT_GE((second->mean - first->mean).norm(), 1.0);
    EXPECT_LE(second->open_cells, first->open_cells);
  }
}

}  // namespace
}  // namespace parallax::planning
