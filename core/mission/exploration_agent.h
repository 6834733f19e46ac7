#pragma once
// One drone exploring on its own: the single-drone mission of the paper, as a Component that
// talks to the drone only through its VehicleLink and sees the world only through the
// odometry and the depth estimator.
//
// Phases: wait for the link -> take off (the climb gives the first, vertical pair) -> explore
// -> return to the start -> land -> done. While exploring, each task is one viewpoint pair:
// fly to its entry viewpoint, capture a frame, fly to its exit viewpoint, capture, hand both
// views to the depth estimator; its depth comes back into the map.
//
// The agent is the coordinator of its parts, which share an AgentWorkspace:
// - LinkIntake: readings and frames from the link into the odometry;
// - AgentMapping: pairs sent for depth, depth into the map, rebuilds after loop closures;
// - TargetPlanning: the planning step and what is done with its answer;
// - PairVisit: a viewpoint pair flown and captured;
// - RecoveryFlights: escapes, approaches, narrow passages, dormant looks, waits for depth;
// - ReturnFlight: the way home and the landing;
// - LookAroundFlight and TrackingRecovery: scans, and stops after flying blind;
// - AgentFleetMember: what fleet coordination sees and steers.
//
// Replanning (FUEL's triggers, adapted to stopping at viewpoints): on the way to a pair's
// first viewpoint, every `replan_period_s` (periodic), when new depth covered or removed the
// target frontier, and when the safety monitor stops the drone. "Trajectory nearly done" is
// the arrival at a viewpoint, where the drone stops to capture instead of replanning ahead.
// Safety: at `safety_check_rate_hz` the trajectory::SafetyMonitor checks the rest of the flown
// trajectory against the map, the ESDF and the other drones' paths (with their right of way);
// on failure the drone hovers at once and a new plan is made.
//
// Thread contract: thread-compatible; the mission thread owns it (and the map it writes).

#include <memory>
#include <optional>
#include <string_view>

#include "core/common/component.h"
#include "core/common/vehicle_link.h"
#include "core/exploration/exploration_map.h"
#include "core/geometry/camera_model.h"
#include "core/mission/agent_fleet_member.h"
#include "core/mission/agent_mapping.h"
#include "core/mission/agent_params.h"
#include "core/mission/agent_phase.h"
#include "core/mission/agent_record.h"
#include "core/mission/agent_workspace.h"
#include "core/mission/link_intake.h"
#include "core/mission/look_around_flight.h"
#include "core/mission/pair_visit.h"
#include "core/mission/recovery_flights.h"
#include "core/mission/return_flight.h"
#include "core/mission/target_planning.h"
#include "core/mission/tracking_recovery.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/odometry.h"
#include "core/trajectory/safety_monitor.h"

namespace parallax::mission {

class ExplorationAgent final : public Component {
 public:
  /// `planning_tables`: another agent's (`planningTables()`), so that a mission's drones solve
  /// the search's free-space table once; without it the agent solves its own (about 0.4 s).
  ExplorationAgent(VehicleLink& link, perception::Odometry& odometry, perception::DepthEstimator& depth,
                   exploration::ExplorationMap& map, const geometry::CameraIntrinsics& intrinsics, const AgentParams& params,
                   std::shared_ptr<const trajectory::FreeSpaceCostToGo> planning_tables = nullptr);
  const std::shared_ptr<const trajectory::FreeSpaceCostToGo>& planningTables() const { return ws_.planner.costToGo(); }

  std::string_view name() const override { return "explorer"; }
  void tick(TimePoint now) override;

  const AgentStatus& status() const { return ws_.status; }
  const AgentRecord& record() const { return ws_.record; }
  const trajectory::Trajectory& trajectory() const { return ws_.flight.trajectory(); }
  /// The pair being visited (meaningful when fleetMember().targetFrontier() >= 0).
  const planning::ExplorationPlan& currentPlan() const { return ws_.target.plan; }
  const std::optional<Telemetry>& telemetry() const { return intake_.telemetry(); }
  /// What fleet coordination sees of this drone, and how it steers it.
  fleet::FleetMember& fleetMember() { return fleet_member_; }
  const fleet::FleetMember& fleetMember() const { return fleet_member_; }

  /// Operator: hover in place until resumed (false: resume and plan again from there).
  void setPaused(TimePoint now, bool paused);
  /// Operator: stop exploring, fly back to the take-off point and land (as when exploration
  /// ends), or land where the drone is. Ignored before take-off and after landing.
  void returnHome(TimePoint now);
  void landNow(TimePoint now);
  /// Operator: explore this ground region first (nullopt: automatic). Takes effect at the next plan.
  void setRegion(TimePoint now, const std::optional<planning::GroundRegion>& region);

 private:
  /// A frame the odometry took: a capture's view, the climb's first view, a periodic pair.
  void onFrame(const CameraFrame& frame);
  void takeOff(TimePoint now, const perception::OdometryEstimate& est);
  void explore(TimePoint now, const perception::OdometryEstimate& est);
  /// Link lost: hover, plan nothing; back: plan again from there. False while lost.
  bool watchLink(TimePoint now, const perception::OdometryEstimate& est);
  /// After a pause or a link outage: plan again at once from where the drone hovers.
  void replanAfterStop(TimePoint now);
  /// Hovers here and plans again at once (on the way home: the way home again).
  void replanFromHover(TimePoint now, const perception::OdometryEstimate& est);
  /// Starts a look-around scan here (LookAround); false when one was flown at this place.
  bool startLookAround(TimePoint now, const perception::OdometryEstimate& est, bool skip_first, std::string_view why);
  void lookAround(TimePoint now, const perception::OdometryEstimate& est);
  /// Flown too far without good tracking (pose_margin.max_blind_m): hover, turn towards the
  /// mapped surfaces, and go on once tracking is good again. True while the drone waits.
  bool waitForTracking(TimePoint now, const perception::OdometryEstimate& est);
  void safetyCheck(TimePoint now, const perception::OdometryEstimate& est);

  VehicleLink& link_;
  perception::Odometry& odometry_;
  AgentWorkspace ws_;
  LinkIntake intake_;
  AgentMapping mapping_;
  PairVisit pairs_;
  RecoveryFlights recoveries_;
  ReturnFlight returning_;
  TargetPlanning targets_;
  LookAroundFlight scans_;     // the look-around scans, flown
  TrackingRecovery tracking_;  // stops and steps after flying too far without good tracking
  trajectory::SafetyMonitor safety_;
  AgentFleetMember fleet_member_;
  std::optional<perception::PairView> takeoff_view_;   // the climb's first view, at initial_pair_min_height_m
  std::optional<perception::PairView> last_periodic_;  // the last view of the periodic pairs (periodic_pair_spacing_m)
};

}  // namespace parallax::mission
