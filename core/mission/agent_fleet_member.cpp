#include "core/mission/agent_fleet_member.h"

namespace parallax::mission {

AgentFleetMember::AgentFleetMember(const VehicleLink& link, const perception::Odometry& odometry, const LinkIntake& intake,
                                   AgentMapping& mapping, AgentWorkspace& workspace)
    : link_(link), odometry_(odometry), intake_(intake), mapping_(mapping), ws_(workspace) {
  ws_.flight.setNewPathCallback([this] {
    if (path_listener_) path_listener_(predictedPath());
  });
}

fleet::MemberPhase AgentFleetMember::memberPhase() const {
  switch (ws_.status.phase) {
    case AgentPhase::kWaitLink: return fleet::MemberPhase::kOnGround;
    case AgentPhase::kTakingOff: return fleet::MemberPhase::kTakingOff;
    case AgentPhase::kExploring: return fleet::MemberPhase::kExploring;
    case AgentPhase::kReturning:
    case AgentPhase::kLanding:
    case AgentPhase::kDone: return fleet::MemberPhase::kLeaving;
  }
  return fleet::MemberPhase::kLeaving;
}

std::optional<Vec3> AgentFleetMember::position() const {
  const auto est = odometry_.latest();
  if (!est) return std::nullopt;
  return est->position_W;
}

std::optional<TimePoint> AgentFleetMember::lastTelemetry() const {
  if (!intake_.telemetry()) return std::nullopt;
  return intake_.telemetry()->stamp;
}

int AgentFleetMember::targetFrontier() const { return ws_.status.task == AgentTask::kNone ? -1 : ws_.target.plan.frontier_id; }

trajectory::PredictedPath AgentFleetMember::predictedPath() const {
  trajectory::PredictedPath p;
  p.uav = static_cast<int>(link_.uavId());
  if (const auto est = odometry_.latest()) p.rest_position = est->position_W;
  if (ws_.flight.onTrajectory() && !ws_.status.paused) p.trajectory = ws_.flight.trajectory();
  p.since = ws_.flight.since();
  return p;
}

void AgentFleetMember::setTaken(std::set<int> taken) {
  ws_.scope.taken = std::move(taken);
  // Two drones chose the same frontier in one iteration: the one the base node favours keeps it.
  if (ws_.status.task == AgentTask::kToFirst && ws_.scope.taken.contains(ws_.target.plan.frontier_id)) ws_.replan.target_changed = true;
}

void AgentFleetMember::updateNeighbour(const trajectory::PredictedPath& path) {
  for (trajectory::PredictedPath& p : ws_.neighbours) {
    if (p.uav == path.uav) {
      p = path;
      return;
    }
  }
  ws_.neighbours.push_back(path);
}

}  // namespace parallax::mission
