// A viewpoint pair flown at the target frontier (core/mission/pair_visit.h), in the
// looked-around room: a drone that is where its trajectory says, a camera that answers.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/mission/pair_visit.h"
#include "tests/support/agent_parts.h"

namespace parallax::mission {
namespace {

using test::at;

class PairVisitTest : public test::AgentPartsTest {
 protected:
  /// The planner's first target from the room's middle, set as the workspace's.
  planning::ExplorationPlan planTarget() {
    const planning::ExplorationPlan plan =
        ws_.planner.planNext(at(0.0), ws_.flight.startState(at(0.0), test::placedAt(0.0, test::kRoomMiddle)), {}, std::nullopt, {});
    EXPECT_EQ(plan.status, planning::ExplorationPlan::Status::kOk) << plan.detail;
    ws_.setTarget(plan, false);
    return plan;
  }
  // The frame the capture waits for, taken where `est` is.
  void answerCapture(const perception::OdometryEstimate& est) {
    ASSERT_TRUE(ws_.capture.wants(est.stamp));
    perception::PairView v;
    v.frame = {est.stamp, ++frames_, nullptr};
    v.T_W_C_estimate = cameraPoseFromBody(est.position_W, est.yaw_rad, test::kRoomPitch);
    ws_.capture.offer(v);
  }
  std::uint64_t frames_ = 0;
  AgentMapping mapping_{link_, odometry_, depth_, test::roomCamera(), ws_};
  PairVisit pairs_{ws_, mapping_};
};

TEST_F(PairVisitTest, APairIsCapturedAtBothViewpointsAndSentForDepthWithItsFrontier) {
  const planning::ExplorationPlan plan = planTarget();
  const perception::OdometryEstimate first = test::placedAt(1.0, plan.entry().position, plan.entry().yaw_rad);
  pairs_.arrivedAtFirst(at(1.0));
  EXPECT_EQ(ws_.status.task, AgentTask::kCaptureFirst);
  answerCapture(first);
  pairs_.step(at(1.0), first);
  ASSERT_EQ(ws_.status.task, AgentTask::kToSecond) << ws_.record.log.back();
  EXPECT_TRUE(ws_.flight.following());
  const double end_s = toSeconds(ws_.flight.trajectory().end());
  const perception::OdometryEstimate second = test::placedAt(end_s, plan.exit().position, plan.exit().yaw_rad);
  pairs_.step(at(end_s), second);
  ASSERT_EQ(ws_.status.task, AgentTask::kCaptureSecond);
  answerCapture(second);
  pairs_.step(at(end_s), second);
  EXPECT_EQ(ws_.status.task, AgentTask::kNone);
  EXPECT_TRUE(ws_.replan.need_plan);
  EXPECT_EQ(ws_.record.pairs_completed, 1);
  ASSERT_EQ(ws_.record.flown_pairs.size(), 1u);
  EXPECT_EQ(ws_.record.flown_pairs[0]->kind, perception::PairKind::kViewpointPair);
  EXPECT_EQ(ws_.record.flown_pairs[0]->frontier_id, plan.frontier_id);
  ASSERT_EQ(depth_.requests.size(), 1u);
  EXPECT_NE(depth_.requests[0].reference.frame.sequence, depth_.requests[0].other.frame.sequence) << "two views";
}

TEST_F(PairVisitTest, ASingleViewIsCapturedOnceAndCounted) {
  planning::ExplorationPlan plan = planTarget();
  plan.pair.single = true;
  plan.pair.second = plan.pair.first;
  ws_.setTarget(plan, false);
  const perception::OdometryEstimate here = test::placedAt(1.0, plan.entry().position, plan.entry().yaw_rad);
  pairs_.arrivedAtFirst(at(1.0));
  answerCapture(here);
  pairs_.step(at(1.0), here);
  EXPECT_EQ(ws_.status.task, AgentTask::kNone);
  EXPECT_EQ(ws_.record.pairs_completed, 1);
  ASSERT_EQ(ws_.record.flown_pairs.size(), 1u);
  EXPECT_EQ(ws_.record.flown_pairs[0]->kind, perception::PairKind::kSingleView);
}

TEST_F(PairVisitTest, AHopNoPlannerFindsRemovesThatPairAndCountsAFailure) {
  planning::ExplorationPlan plan = planTarget();
  // The second viewpoint outside the room's walls: no way there.
  (plan.reversed ? plan.pair.first : plan.pair.second).position = Vec3(-0.4, -0.4, 1.2);
  ws_.setTarget(plan, false);
  const perception::OdometryEstimate first = test::placedAt(1.0, plan.entry().position, plan.entry().yaw_rad);
  pairs_.arrivedAtFirst(at(1.0));
  answerCapture(first);
  pairs_.step(at(1.0), first);
  EXPECT_EQ(ws_.status.task, AgentTask::kNone);
  EXPECT_EQ(ws_.record.plan_failures, 1);
  EXPECT_TRUE(ws_.frontier_counts.hasFailed(plan.frontier_id));
  EXPECT_EQ(ws_.replan.next_plan, at(1.0) + fromSeconds(ws_.params.retry_delay_s)) << "retried after a delay";
  EXPECT_NE(ws_.record.log.back().find("no way to the second viewpoint"), std::string::npos) << ws_.record.log.back();
  EXPECT_TRUE(depth_.requests.empty());
}

}  // namespace
}  // namespace parallax::mission
