#pragma once
// One drone's mission as fleet coordination sees and steers it (fleet::FleetMember): where the
// drone is and will be, what it does, and the scope, the other drones' paths and the listeners
// coordination gives it, kept in the agent's workspace.
//
// Thread contract: thread-compatible; the agent owns it, the fleet calls it on the mission thread.

#include <functional>
#include <optional>
#include <set>

#include "core/common/vehicle_link.h"
#include "core/fleet/fleet_member.h"
#include "core/mission/agent_mapping.h"
#include "core/mission/agent_workspace.h"
#include "core/mission/link_intake.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

class AgentFleetMember final : public fleet::FleetMember {
 public:
  AgentFleetMember(const VehicleLink& link, const perception::Odometry& odometry, const LinkIntake& intake, AgentMapping& mapping,
                   AgentWorkspace& workspace);

  UavId uav() const override { return link_.uavId(); }
  fleet::MemberPhase memberPhase() const override;
  std::optional<Vec3> position() const override;
  bool paused() const override { return ws_.status.paused; }
  std::optional<TimePoint> lastTelemetry() const override;
  const std::optional<planning::GroundRegion>& region() const override { return ws_.scope.region; }
  /// The frontier whose pair the drone is visiting (-1: none).
  int targetFrontier() const override;
  /// Where this drone will be, for the others: its trajectory while following one.
  trajectory::PredictedPath predictedPath() const override;

  void setAssigned(std::optional<std::set<int>> assigned) override { ws_.scope.assigned = std::move(assigned); }
  /// A target another drone took is given up at the next plan.
  void setTaken(std::set<int> taken) override;
  void setNeighbours(trajectory::PredictedPaths neighbours) override { ws_.neighbours = std::move(neighbours); }
  void updateNeighbour(const trajectory::PredictedPath& path) override;
  void setPathListener(std::function<void(const trajectory::PredictedPath&)> listener) override { path_listener_ = std::move(listener); }
  void setDepthListener(std::function<void(const perception::DepthResult&)> listener) override {
    mapping_.setDepthListener(std::move(listener));
  }

 private:
  const VehicleLink& link_;
  const perception::Odometry& odometry_;
  const LinkIntake& intake_;
  AgentMapping& mapping_;
  AgentWorkspace& ws_;
  std::function<void(const trajectory::PredictedPath&)> path_listener_;
};

}  // namespace parallax::mission
