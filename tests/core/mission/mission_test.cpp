// A mission built from injected parts (core/mission/mission.h): the simulator's links and
// oracles for two drones in the room, as the relay's links and the real estimators would be
// handed in. What the Mission itself owns: the fleet coordination it builds, the order it
// schedules in, the operator's commands, and the operator's view on estimated poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "core/common/errors.h"
#include "core/mission/fleet_log_line.h"
#include "core/mission/lockstep_executor.h"
#include "core/mission/mission.h"
#include "core/mission/threaded_executor.h"
#include "tests/support/room_fleet.h"

namespace parallax::mission {
namespace {

using test::kPhysicsStep;
using test::TwoDronesInTheRoom;

class MissionTest : public ::testing::Test {
 protected:
  MissionTest() {
    executor_.add(sim_.world, kPhysicsStep);
    mission_.schedule(executor_);
  }
  static MissionSetup setup() {
    MissionSetup s;
    s.max_time_s = 30.0;  // the time-limit test runs to it; the others' limits are their own
    return s;
  }
  bool runUntil(const std::function<bool()>& done, double limit_s) {
    return executor_.runUntil(done, executor_.now() + fromSeconds(limit_s));
  }
  bool bothExploring() const {
    return mission_.agent(0).status().phase == AgentPhase::kExploring && mission_.agent(1).status().phase == AgentPhase::kExploring;
  }

  TwoDronesInTheRoom sim_;
  Mission mission_{sim_.clock, sim_.map, sim_.world.cameraIntrinsics(), sim_.drones(), setup()};
  LockstepExecutor executor_{sim_.clock, kPhysicsStep};
};

TEST(MissionPartsTest, AMissionWithoutItsPartsIsRefused) {
  TwoDronesInTheRoom sim;
  const auto camera = sim.world.cameraIntrinsics();
  EXPECT_THROW(Mission(sim.clock, sim.map, camera, {}, MissionSetup{}), InputError);
  std::vector<MissionDrone> no_depth = sim.drones();
  no_depth[1].depth = nullptr;
  EXPECT_THROW(Mission(sim.clock, sim.map, camera, no_depth, MissionSetup{}), InputError);
  MissionSetup racer;
  racer.fleet = FleetScheme::kRacer;
  EXPECT_THROW(Mission(sim.clock, sim.map, camera, sim.drones(false), racer), InputError) << "RACER: each drone keeps its own map";
  const Mission distributed(sim.clock, sim.map, camera, sim.drones(true), racer);
  EXPECT_NE(distributed.racer(), nullptr);
  EXPECT_EQ(distributed.baseNode(), nullptr);
}

TEST(MissionPartsTest, OneDroneHasNoFleetCoordination) {
  TwoDronesInTheRoom sim;
  std::vector<MissionDrone> one = sim.drones();
  one.resize(1);
  const Mission mission(sim.clock, sim.map, sim.world.cameraIntrinsics(), one, MissionSetup{});
  EXPECT_EQ(mission.uavs(), 1);
  EXPECT_EQ(mission.baseNode(), nullptr);
  EXPECT_EQ(mission.racer(), nullptr);
}

TEST(MissionPartsTest, SchedulesTheCoordinationBeforeTheAgentsOnOneThread) {
  TwoDronesInTheRoom sim;
  Mission mission(sim.clock, sim.map, sim.world.cameraIntrinsics(), sim.drones(), MissionSetup{});
  ThreadedExecutor threaded(sim.clock);
  mission.schedule(threaded);
  const std::vector<ComponentTiming> timings = threaded.timings();
  ASSERT_EQ(timings.size(), 3u);
  EXPECT_EQ(timings[0].name, "base-node");
  EXPECT_EQ(timings[1].name, "explorer");
  EXPECT_EQ(timings[2].name, "explorer");
}

TEST_F(MissionTest, TheBaseNodeSharesTheWorkAndTheSnapshotShowsTheEstimates) {
  ASSERT_NE(mission_.baseNode(), nullptr);
  ASSERT_TRUE(runUntil([&] { return bothExploring() && mission_.pairsCompleted() >= 3; }, 120.0));
  const auto s = mission_.snapshot();
  ASSERT_EQ(s->drones.size(), 2u);
  EXPECT_LT(s->explored_fraction, 0.0) << "a mission does not know the reachable space";
  EXPECT_GT(s->known_volume_m3, 1.0);
  EXPECT_FALSE(s->occupiedVoxels().empty());
  for (const DroneSnapshot& d : s->drones) {
    const Vec3 truth = sim_.world.droneState(d.id).position_W;
    EXPECT_LT((d.T_W_B.translation() - truth).norm(), 0.1) << "drone " << d.id << ": the oracle's estimate";
    EXPECT_FALSE(d.track.empty());
    EXPECT_EQ(d.phase, AgentPhase::kExploring);
  }
  EXPECT_GE(s->flown_pairs.size(), 3u);
  EXPECT_TRUE(std::is_sorted(s->flown_pairs.begin(), s->flown_pairs.end(),
                             [](const auto& a, const auto& b) { return a->time_s < b->time_s; }));
  // The merged log names each line's source and keeps time order.
  const std::vector<std::string> log = mission_.mergedLog();
  EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& l) { return l.find("uav 1: ") != std::string::npos; }));
  EXPECT_TRUE(std::is_sorted(log.begin(), log.end(), [](const std::string& a, const std::string& b) {
    return a.compare(0, kLogStampChars, b, 0, kLogStampChars) < 0;
  }));
  EXPECT_EQ(mission_.snapshot(false)->occupied, nullptr) << "without the map";
  EXPECT_EQ(mission_.snapshot()->occupied, s->occupied) << "the map did not change: the same voxels, not a copy";
}

