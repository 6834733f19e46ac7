// The flights that get a drone out of a place it cannot plan on from
// (core/mission/recovery_flights.h), in the looked-around room.
#include <gtest/gtest.h>

#include "core/mission/recovery_flights.h"
#include "tests/support/agent_parts.h"

namespace parallax::mission {
namespace {

using test::at;

class RecoveryFlightsTest : public test::AgentPartsTest {
 protected:
  bool wait(double t, bool scan_started = false) {
    return recoveries_.waitForNewDepth(at(t), test::placedAt(t, test::kRoomMiddle), "2 unreachable", [&] {
      ++scans_asked_;
      return scan_started;
    });
  }
  int scans_asked_ = 0;
  RecoveryFlights recoveries_{ws_};
};

TEST_F(RecoveryFlightsTest, AStrandedDroneTriesAScanFirstThenHoversUntilMaxStrandedThenGivesUp) {
  EXPECT_TRUE(wait(1.0, true)) << "a scan started: no wait yet";
  EXPECT_EQ(scans_asked_, 1);
  EXPECT_TRUE(wait(2.0));
  EXPECT_EQ(scans_asked_, 2) << "no scan flown here: the wait begins";
  EXPECT_TRUE(ws_.flight.holding());
  EXPECT_TRUE(ws_.replan.need_plan);
  EXPECT_EQ(ws_.replan.next_plan, at(2.0) + fromSeconds(ws_.params.wait_for_work_s));
  EXPECT_NE(ws_.record.log.back().find("waiting for new depth"), std::string::npos);
  EXPECT_TRUE(wait(2.0 + ws_.params.max_stranded_s - 1.0));
  EXPECT_EQ(scans_asked_, 2) << "one scan before the wait";
  EXPECT_FALSE(wait(2.0 + ws_.params.max_stranded_s)) << "waited max_stranded_s: give up";
}

TEST_F(RecoveryFlightsTest, NewDepthEndsTheWaitAndGivesEveryFrontierItsAttemptsBack) {
  ASSERT_TRUE(wait(1.0));
  ws_.frontier_counts.countFailure(5);
  map_.integrateTraversed(test::kRoomMiddle, test::kRoomMiddle, 0.3);
  DepthImage wall(test::roomCamera().width, test::roomCamera().height, 1, 2.0f);
  map_.integrateDepth(wall, cameraPoseFromBody(test::kRoomMiddle, 0.0, test::kRoomPitch), test::roomCamera());
  ws_.replan.need_plan = false;
  EXPECT_TRUE(wait(2.0));
  EXPECT_FALSE(ws_.frontier_counts.hasFailed(5));
  EXPECT_TRUE(ws_.replan.need_plan);
  EXPECT_EQ(ws_.replan.next_plan, at(2.0)) << "plan again at once";
}

TEST_F(RecoveryFlightsTest, AStartTooCloseToTheMapBacksAwayAFewTimesInARow) {
  const Vec3 by_the_wall(0.12, 2.0, 1.2);
  ASSERT_TRUE(ws_.planner.startBlocked(by_the_wall)) << "the test needs a blocked start";
  EXPECT_FALSE(recoveries_.escapeBlockedStart(at(0.0), test::placedAt(0.0, test::kRoomMiddle))) << "the middle is open";
  int escapes = 0;
  for (int i = 0; i < ws_.params.max_escapes_in_a_row + 2; ++i) {
    escapes += recoveries_.escapeBlockedStart(at(i), test::placedAt(i, by_the_wall));
  }
  EXPECT_EQ(escapes, ws_.params.max_escapes_in_a_row);
  EXPECT_EQ(ws_.record.escapes, escapes);
  EXPECT_TRUE(ws_.flight.following());
  const Vec3 to = ws_.flight.trajectory().at(ws_.flight.trajectory().end()).position;
  EXPECT_FALSE(ws_.planner.startBlocked(to)) << "out to where a plan can start";
  recoveries_.planFound();
  EXPECT_TRUE(recoveries_.escapeBlockedStart(at(10.0), test::placedAt(10.0, by_the_wall))) << "a plan found: escapes start over";
}

TEST_F(RecoveryFlightsTest, AnEscapeEndsAtItsTrajectorysEndAndThePlanIsDueAtOnce) {
  const Vec3 by_the_wall(0.12, 2.0, 1.2);
  ASSERT_TRUE(recoveries_.escapeBlockedStart(at(0.0), test::placedAt(0.0, by_the_wall)));
  ws_.status.task = AgentTask::kEscape;
  ws_.replan.need_plan = false;
  recoveries_.step(at(0.01), test::placedAt(0.01, by_the_wall));
  EXPECT_EQ(ws_.status.task, AgentTask::kEscape);
  const double end_s = toSeconds(ws_.flight.trajectory().end());
  recoveries_.step(at(end_s), onTrajectory(end_s));
  EXPECT_EQ(ws_.status.task, AgentTask::kNone);
  EXPECT_TRUE(ws_.replan.need_plan);
  EXPECT_EQ(ws_.replan.next_plan, at(end_s));
}

}  // namespace
}  // namespace parallax::mission
