#pragma once
// The way home and the landing: at the end of exploration (or on the operator's word) the
// drone flies back to its take-off point at the flight height, or to a point beside it when
// the way there is blocked, and lands.
//
// When no way home is found, in order: another drone in the way moves on, so wait for it
// (max_return_waits); a way closed only by the margins of surfaces seen long ago is flown up to
// where it is too close, seen again there and planned again (max_return_attempts stagings);
// then back along the track it flew in, a step of up to retrace_step_m at a time by the narrow
// planner, planning home again after each; then retry retry_delay_s apart
// (max_return_attempts). After that the drone hovers and the operator must take over: landing
// blind where it is could put it on an obstacle.
//
// Thread contract: thread-compatible; the agent owns it.

#include <cstddef>
#include <limits>
#include <optional>

#include "core/common/vehicle_link.h"
#include "core/mission/agent_workspace.h"
#include "core/mission/recovery_flights.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

class ReturnFlight {
 public:
  ReturnFlight(VehicleLink& link, AgentWorkspace& workspace, RecoveryFlights& recoveries);

  /// Leaves exploring (phase kReturning) and plans the way home from where `est` is.
  void start(TimePoint now, const perception::OdometryEstimate& est);
  /// Plans the way home again with every attempt back (after a stop: the monitor, an outage).
  void restart(TimePoint now, const perception::OdometryEstimate& est);
  /// One step on the way: a retry when due, a staged way seen again, the landing at home.
  void step(TimePoint now, const perception::OdometryEstimate& est);

 private:
  /// A step back along the flown track (the estimates of AgentRecord::estimated before the
  /// last step's end); false when none is planned.
  bool retrace(TimePoint now, const perception::OdometryEstimate& est);

  VehicleLink& link_;
  AgentWorkspace& ws_;
  RecoveryFlights& recoveries_;
  int attempts_ = 0;
  int waits_ = 0;
  std::optional<TimePoint> retry_;
  bool staged_ = false;  // flying up to where the way home was too narrow, to see it again
  int stagings_ = 0;
  std::size_t retraced_to_ = std::numeric_limits<std::size_t>::max();  // track index the last step back reached
};

}  // namespace parallax::mission
