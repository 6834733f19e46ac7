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
// Replanning (FUEL's triggers, adapted to stopping at viewpoints): on the way to a pair's
// first viewpoint, every `replan_period_s` (periodic), when new depth covered or removed the
// target frontier, and when the safety monitor stops the drone. "Trajectory nearly done" is
// the arrival at a viewpoint, where the drone stops to capture instead of replanning ahead.
// Recovery: a frontier whose planning failed is skipped, and excluded after
// `max_failures_per_frontier` failures, so the mission never retries one target forever.
// Safety: at `safety_check_rate_hz` the trajectory::SafetyMonitor checks the rest of the flown
// trajectory against the map, the ESDF and the other drones' paths (with their right of way);
// on failure the drone hovers at once and a new plan is made.
//
// Thread contract: thread-compatible; the mission thread owns it (and the map it writes).

#include <array>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/common/component.h"
#include "core/common/vehicle_link.h"
#include "core/eval/metrics.h"
#include "core/exploration/exploration_map.h"
#include "core/exploration/map_writer.h"
#include "core/mission/agent_params.h"
#include "core/mission/agent_phase.h"
#include "core/mission/depth_requests.h"
#include "core/mission/exploration_end.h"
#include "core/mission/flight.h"
#include "core/mission/look_around_flight.h"
#include "core/mission/tracking_recovery.h"
#include "core/mission/view_capture.h"
#include "core/fleet/fleet_member.h"
#include "core/geometry/camera_model.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/odometry.h"
#include "core/planning/exploration_planner.h"
#include "core/planning/frontier_bookkeeping.h"
#include "core/mission/flown_pair.h"
#include "core/mission/look_around.h"
#include "core/mission/pose_error_margin.h"
#include "core/trajectory/controller.h"
#include "core/trajectory/safety_monitor.h"

namespace parallax::mission {



/// One planning step (ExplorationPlanner::planNext) as planning.csv reports it.
struct PlanningStep {
  double sim_time_s = 0.0;
  planning::PlanningTiming timing;
  planning::PlanningOutcome outcome = planning::PlanningOutcome::kOk;
  int frontier_id = -1;   // the target, or the last one tried
};

/// What the agent did, for the metrics, the logs and the GUI.
struct AgentRecord {
  std::vector<eval::CommandSample> commanded;   // at every control tick while flying a trajectory
  std::vector<eval::StampedPose> estimated;     // body pose estimates at every tick in the air
  std::vector<PlanningStep> planning;
  std::vector<exploration::IntegrationTiming> integration;
  int pairs_completed = 0;
  int depth_images = 0;
  std::map<perception::DepthStatus, int> depth_failures;  // failed depth requests by kind
  int odometry_errors = 0;            // odometry steps that failed (an exception): the input was dropped
  double explored_m3 = 0.0;           // volume this drone's depth made known (the first to see it)
  int plan_failures = 0;
  int safety_stops = 0;
  int escapes = 0;                    // ways out of a blocked start (planning::EscapeParams)
  int look_arounds = 0;               // scans flown (LookAround)
  int look_around_pairs = 0;          // pairs they sent for depth
  int approaches = 0;                 // flights to see a narrow way again at close range
  int narrow_passages = 0;            // narrow ways flown slowly (NarrowPassageParams)
  int blind_stops = 0;                // stops after pose_margin.max_blind_m flown without good tracking
  double blind_hover_s = 0.0;         // time hovering until tracking was good again
  int relaxed_hops = 0;               // trajectories planned without the in-view rule (recovery)
  int collisions = 0;
  int loop_closures = 0;              // of the odometry, seen by the agent
  int map_rebuilds = 0;               // after loop closures
  double rebuild_ms = 0.0;            // their total wall time
  bool exploration_finished = false;  // no frontier left that the drone will still try
  EndReason end_reason = EndReason::kNone;
  std::string end_detail;             // what is left and why
  planning::FrontiersLeft frontiers_left;  // when exploration ended
  double exploration_time_s = 0.0;    // take-off to no frontier left
  bool returned_home = false;
  bool landed = false;
  bool crashed = false;
  std::vector<std::string> log;       // human-readable events with their time
  std::vector<std::shared_ptr<const FlownPair>> flown_pairs;  // every pair sent for depth, in order
};

class ExplorationAgent final : public Component, public fleet::FleetMember {
 public:
  /// `planning_tables`: another agent's (`planningTables()`), so that a mission's drones solve
  /// the search's free-space table once; without it the agent solves its own (about 0.4 s).
  ExplorationAgent(VehicleLink& link, perception::Odometry& odometry, perception::DepthEstimator& depth,
                   exploration::ExplorationMap& map, const geometry::CameraIntrinsics& intrinsics, const AgentParams& params,
                   std::shared_ptr<const trajectory::FreeSpaceCostToGo> planning_tables = nullptr);
  const std::shared_ptr<const trajectory::FreeSpaceCostToGo>& planningTables() const { return planner_.costToGo(); }

