// Which frontiers a drone's next plan skips (core/planning/frontier_bookkeeping.h): too many
// failed plans until new depth, too many pairs by id or by place; and what is left at the end.
#include <gtest/gtest.h>

#include <memory>

#include "core/planning/frontier_bookkeeping.h"
#include "tests/support/room_planner_suite.h"

namespace parallax::planning {
namespace {

class FrontierBookkeepingTest : public test::OneTurnRoomSuite {
 protected:

  static const exploration::Frontier& someFrontier() {
    const auto active = room_->frontiers().active();
    EXPECT_FALSE(active.empty());
    return *active.front();
  }
  FrontierLimits limits_{.max_failures_per_frontier = 3, .max_pairs_per_frontier = 2};
};

TEST_F(FrontierBookkeepingTest, AFrontierFailedTooOftenIsSkippedUntilNewDepth) {
  FrontierBookkeeping counts(limits_);
  counts.countFailure(42);
  counts.countFailure(42);
  counts.countFailure(-1);  // no frontier: nothing counted
  EXPECT_FALSE(counts.excluded(room_->frontiers()).contains(42));
  EXPECT_EQ(counts.failed(), (std::set<int>{42}));
  counts.countFailure(42);
  EXPECT_TRUE(counts.excluded(room_->frontiers()).contains(42));
  counts.forgiveFailures();
  EXPECT_FALSE(counts.excluded(room_->frontiers()).contains(42));
  EXPECT_FALSE(counts.hasFailed(42));
  counts.giveUp(7);  // the same problem again: skipped at once
  EXPECT_TRUE(counts.excluded(room_->frontiers()).contains(7));
}

TEST_F(FrontierBookkeepingTest, PairsAtOneFrontierIdUseItUp) {
  FrontierBookkeeping counts(limits_);
  EXPECT_FALSE(counts.countVisit(5, std::nullopt).frontier_done);
  const FrontierBookkeeping::Visit second = counts.countVisit(5, std::nullopt);
  EXPECT_TRUE(second.frontier_done);
  EXPECT_FALSE(second.place_done);
  EXPECT_FALSE(counts.countVisit(5, std::nullopt).frontier_done) << "said once, when the limit is reached";
  EXPECT_EQ(counts.flownOut(), (std::set<int>{5}));
  EXPECT_TRUE(counts.excluded(room_->frontiers()).contains(5));
  counts.forgiveFailures();  // new depth does not give visits back
  EXPECT_TRUE(counts.excluded(room_->frontiers()).contains(5));
}

TEST_F(FrontierBookkeepingTest, PairsAtOnePlaceUseUpTheFrontierThereWhateverItsIds) {
  const exploration::Frontier& f = someFrontier();
  FrontierBookkeeping counts(limits_);
  const exploration::FrontierPlace place{f.mean, f.normal};
  // The other side of a wall is another place.
  counts.countVisit(1000, exploration::FrontierPlace{f.mean, -f.normal});
  counts.countVisit(1001, exploration::FrontierPlace{f.mean, -f.normal});
  EXPECT_FALSE(counts.excluded(room_->frontiers()).contains(f.id));
  EXPECT_FALSE(counts.countVisit(2000, place).place_done);
  EXPECT_TRUE(counts.countVisit(2001, place).place_done);
  EXPECT_TRUE(counts.excluded(room_->frontiers()).contains(f.id)) << "ids 2000 and 2001 were flown where frontier " << f.id << " is";
}

TEST_F(FrontierBookkeepingTest, WhatIsLeftSaysWhy) {
  const auto active = room_->frontiers().active();
  ASSERT_GE(active.size(), 2u);
  const exploration::Frontier& unreachable = *active[0];
  const exploration::Frontier& flown = *active[1];
  FrontierBookkeeping counts(limits_);
  for (int k = 0; k < limits_.max_failures_per_frontier; ++k) counts.countFailure(unreachable.id);
  for (int k = 0; k < limits_.max_pairs_per_frontier; ++k) counts.countVisit(flown.id, std::nullopt);
  const double clearance = 0.4;
  const FrontiersLeft left = counts.left(*room_, nullptr, clearance);
  EXPECT_EQ(left.unreachable, 1);
  EXPECT_EQ(left.unreachable_cells, static_cast<int>(unreachable.cells.size()));
  EXPECT_EQ(left.given_up, 1);
  EXPECT_EQ(left.given_up_cells, static_cast<int>(flown.cells.size()));
  EXPECT_EQ(left.dormant, static_cast<int>(room_->frontiers().dormant().size()));
  EXPECT_LE(left.dormant_open_cells, left.dormant_cells);
  EXPECT_LE(left.largest_dormant_open_cells, left.dormant_open_cells);
  // Nothing counted: nothing active is left, only the dormant frontiers.
  const FrontiersLeft fresh = FrontierBookkeeping(limits_).left(*room_, nullptr, clearance);
  EXPECT_EQ(fresh.unreachable + fresh.given_up, 0);
  EXPECT_EQ(fresh.dormant, left.dormant);
}

}  // namespace
}  // namespace parallax::planning
