// The judgement when a drone's exploration ends (core/mission/exploration_end.h): explored
// only when no frontier is left that reachable space may hide behind, and where it may.
#include <gtest/gtest.h>

#include <memory>

#include "core/mission/exploration_end.h"
#include "tests/support/room_planner_suite.h"

namespace parallax::mission {
namespace {

class ExplorationEndTest : public test::OneTurnRoomSuite {
 protected:
  const exploration::FrontierStructure& frontiers() const { return room_->frontiers(); }
  EndCriteria criteria_;
};

TEST_F(ExplorationEndTest, NothingLeftButDormantFrontiersIsExplored) {
  planning::FrontiersLeft left;
  left.dormant = 4;
  left.largest_dormant_open_cells = criteria_.max_open_dormant_cells;  // not more than the limit
  const ExplorationEnd end = judgeExplorationEnd(left, frontiers(), {}, criteria_);
  EXPECT_EQ(end.reason, EndReason::kExplored);
  EXPECT_EQ(end.detail, "no frontier left (4 dormant: no pair can reconstruct them)");
}

TEST_F(ExplorationEndTest, ALargeDormantFrontierInTheOpenLeavesTheMissionIncomplete) {
  planning::FrontiersLeft left;
  left.dormant = left.dormant_open = 1;
  left.dormant_open_cells = left.largest_dormant_open_cells = criteria_.max_open_dormant_cells + 1;
  const ExplorationEnd end = judgeExplorationEnd(left, frontiers(), {}, criteria_);
  EXPECT_EQ(end.reason, EndReason::kFrontiersLeft);
  EXPECT_NE(end.detail.find("seen through a gap"), std::string::npos) << end.detail;
  criteria_.max_open_dormant_cells = 0;  // off
  EXPECT_EQ(judgeExplorationEnd(left, frontiers(), {}, criteria_).reason, EndReason::kExplored);
}

TEST_F(ExplorationEndTest, TheFrontiersLeftAreNamedWithWhereTheyAre) {
  const auto active = frontiers().active();
  ASSERT_GE(active.size(), 2u);
  std::set<int> excluded;  // all but the last: the one a plan could still try is not named
  for (std::size_t k = 0; k + 1 < active.size(); ++k) excluded.insert(active[k]->id);
  planning::FrontiersLeft left;
  left.unreachable = static_cast<int>(excluded.size());
  const ExplorationEnd end = judgeExplorationEnd(left, frontiers(), excluded, criteria_);
  EXPECT_EQ(end.reason, EndReason::kFrontiersLeft);
  EXPECT_NE(end.detail.find("frontier " + std::to_string(active.front()->id) + " at ("), std::string::npos) << end.detail;
  EXPECT_EQ(end.detail.find("frontier " + std::to_string(active.back()->id) + " at ("), std::string::npos) << end.detail;
  std::size_t named = 0;
  for (std::size_t at = end.detail.find("; frontier "); at != std::string::npos; at = end.detail.find("; frontier ", at + 1)) ++named;
  EXPECT_EQ(named, std::min<std::size_t>(5, excluded.size()));
  EXPECT_NE(end.detail.find("and the pose-error margin"), std::string::npos);
  criteria_.pose_margin = false;
  EXPECT_EQ(judgeExplorationEnd(left, frontiers(), excluded, criteria_).detail.find("pose-error margin"), std::string::npos);
}

TEST(EndReasonTest, ACrashOrADroneLeftHoveringOutweighsHowExplorationEnded) {
  EXPECT_TRUE(overridesEnd(EndReason::kCrashed));
  EXPECT_TRUE(overridesEnd(EndReason::kNoWayHome));
  EXPECT_TRUE(overridesEnd(EndReason::kTrackingLost));
  EXPECT_FALSE(overridesEnd(EndReason::kExplored));
  EXPECT_FALSE(overridesEnd(EndReason::kOperatorReturn));
  EXPECT_EQ(enumName<EndReason>(EndReason::kNoWayHome, kEndReasonNames), "no_way_home");
}

}  // namespace
}  // namespace parallax::mission