  std::string_view name() const override { return "explorer"; }
  void tick(TimePoint now) override;

  AgentPhase phase() const { return phase_; }
  bool done() const { return phase_ == AgentPhase::kDone; }
  const AgentRecord& record() const { return record_; }
  const trajectory::Trajectory& trajectory() const { return flight_.trajectory(); }
  /// Operator: hover in place until resumed.
  void pause(TimePoint now);
  void resume(TimePoint now);
  bool paused() const override { return paused_; }
  /// The link reports kLost: nothing is planned or sent until it is back.
  bool linkLost() const { return link_lost_; }
  /// Operator: stop exploring, fly back to the take-off point and land (as when exploration
  /// ends), or land where the drone is. Ignored before take-off and after landing.
  void returnHome(TimePoint now);
  void landNow(TimePoint now);
  /// Operator: explore this ground region first (nullopt: automatic). Takes effect at the next plan.
  void setRegion(TimePoint now, const std::optional<planning::GroundRegion>& region);
  const std::optional<planning::GroundRegion>& region() const override { return scope_.region; }
  /// Fleet (base node): the frontiers of this drone's cells (nullopt: no assignment).
  void setAssigned(std::optional<std::set<int>> assigned) override { scope_.assigned = std::move(assigned); }
  /// Fleet: the frontiers other drones are visiting. A target another drone took is given up.
  void setTaken(std::set<int> taken) override;
  /// Fleet: where the other drones will be; plans keep away from them and the safety monitor
  /// stops the drone when its flight would come closer than the minimum separation.
  void setNeighbours(trajectory::PredictedPaths neighbours) override { neighbours_ = std::move(neighbours); }
  /// Fleet: one neighbour's new path (replaces the entry of the same drone).
  void updateNeighbour(const trajectory::PredictedPath& path) override;
  /// Fleet: called whenever this drone starts a new trajectory or holds, so that a drone
  /// planning later in the same tick already sees it (the base node relays it).
  void setPathListener(std::function<void(const trajectory::PredictedPath&)> listener) override { path_listener_ = std::move(listener); }
  /// Fleet: called with every depth image this drone put into its map (map sharing).
  void setDepthListener(std::function<void(const perception::DepthResult&)> listener) override { depth_listener_ = std::move(listener); }
  /// Where this drone will be, for the others: its trajectory while following one.
  trajectory::PredictedPath predictedPath() const override;
  /// The latest odometry estimate of the body position (nullopt before the first).
  std::optional<Vec3> position() const override;
  UavId uav() const override { return link_.uavId(); }
  fleet::MemberPhase memberPhase() const override;
  std::optional<TimePoint> lastTelemetry() const override;
  /// The frontier whose pair the drone is visiting (-1: none) and the step of that visit.
  int targetFrontier() const override { return task_ == Task::kNone ? -1 : current_.frontier_id; }
  /// The pair being visited (meaningful when targetFrontier() >= 0).
  const planning::ExplorationPlan& currentPlan() const { return current_; }
  std::string_view taskName() const;
  const std::optional<Telemetry>& telemetry() const { return telemetry_; }

 private:
  enum class Task : std::uint8_t { kNone, kToFirst, kCaptureFirst, kToSecond, kCaptureSecond, kEscape, kLookAround, kApproach, kPassage };

