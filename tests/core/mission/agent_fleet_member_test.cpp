// A drone's mission as fleet coordination sees and steers it (core/mission/agent_fleet_member.h).
#include <gtest/gtest.h>

#include "core/mission/agent_fleet_member.h"
#include "tests/support/agent_parts.h"

namespace parallax::mission {
namespace {

using test::at;

class AgentFleetMemberTest : public test::AgentPartsTest {
 protected:
  LinkIntake intake_{link_, odometry_, ws_};
  AgentMapping mapping_{link_, odometry_, depth_, test::roomCamera(), ws_};
  AgentFleetMember member_{link_, odometry_, intake_, mapping_, ws_};
};

TEST_F(AgentFleetMemberTest, ATargetAnotherDroneTookIsGivenUpOnlyOnTheWayToIt) {
  ws_.target.plan.frontier_id = 7;
  ws_.status.task = AgentTask::kCaptureFirst;
  member_.setTaken({7});
  EXPECT_FALSE(ws_.replan.target_changed) << "at the viewpoint the pair is flown";
  ws_.status.task = AgentTask::kToFirst;
  member_.setTaken({3});
  EXPECT_FALSE(ws_.replan.target_changed);
  member_.setTaken({3, 7});
  EXPECT_TRUE(ws_.replan.target_changed);
  EXPECT_EQ(ws_.scope.taken, (std::set<int>{3, 7}));
  EXPECT_EQ(member_.targetFrontier(), 7);
  ws_.status.task = AgentTask::kNone;
  EXPECT_EQ(member_.targetFrontier(), -1) << "between tasks no frontier is visited";
}

TEST_F(AgentFleetMemberTest, ANeighboursNewPathReplacesItsOldOne) {
  trajectory::PredictedPath a, b, a_again;
  a.uav = 1;
  b.uav = 2;
  a_again.uav = 1;
  a_again.rest_position = Vec3(1, 2, 3);
  member_.setNeighbours({a, b});
  member_.updateNeighbour(a_again);
  ASSERT_EQ(ws_.neighbours.size(), 2u);
  EXPECT_TRUE(ws_.neighbours[0].rest_position.isApprox(Vec3(1, 2, 3)));
  trajectory::PredictedPath c;
  c.uav = 3;
  member_.updateNeighbour(c);
  EXPECT_EQ(ws_.neighbours.size(), 3u) << "a drone not seen before is added";
}

TEST_F(AgentFleetMemberTest, CoordinationSeesFourPhases) {
  const std::pair<AgentPhase, fleet::MemberPhase> phases[] = {
      {AgentPhase::kWaitLink, fleet::MemberPhase::kOnGround},   {AgentPhase::kTakingOff, fleet::MemberPhase::kTakingOff},
      {AgentPhase::kExploring, fleet::MemberPhase::kExploring}, {AgentPhase::kReturning, fleet::MemberPhase::kLeaving},
      {AgentPhase::kLanding, fleet::MemberPhase::kLeaving},     {AgentPhase::kDone, fleet::MemberPhase::kLeaving}};
  for (const auto& [agent, member] : phases) {
    ws_.status.phase = agent;
    EXPECT_EQ(member_.memberPhase(), member) << phaseName(agent);
  }
}

TEST_F(AgentFleetMemberTest, TheOthersSeeItsTrajectoryWhileItFliesAndItsRestPointWhenPaused) {
  odometry_.estimate = test::placedAt(0.0, test::kRoomMiddle);
  std::vector<trajectory::PredictedPath> announced;
  member_.setPathListener([&](const trajectory::PredictedPath& p) { announced.push_back(p); });
  const planning::CheckedTrajectory t =
      ws_.planner.planTo(at(0.0), ws_.flight.startState(at(0.0), *odometry_.estimate), {test::kRoomMiddle + Vec3(1.0, 0, 0), 0.0}, {});
  ASSERT_TRUE(t.ok()) << t.detail;
  ws_.flight.follow(t.plan.trajectory);
  ASSERT_EQ(announced.size(), 1u) << "a new trajectory is announced at once";
  EXPECT_FALSE(announced.front().trajectory.empty());
  EXPECT_FALSE(member_.predictedPath().trajectory.empty());
  ws_.status.paused = true;
  EXPECT_TRUE(member_.predictedPath().trajectory.empty());
  ASSERT_TRUE(member_.position());
  EXPECT_TRUE(member_.predictedPath().rest_position.isApprox(test::kRoomMiddle));
  EXPECT_FALSE(member_.lastTelemetry()) << "no reading yet";
}

}  // namespace
}  // namespace parallax::mission
