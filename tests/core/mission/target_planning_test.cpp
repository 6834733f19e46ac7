// One planning step of a drone's mission and what it does with the answer
// (core/mission/target_planning.h), in the looked-around room.
#include <gtest/gtest.h>

#include "core/mission/target_planning.h"
#include "tests/support/agent_parts.h"

namespace parallax::mission {
namespace {

using test::at;

class TargetPlanningTest : public test::AgentPartsTest {
 protected:
  TargetPlanningTest() {
    ws_.home = {at(0.0), Vec3(test::kRoomMiddle.x(), test::kRoomMiddle.y(), 0.0), 0.0, 1.2};
    ws_.status.phase = AgentPhase::kExploring;
  }
  int scans_ = 0;
  RecoveryFlights recoveries_{ws_};
  ReturnFlight returning_{link_, ws_, recoveries_};
  TargetPlanning targets_{ws_, recoveries_, returning_, [this](TimePoint, const perception::OdometryEstimate&, std::string_view) {
                            ++scans_;
                            return false;
                          }};
};

TEST_F(TargetPlanningTest, ATargetFoundSendsTheDroneToItsPairsFirstViewpoint) {
  ws_.replan.planAt(at(1.0));
  ws_.replan.map_changed = true;
  targets_.planNext(at(1.0), test::placedAt(1.0, test::kRoomMiddle));
  ASSERT_EQ(ws_.record.planning.size(), 1u);
  EXPECT_EQ(ws_.record.planning[0].outcome, planning::PlanningOutcome::kOk);
  EXPECT_EQ(ws_.status.task, AgentTask::kToFirst);
  EXPECT_GE(ws_.target.plan.frontier_id, 0);
  EXPECT_EQ(ws_.record.planning[0].frontier_id, ws_.target.plan.frontier_id);
  ASSERT_TRUE(ws_.target.place) << "the frontier's place as planned";
  EXPECT_TRUE(ws_.flight.onTrajectory());
  const Vec3 end = ws_.flight.trajectory().at(ws_.flight.trajectory().end()).position;
  EXPECT_TRUE(end.isApprox(ws_.target.plan.entry().position, 1e-6));
  EXPECT_FALSE(ws_.replan.need_plan);
  EXPECT_FALSE(ws_.replan.map_changed) << "the triggers are reset by a plan";
  EXPECT_EQ(ws_.replan.plan_time, at(1.0));
}

TEST_F(TargetPlanningTest, WithEveryFrontierGivenUpTheLatticeHasItsSayThenExplorationEndsAndTheDroneFliesHome) {
  ws_.params.max_open_dormant_cells = 0;  // no dormant look
  ws_.params.max_stranded_s = 0.0;        // no wait for new depth
  double t = 5.0;
  int lattice_targets = 0;
  for (int step = 0; step < 10 && !ws_.record.exploration_finished; ++step, t += 1.0) {
    for (const exploration::Frontier* f : map_.frontiers().active()) ws_.frontier_counts.giveUp(f->id);
    ws_.status.task = AgentTask::kNone;
    targets_.planNext(at(t), test::placedAt(t, test::kRoomMiddle));
    lattice_targets += ws_.status.task == AgentTask::kToFirst;
  }
  ASSERT_TRUE(ws_.record.exploration_finished) << ws_.record.log.back();
  // The room's dormant frontiers get lattice pairs before the end: the first step finds one.
  EXPECT_GE(lattice_targets, 1);
  bool lattice_noted = false;
  for (const std::string& line : ws_.record.log) lattice_noted |= line.find("got lattice pairs") != std::string::npos;
  EXPECT_TRUE(lattice_noted);
  EXPECT_DOUBLE_EQ(ws_.record.exploration_time_s, t - 1.0) << "from the take-off at 0 s";
  EXPECT_NE(ws_.record.end_reason, EndReason::kNone) << "the end is judged";
  EXPECT_EQ(ws_.status.phase, AgentPhase::kReturning);
  EXPECT_TRUE(ws_.flight.following()) << "on the way home";
}

}  // namespace
}  // namespace parallax::mission