  void pollLink(TimePoint now);
  void onFrame(TimePoint now, const CameraFrame& frame);
  void odometryError(TimePoint now, std::string_view input, const std::exception& e);
  void integrateDepth(TimePoint now);
  /// The odometry's loop closures since the last call: the kept inputs corrected, the map
  /// rebuilt, the trajectory moved with the estimate.
  void followLoopClosures(TimePoint now);
  bool watchLink(TimePoint now, const perception::OdometryEstimate& est);
  /// After a pause or a link outage: plan again at once from where the drone hovers.
  void replanAfterStop(TimePoint now);
  void takeOff(TimePoint now, const perception::OdometryEstimate& est);
  void explore(TimePoint now, const perception::OdometryEstimate& est);
  /// A pair (or single view) flown at the current frontier: after max_pairs_per_frontier the
  /// frontier is left alone while it stays unchanged, and so is any frontier at that place.
  void countVisit(TimePoint now);
  /// No frontier left to try: what is left, and whether that means reachable space is unknown.
  void endExploration(TimePoint now);
  void end(TimePoint now, EndReason reason, const std::string& detail);
  void planNext(TimePoint now, const perception::OdometryEstimate& est);
  /// When no search can start where the drone is, flies the planner's way out and returns true.
  bool escapeBlockedStart(TimePoint now, const perception::OdometryEstimate& est);
  // The planner's step, with the frontier structure's lattice pass when no frontier is left.
  planning::ExplorationPlan planWithLatticePass(TimePoint now, const perception::OdometryEstimate& est,
                                                const std::set<int>& excluded,
                                                const std::optional<trajectory::PoseWaypoint>& flying_to,
                                                const planning::TaskScope& scope);
  // A step that found no reachable target: its targets' failures, given up at once when a
  // retry would solve the same problem.
  void countFailedStep(const planning::ExplorationPlan& plan, const perception::OdometryEstimate& est);
  void startReturn(TimePoint now, const perception::OdometryEstimate& est);
  /// Starts a look-around scan here (LookAround); false when one was flown at this place.
  bool startLookAround(TimePoint now, const perception::OdometryEstimate& est, bool skip_first, std::string_view why);
  void lookAround(TimePoint now, const perception::OdometryEstimate& est);
  /// No target is reachable under the pose-error margin: when one would be with its way seen
  /// just now, flies towards it up to approach_back_s before the part that is too narrow, and
  /// returns true (once per frontier; then it plans again from there).
  bool approachToSeeAgain(TimePoint now, const perception::OdometryEstimate& est, const std::set<int>& excluded);
  /// Flies `fresh` (planned as if every surface were seen just now) up to approach_back_s
  /// before where it is too close under the real margin, or whole when it is not; false when
  /// that gets the drone nowhere.
  bool flyUpToMargin(TimePoint now, const perception::OdometryEstimate& est, const trajectory::Trajectory& fresh, const std::string& why);
  /// With good tracking, the narrow-passage planner's way to the next target (slow, closer):
  /// true when the drone is on it.
  bool flyNarrowPassage(TimePoint now, const perception::OdometryEstimate& est, const std::set<int>& skip, const std::string& why);
  /// Before exploration ends: flies to look at the largest dormant frontier in the open
  /// (max_open_dormant_cells) not looked at yet; true when on the way.
  bool visitOpenDormantFrontier(TimePoint now, const perception::OdometryEstimate& est);
  /// Every frontier left failed: hover while new depth may still open a way (true), or give up.
  bool waitForNewDepth(TimePoint now, const perception::OdometryEstimate& est, const std::string& detail);
  void safetyCheck(TimePoint now, const perception::OdometryEstimate& est);
  /// Hovers here and plans again at once (on the way home: the way home again).
  void replanFromHover(TimePoint now, const perception::OdometryEstimate& est);
  /// Flown too far without good tracking (pose_margin.max_blind_m): hover, turn towards the
  /// mapped surfaces, and go on once tracking is good again. True while the drone waits.
  bool waitForTracking(TimePoint now, const perception::OdometryEstimate& est);
  void markBodySpace(const perception::OdometryEstimate& est);
  /// Plan options with the neighbours to keep away from.
  trajectory::PlanOptions options(trajectory::PlanOptions base = {}) const;
  void submitPair(TimePoint now, const perception::PairView& reference, const perception::PairView& other, perception::PairKind kind);
  /// The way from the first viewpoint of current_ to its second; narrow when only the narrow
  /// planner found one (a pair reached by a narrow way).
  struct Hop {
    planning::CheckedTrajectory way;
    bool narrow = false;
  };
  Hop planHop(TimePoint now, const perception::OdometryEstimate& est);
  void followHop(const Hop& hop);
  void failFrontier(int id, TimePoint now, const std::string& why);
  void note(TimePoint now, const std::string& text);