TEST_F(MissionTest, OperatorCommandsReachTheirDroneOnly) {
  ASSERT_TRUE(runUntil([&] { return bothExploring(); }, 30.0));
  mission_.setPaused(1, true);
  EXPECT_TRUE(mission_.agent(1).status().paused);
  EXPECT_FALSE(mission_.agent(0).status().paused);
  EXPECT_TRUE(mission_.snapshot(false)->drones[1].paused);
  mission_.setPaused(1, false);
  EXPECT_FALSE(mission_.agent(1).status().paused);
  mission_.setRegion(0, planning::GroundRegion{Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 4)});
  EXPECT_TRUE(mission_.snapshot(false)->drones[0].has_region);
  EXPECT_FALSE(mission_.snapshot(false)->drones[1].has_region);
  EXPECT_THROW(mission_.setPaused(2, true), InputError);
  EXPECT_THROW(mission_.returnHome(-1), InputError);
  EXPECT_THROW(mission_.landNow(7), InputError);
  // Each command taken is kept for the log, in order; those refused are not.
  const std::vector<OperatorAction>& actions = mission_.operatorActions();
  ASSERT_EQ(actions.size(), 3u);
  EXPECT_EQ(actions[0].command, OperatorCommand::kPause);
  EXPECT_EQ(actions[0].uav, 1);
  EXPECT_EQ(actions[1].command, OperatorCommand::kResume);
  EXPECT_EQ(actions[2].command, OperatorCommand::kSetRegion);
  EXPECT_EQ(actions[2].uav, 0);
  ASSERT_TRUE(actions[2].region.has_value());
  EXPECT_DOUBLE_EQ(actions[2].region->max.y(), 4.0);
  EXPECT_GT(actions[0].t_s, 0.0);
}

TEST_F(MissionTest, TheTimeLimitEndsTheMission) {
  EXPECT_FALSE(mission_.over());
  runUntil([] { return false; }, mission_.maxTime());
  EXPECT_TRUE(mission_.over());
  EXPECT_TRUE(mission_.snapshot(false)->finished);
}

}  // namespace
}  // namespace parallax::mission
