#pragma once
// The parts of one drone's mission (core/mission/agent_workspace.h and the parts that share
// it) on the looked-around room, without a simulator: a link that delivers what a test puts in
// it and keeps what is sent, an odometry that says where the test puts the drone, and a depth
// estimator that answers every pair with a wall 2 m ahead (or fails when told: wall_estimator.h).

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/common/vehicle_link.h"
#include "core/mission/agent_workspace.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/odometry.h"
#include "tests/support/room_map.h"
#include "tests/support/wall_estimator.h"

namespace parallax::test {

inline TimePoint at(double s) { return TimePoint{} + fromSeconds(s); }

class ScriptedLink final : public VehicleLink {
 public:
  UavId uavId() const override { return 0; }
  LinkState linkState() const override { return {status, {}, 0, 0}; }
  void poll(LinkInbox& inbox) override {
    inbox.telemetry.insert(inbox.telemetry.end(), next.telemetry.begin(), next.telemetry.end());
    inbox.frames.insert(inbox.frames.end(), next.frames.begin(), next.frames.end());
    inbox.events.insert(inbox.events.end(), next.events.begin(), next.events.end());
    next.clear();
  }
  void send(const VelocityCommand&) override {}
  void send(VehicleAction action) override { actions.push_back(action); }
  void requestStill(std::uint64_t) override {}
  void takeStills(std::vector<CameraFrame>&) override {}

  LinkInbox next;  // delivered at the next poll
  std::vector<VehicleAction> actions;
  LinkStatus status = LinkStatus::kConnected;
};

class PlacedOdometry final : public perception::Odometry {
 public:
  std::string_view name() const override { return "placed"; }
  void addTelemetry(const Telemetry& t) override { readings.push_back(t.stamp); }
  void addFrame(const CameraFrame& frame) override {
    if (frame.sequence == fail_on_frame) throw std::runtime_error("no features");
    frames.push_back(frame.sequence);
  }
  std::optional<perception::OdometryEstimate> latest() const override { return estimate; }
  std::optional<Pose> cameraPoseOfFrame(std::uint64_t) const override {
    if (!estimate) return std::nullopt;
    return cameraPoseFromBody(estimate->position_W, estimate->yaw_rad, kRoomPitch);
  }
  std::span<const perception::LoopClosure> loopClosures() const override { return loops; }

  std::optional<perception::OdometryEstimate> estimate;
  std::vector<TimePoint> readings;
  std::vector<std::uint64_t> frames;
  std::uint64_t fail_on_frame = 0;  // 0: none
  std::vector<perception::LoopClosure> loops;
};

inline perception::OdometryEstimate placedAt(double t, const Vec3& p, double yaw = 0.0) {
  return {at(t), p, Vec3::Zero(), yaw, perception::OdometryQuality::kGood};
}

/// A workspace on a fresh looked-around room (its parts may write the map); the planners'
/// search tables are solved once per test binary.
class AgentPartsTest : public ::testing::Test {
 protected:
  AgentPartsTest() : ws_(link_, map_, mission::AgentParams{}, tables()) {
    ws_.planner.prepare();
    tables() = ws_.planner.costToGo();
  }
  static std::shared_ptr<const trajectory::FreeSpaceCostToGo>& tables() {
    static std::shared_ptr<const trajectory::FreeSpaceCostToGo> shared;
    return shared;
  }
  /// Where the drone is at `t`: on its trajectory, or where the test put it.
  perception::OdometryEstimate onTrajectory(double t) {
    const trajectory::TrajectoryState s = ws_.flight.trajectory().at(at(t));
    return placedAt(t, s.position, s.yaw_rad);
  }

  exploration::ExplorationMap map_ = lookedAroundRoom({1.2, 2.2}, 0.0);
  ScriptedLink link_;
  PlacedOdometry odometry_;
  WallEstimator depth_{roomCamera().width, roomCamera().height};
  mission::AgentWorkspace ws_;
};

}  // namespace parallax::test
