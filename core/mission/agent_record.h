#pragma once
// What one drone's mission did (ExplorationAgent and its parts write it): for the metrics, the
// logs, the mission summary and the GUI.
//
// Thread contract: a value type; the agent owns it, readers take it between ticks.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/eval/metrics.h"
#include "core/exploration/map_writer.h"
#include "core/mission/exploration_end.h"
#include "core/mission/flown_pair.h"
#include "core/perception/depth_estimator.h"
#include "core/planning/exploration_planner.h"
#include "core/planning/frontier_bookkeeping.h"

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
  int retraces = 0;                   // steps back along the flown track when no way home was found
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

}  // namespace parallax::mission
