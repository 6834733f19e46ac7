#pragma once
// What the parts of one drone's mission share: its map and planners, its flight, the target it
// visits, the replanning triggers, the fleet's inputs and its record. ExplorationAgent owns it;
// the parts it drives (AgentMapping, PairVisit, RecoveryFlights, ReturnFlight, TargetPlanning,
// AgentFleetMember) each hold a reference and change only what their job needs.
//
// Thread contract: thread-compatible; the mission thread owns it.

#include <memory>
#include <optional>
#include <set>
#include <string>

#include "core/common/vehicle_link.h"
#include "core/exploration/exploration_map.h"
#include "core/geometry/camera_model.h"
#include "core/mission/agent_params.h"
#include "core/mission/agent_phase.h"
#include "core/mission/agent_record.h"
#include "core/mission/flight.h"
#include "core/mission/pose_error_margin.h"
#include "core/mission/view_capture.h"
#include "core/planning/exploration_planner.h"
#include "core/planning/frontier_bookkeeping.h"
#include "core/trajectory/predicted_path.h"

namespace parallax::mission {

/// When the next plan is made (FUEL's triggers, adapted to stopping at viewpoints).
struct ReplanTriggers {
  bool need_plan = false;       // plan at next_plan
  TimePoint next_plan{};
  bool target_changed = false;  // new depth covered or removed the target frontier, or the fleet took it
  bool map_changed = false;     // depth integrated since the last plan: a periodic replan may find more
  TimePoint plan_time{};        // of the last plan

  void planAt(TimePoint t) {
    need_plan = true;
    next_plan = t;
  }
};

/// The pair the drone visits, as planned.
struct CurrentTarget {
  planning::ExplorationPlan plan;
  // The frontier's place as planned: the stream's depth may change it, and its id, before the
  // pair is flown.
  std::optional<exploration::FrontierPlace> place;
  bool narrow = false;  // from the narrow planner: its pair is flown there
  std::set<int> left_in_flight;  // targets a replan switched away from since the last viewpoint reached
  std::optional<TimePoint> kept_flight_noted;  // start of the flight a refused switch last kept (noted once)
};

/// Where and when the drone took off, and the height of its first pair.
struct HomePoint {
  TimePoint take_off{};
  Vec3 position = Vec3::Zero();
  double yaw_rad = 0.0;
  double flight_height_m = 0.0;
};

struct AgentWorkspace {
  AgentWorkspace(VehicleLink& link, exploration::ExplorationMap& map, const AgentParams& params,
                 std::shared_ptr<const trajectory::FreeSpaceCostToGo> planning_tables);
  AgentWorkspace(const AgentWorkspace&) = delete;
  AgentWorkspace& operator=(const AgentWorkspace&) = delete;

  void note(TimePoint now, const std::string& text);
  /// The mission's end reason, once (an operator's or a crash's overrides: overridesEnd).
  void end(TimePoint now, EndReason reason, const std::string& detail);
  /// Plan options with the neighbours to keep away from.
  trajectory::PlanOptions options(trajectory::PlanOptions base = {}) const;
  /// Visit `plan`'s pair next (`narrow`: planned by the narrow planner).
  void setTarget(const planning::ExplorationPlan& plan, bool narrow);
  /// What `plan` returns with every surface taken as seen just now (PoseErrorMargin): whether
  /// a way would open were it seen again.
  template <class Plan>
  auto asIfSeenJustNow(Plan&& plan) {
    margin.assumeFresh(true);
    auto planned = plan();
    margin.assumeFresh(false);
    return planned;
  }
  /// Between tasks, the next plan due at `at`.
  void taskDone(TimePoint at) {
    status.task = AgentTask::kNone;
    replan.planAt(at);
  }

  AgentParams params;
  exploration::ExplorationMap& map;
  PoseErrorMargin margin;  // before the planners, which keep a pointer to it
  planning::ExplorationPlanner planner;
  planning::ExplorationPlanner narrow_planner;  // slow and closer (NarrowPassageParams), the same search tables
  Flight flight;            // what the drone flies now, and the control loop
  ArrivalTolerance arrival;  // at a viewpoint: the capture tolerances
  ViewCapture capture;       // the view being captured for a pair
  planning::FrontierBookkeeping frontier_counts;  // failures and visits: what the next plan skips
  planning::TaskScope scope;                // operator region and base-node assignment
  trajectory::PredictedPaths neighbours;    // the other drones' paths
  AgentStatus status;
  ReplanTriggers replan;
  CurrentTarget target;
  HomePoint home;
  AgentRecord record;
};

/// A trajectory in the log: duration, length, yaw travel.
std::string describeTrajectory(const trajectory::Trajectory& t, bool unoptimised);

}  // namespace parallax::mission
