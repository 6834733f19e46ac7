// One drone's mission (core/mission/exploration_agent.h) in the simulated room, on the oracle's
// depth and poses, driven by the lockstep executor as a mission drives it: the coordinator's
// own contract — take-off pair, pairs, the operator's pause and return, landing at home.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "core/mission/exploration_agent.h"
#include "core/mission/lockstep_executor.h"
#include "drivers/sim/oracle_perception.h"
#include "drivers/sim/sim_world.h"
#include "tests/support/test_scenes.h"

namespace parallax::mission {
namespace {

sim::SimParams landed() {
  sim::SimParams p;
  p.sensors.stream_images = false;  // the oracle needs no images
  return p;
}

class ExplorationAgentTest : public ::testing::Test {
 protected:
  ExplorationAgentTest() {
    executor_.add(world_, fromSeconds(0.005));
    executor_.add(agent_, fromSeconds(0.05));
  }
  bool runUntil(const std::function<bool()>& done, double limit_s) {
    return executor_.runUntil(done, executor_.now() + fromSeconds(limit_s));
  }
  double speed() const { return world_.droneState(0).velocity_W.norm(); }

  SimClock clock_;
  sim::SimWorld world_{test::roomScene(), landed(), 1};
  sim::SimLink link_{world_, 0};
  sim::OracleOdometry odometry_{world_, 0, sim::OracleOdometryParams{}};
  sim::OracleDepthEstimator depth_{world_, sim::OracleDepthParams{}};
  exploration::ExplorationMap map_{Vec3(-0.5, -0.5, -0.3), Vec3(6.5, 4.5, 2.8), world_.cameraIntrinsics(),
                                   world_.gimbalPitchDownRad(), {}};
  ExplorationAgent agent_{link_, odometry_, depth_, map_, world_.cameraIntrinsics(), AgentParams{}};
  LockstepExecutor executor_{clock_, fromSeconds(0.005)};
};

TEST_F(ExplorationAgentTest, TakesOffWithItsTakeOffPairAndExploresByPairs) {
  EXPECT_EQ(agent_.fleetMember().memberPhase(), fleet::MemberPhase::kOnGround);
  ASSERT_TRUE(runUntil([&] { return agent_.status().phase == AgentPhase::kExploring; }, 20.0));
  EXPECT_EQ(agent_.fleetMember().memberPhase(), fleet::MemberPhase::kExploring);
  const AgentRecord& r = agent_.record();
  ASSERT_FALSE(r.flown_pairs.empty());
  EXPECT_EQ(r.flown_pairs.front()->kind, perception::PairKind::kTakeOff);
  EXPECT_EQ(r.flown_pairs.front()->frontier_id, -1);
  ASSERT_TRUE(runUntil([&] { return agent_.record().pairs_completed >= 2; }, 120.0)) << describeStatus(agent_.status());
  const auto viewpoint = std::find_if(r.flown_pairs.begin(), r.flown_pairs.end(),
                                      [](const auto& p) { return p->kind == perception::PairKind::kViewpointPair; });
  ASSERT_NE(viewpoint, r.flown_pairs.end());
  EXPECT_GE((*viewpoint)->frontier_id, 0) << "a planned pair knows its frontier";
  EXPECT_GT(r.depth_images, 2);
  EXPECT_GT(r.explored_m3, 10.0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_FALSE(r.commanded.empty());
}

TEST_F(ExplorationAgentTest, APausedDroneHoversAndPlansAgainWhenResumed) {
  ASSERT_TRUE(runUntil([&] { return agent_.status().phase == AgentPhase::kExploring && agent_.record().look_arounds > 0; }, 30.0));
  agent_.setPaused(executor_.now(), true);
  EXPECT_TRUE(agent_.status().paused);
  runUntil([] { return false; }, 4.0);
  EXPECT_LT(speed(), 0.1) << "hovering";
  EXPECT_NE(describeStatus(agent_.status()).find("paused"), std::string_view::npos);
  EXPECT_TRUE(agent_.fleetMember().predictedPath().trajectory.empty()) << "the others see it at rest";
  const int planned = static_cast<int>(agent_.record().planning.size());
  agent_.setPaused(executor_.now(), false);
  EXPECT_FALSE(agent_.status().paused);
  ASSERT_TRUE(runUntil([&] { return static_cast<int>(agent_.record().planning.size()) > planned; }, 30.0));
}

TEST_F(ExplorationAgentTest, SentHomeItLandsAtItsTakeOffSpotAndSaysWhy) {
  ASSERT_TRUE(runUntil([&] { return agent_.record().pairs_completed >= 1; }, 120.0));
  const Vec3 start = world_.groundTruth(0).front().T_W_B.translation();
  agent_.returnHome(executor_.now());
  EXPECT_EQ(agent_.status().phase, AgentPhase::kReturning);
  EXPECT_EQ(agent_.fleetMember().memberPhase(), fleet::MemberPhase::kLeaving);
  ASSERT_TRUE(runUntil([&] { return agent_.status().done(); }, 120.0)) << describeStatus(agent_.status());
  const AgentRecord& r = agent_.record();
  EXPECT_TRUE(r.returned_home);
  EXPECT_TRUE(r.landed);
  EXPECT_EQ(r.end_reason, EndReason::kOperatorReturn);
  EXPECT_LT((world_.droneState(0).position_W - start).head<2>().norm(), 0.7);
  EXPECT_EQ(r.collisions, 0);
}

}  // namespace
}  // namespace parallax::mission