  VehicleLink& link_;
  perception::Odometry& odometry_;
  exploration::ExplorationMap& map_;
  geometry::CameraIntrinsics intrinsics_;
  AgentParams params_;
  PoseErrorMargin margin_;  // before planner_, which keeps a pointer to it
  planning::ExplorationPlanner planner_;
  planning::ExplorationPlanner narrow_planner_;  // slow and closer (NarrowPassageParams), the same search tables
  Flight flight_;            // what the drone flies now, and the control loop
  ArrivalTolerance arrival_;  // at a viewpoint: the capture tolerances
  LookAroundFlight scans_;     // the look-around scans, flown
  TrackingRecovery tracking_;  // stops and steps after flying too far without good tracking
  trajectory::SafetyMonitor safety_;
  exploration::MapWriter writer_;
  DepthRequests requests_;  // the pairs sent for depth, and their answers into the map

  AgentPhase phase_ = AgentPhase::kWaitLink;
  Task task_ = Task::kNone;
  LinkInbox inbox_;
  std::optional<Telemetry> telemetry_;
  TimePoint start_time_{};
  Vec3 home_ = Vec3::Zero();
  double home_yaw_ = 0.0;
  double flight_height_ = 0.0;

  bool paused_ = false;
  bool link_lost_ = false;
  planning::TaskScope scope_;           // operator region and base-node assignment
  trajectory::PredictedPaths neighbours_;
  std::function<void(const trajectory::PredictedPath&)> path_listener_;
  std::function<void(const perception::DepthResult&)> depth_listener_;
  bool waiting_for_work_ = false;
  std::optional<TimePoint> stranded_since_;
  std::uint64_t stranded_depth_ = 0;
  // The last step that found no reachable target: its map and start. The same problem again
  // (no new depth, the drone where it was) would fail the same way.
  struct FailedStep {
    std::uint64_t depth = 0;
    Vec3 start = Vec3::Zero();
  };
  std::optional<FailedStep> last_failed_step_;
  TimePoint plan_time_{};
  TimePoint next_plan_{};
  bool clear_body_pending_ = false;  // a depth image came in since the body space was last cleared
  bool need_plan_ = false;
  bool target_changed_ = false;
  bool map_changed_ = false;     // depth integrated since the last plan  // new depth touched the current target frontier
  int return_attempts_ = 0;
  int return_waits_ = 0;
  std::optional<TimePoint> return_retry_;
  bool return_staged_ = false;  // flying up to where the way home was too narrow, to see it again
  int return_stagings_ = 0;
  std::optional<Vec3> last_body_mark_;
  std::size_t loops_seen_ = 0;
  planning::ExplorationPlan current_;
  ViewCapture capture_;  // the view being captured for a pair
  std::optional<perception::PairView> first_view_;
  std::optional<perception::PairView> takeoff_view_;
  std::optional<perception::PairView> last_periodic_;
  int escapes_in_a_row_ = 0;
  std::set<int> approached_;  // frontiers an approach was flown for
  // Frontiers a narrow way was flown to, one way each: a way that brought no pair is not flown
  // again (indoor-9 of the sweep flew the same 0 m narrow way 742 times).
  std::set<int> narrow_flown_;
  bool narrow_pair_ = false;  // current_ came from the narrow planner: its pair is flown there
  std::vector<Vec3> dormant_visited_;  // dormant frontiers in the open looked at (their means)
  std::set<int> left_in_flight_;  // targets a replan switched away from since the last viewpoint reached
  std::optional<TimePoint> kept_flight_noted_;  // start of the flight a refused switch last kept (noted once)
  std::optional<exploration::FrontierPlace> current_place_;  // of the current target, as planned
  planning::FrontierBookkeeping frontier_counts_;  // failures and visits: what the next plan skips
  AgentRecord record_;
};

}  // namespace parallax::mission
