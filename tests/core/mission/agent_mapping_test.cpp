// What a drone's depth does to its map (core/mission/agent_mapping.h): answers written and
// counted, failures counted by kind, the map rebuilt and the flight moved after a loop closure.
#include <gtest/gtest.h>

#include "core/mission/agent_mapping.h"
#include "tests/support/agent_parts.h"

namespace parallax::mission {
namespace {

using test::at;

class AgentMappingTest : public test::AgentPartsTest {
 protected:
  perception::PairView view(std::uint64_t sequence, const Vec3& p) {
    perception::PairView v;
    v.frame = {at(0.0), sequence, nullptr};
    v.T_W_C_estimate = cameraPoseFromBody(p, 0.0, test::kRoomPitch);
    return v;
  }
  AgentMapping mapping_{link_, odometry_, depth_, test::roomCamera(), ws_};
};

TEST_F(AgentMappingTest, AViewpointPairCarriesItsFrontierAndItsDepthComesIntoTheMap) {
  ws_.target.plan.frontier_id = 4;
  ws_.frontier_counts.countFailure(9);
  const std::uint64_t before = map_.depthIntegrations();
  mapping_.send(at(1.0), view(1, test::kRoomMiddle), view(2, test::kRoomMiddle + Vec3(0, 0, 0.3)), perception::PairKind::kViewpointPair);
  mapping_.send(at(1.0), view(3, test::kRoomMiddle), view(4, test::kRoomMiddle + Vec3(0, 0, 0.3)), perception::PairKind::kPeriodic);
  ASSERT_EQ(ws_.record.flown_pairs.size(), 2u);
  EXPECT_EQ(ws_.record.flown_pairs[0]->frontier_id, 4);
  EXPECT_EQ(ws_.record.flown_pairs[1]->frontier_id, -1) << "a periodic pair is no frontier's";
  mapping_.integrate(at(1.1));
  EXPECT_EQ(ws_.record.depth_images, 2);
  EXPECT_EQ(map_.depthIntegrations(), before + 2);
  EXPECT_EQ(ws_.record.integration.size(), 2u);
  EXPECT_TRUE(ws_.replan.map_changed);
  EXPECT_FALSE(ws_.frontier_counts.hasFailed(9)) << "new depth may open the way: failures forgiven";
}

TEST_F(AgentMappingTest, AFailedAnswerIsCountedByKindAndChangesNothing) {
  depth_.fail = true;
  mapping_.send(at(1.0), view(1, test::kRoomMiddle), view(2, test::kRoomMiddle + Vec3(0, 0, 0.3)), perception::PairKind::kLookAround);
  mapping_.integrate(at(1.1));
  EXPECT_EQ(ws_.record.depth_images, 0);
  EXPECT_EQ(ws_.record.depth_failures[perception::DepthStatus::kNoDepth], 1);
  EXPECT_FALSE(ws_.replan.map_changed);
  EXPECT_NE(ws_.record.log.back().find("failed (no_depth): no texture"), std::string::npos) << ws_.record.log.back();
}

TEST_F(AgentMappingTest, ALoopClosureRebuildsTheMapAndMovesTheFlightWithTheEstimate) {
  mapping_.send(at(1.0), view(1, test::kRoomMiddle), view(2, test::kRoomMiddle + Vec3(0, 0, 0.3)), perception::PairKind::kTakeOff);
  mapping_.integrate(at(1.1));
  EXPECT_FALSE(mapping_.followLoopClosures(at(1.2))) << "no closure yet";
  const planning::CheckedTrajectory t = ws_.planner.planTo(
      at(1.2), ws_.flight.startState(at(1.2), test::placedAt(1.2, test::kRoomMiddle)), {test::kRoomMiddle + Vec3(1.0, 0, 0), 0.0}, {});
  ASSERT_TRUE(t.ok()) << t.detail;
  ws_.flight.follow(t.plan.trajectory);
  const Vec3 end_before = ws_.flight.trajectory().at(ws_.flight.trajectory().end()).position;
  odometry_.loops.push_back({at(0.0), at(1.0), Vec3(0.2, 0.0, 0.0), 20});
  EXPECT_TRUE(mapping_.followLoopClosures(at(1.3)));
  EXPECT_EQ(ws_.record.loop_closures, 1);
  EXPECT_EQ(ws_.record.map_rebuilds, 1);
  EXPECT_TRUE(ws_.replan.target_changed);
  const Vec3 end_after = ws_.flight.trajectory().at(ws_.flight.trajectory().end()).position;
  EXPECT_TRUE((end_after - end_before).isApprox(Vec3(0.2, 0, 0), 1e-9)) << "the trajectory moved with the estimate";
  EXPECT_FALSE(mapping_.followLoopClosures(at(1.4))) << "each closure is followed once";
}

}  // namespace
}  // namespace parallax::mission
