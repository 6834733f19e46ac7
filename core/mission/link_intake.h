#pragma once
// What comes in from one drone's link each tick: its readings and frames go into the odometry,
// its collisions into the record. A step the odometry fails on is dropped and counted, never
// the mission (the safety monitor and the margins judge the estimate as they judge any).
//
// Thread contract: thread-compatible; the agent owns it.

#include <functional>
#include <optional>

#include "core/common/vehicle_link.h"
#include "core/mission/agent_workspace.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

class LinkIntake {
 public:
  LinkIntake(VehicleLink& link, perception::Odometry& odometry, AgentWorkspace& workspace);

  /// Called for every frame the odometry took, in the order they came.
  using OnFrame = std::function<void(const CameraFrame&)>;
  /// Polls the link; true when the drone reports it crashed.
  bool poll(TimePoint now, const OnFrame& on_frame);
  const std::optional<Telemetry>& telemetry() const { return telemetry_; }

 private:
  void odometryError(TimePoint now, std::string_view input, const std::exception& e);

  VehicleLink& link_;
  perception::Odometry& odometry_;
  AgentWorkspace& ws_;
  LinkInbox inbox_;
  std::optional<Telemetry> telemetry_;
};

}  // namespace parallax::mission
