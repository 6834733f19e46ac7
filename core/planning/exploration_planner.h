#pragma once
// One exploration planning step (paper, "Trajectory Planning", coarse to fine):
//   1. global tour: open ATSP from the drone through every active frontier with a pair, each
//      pair represented by its midpoint, costs as FUEL's time lower bounds with the paper's
//      intermediate yaw point (global_tour.h);
//   2. local refinement of the pairs of the next frontiers of the tour within a window
//      (local_refinement.h);
//   3. a trajectory to the first viewpoint of the chosen pair in the configured mode
//      (trajectory_optimizer.h), checked before it is returned (trajectory_check.h).
// If the target cannot be reached, the next frontier of the tour is tried (recovery), up to
// `max_targets_tried`; the caller learns which frontiers failed.
//
// Thread contract: thread-compatible; reads the exploration map only.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/params.h"
#include "core/exploration/exploration_map.h"
#include "core/exploration/global_tour.h"
#include "core/exploration/local_refinement.h"
#include "core/trajectory/trajectory_check.h"
#include "core/trajectory/trajectory_optimizer.h"

namespace parallax::planning {

/// The way out for a drone that no search can start from: closer to a mapped surface than the
/// start relief allows (a stray voxel from a pair's depth, drift against a wall mapped before).
/// Without it every plan fails at its start, and the drone hovers until the mission gives up
/// (measured: industrial 1 stranded at 326 s, 0.14 m from the map; docs/benchmarks.md).
struct EscapeParams {
  bool enabled = true;
  double max_distance_m = 1.0;          // how far to look for a point a search can start from
  double step_m = 0.05;                 // along each direction, and the segment's samples
  int horizontal_directions = 16;       // around the drone, level; and as many 45 deg up and down
  double clearance_tolerance_m = 0.02;  // the way out may come this much closer than the start

  void visit(ParamVisitor& v);
  void validate() const;
};

struct PlannerParams {
  exploration::TourCostParams cost;
  exploration::TourSolverParams tour;
  int window_frontiers = 7;         // FUEL refined_num
  double window_radius_m = 5.0;     // FUEL refined_radius
  int max_targets_tried = 4;
  // A* expansions one planning step may spend on in-view searches, over all the targets it
  // tries (0: no budget, each search has the A*'s own limit). Spent, the step goes on to the
  // relaxed plans: it bounds the step's time, at the price of flying those out of view.
  int step_expansion_budget = 15000;
  trajectory::TrajectoryOptimizerParams trajectory;
  trajectory::TrajectoryCheckParams check;
  EscapeParams escape;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// An area of the ground (x, y) the operator gave to a drone: while frontiers with pairs lie
/// over it, the drone's tour covers only those.
struct GroundRegion {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  bool contains(const Vec3& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

/// What a drone may work on; the default is everything. The operator's region and the base
/// node's assignment say where to look first; they stop binding once nothing is left there.
struct TaskScope {
  std::optional<GroundRegion> region;      // operator: frontiers over this region first
  std::optional<std::set<int>> assigned;   // base node: the frontiers of the drone's cells first
  std::set<int> taken;                     // frontiers other drones are visiting: never
  const trajectory::PredictedPaths* neighbours = nullptr;  // the other drones' paths: keep apart
};

struct PlanningTiming {
  double tour_ms = 0.0;
  double refine_ms = 0.0;
  double search_ms = 0.0;    // A* (all attempts)
  double optimise_ms = 0.0;  // B-spline optimisation (all attempts)
  double check_ms = 0.0;
  double total_ms = 0.0;
  int plans = 0;        // trajectories planned (targets tried, in view and relaxed)
  int expansions = 0;   // A* expansions over all of them
};

/// How a trajectory request ended, named once for the logs.
enum class TrajectoryVerdict : std::uint8_t {
  kOk,          // planned and checked
  kNotPlanned,  // no trajectory: the search found no path (plan.status), or no escape point
  kRejected,    // planned, and the check refused it (check.failure)
  kTurnedOff,   // the planner asked is turned off (escape.enabled)
};
inline constexpr std::array<std::pair<std::string_view, TrajectoryVerdict>, 4> kTrajectoryVerdictNames{{
    {"ok", TrajectoryVerdict::kOk},
    {"not_planned", TrajectoryVerdict::kNotPlanned},
    {"rejected", TrajectoryVerdict::kRejected},
    {"turned_off", TrajectoryVerdict::kTurnedOff},
}};

/// A checked trajectory, or why there is none.
struct CheckedTrajectory {
  TrajectoryVerdict verdict = TrajectoryVerdict::kNotPlanned;
  bool ok() const { return verdict == TrajectoryVerdict::kOk; }
  trajectory::TrajectoryPlan plan;
  trajectory::TrajectoryCheck check;
  bool used_unoptimised = false;  // the optimised trajectory failed the check; its initial path passed
  std::string detail;  // why not ok, for the log

  /// Ok when `check` passed, else rejected with its reason.
  void judge() {
    verdict = check.ok() ? TrajectoryVerdict::kOk : TrajectoryVerdict::kRejected;
    detail = check.ok() ? std::string() : "rejected: " + check.reason;
  }
};

struct ExplorationPlan {
  // kNoFrontier: no active frontier with a pair outside `excluded` (detail counts the excluded).
  // kAllTaken: the frontiers left are all being visited by other drones (wait, do not go home).
  enum class Status { kOk, kNoFrontier, kNoReachableTarget, kAllTaken };
  Status status = Status::kNoFrontier;
  int frontier_id = -1;
  exploration::ViewpointPair pair;  // copied: frontier ids and pairs change with the map
  bool reversed = false;            // fly pair.second first
  trajectory::Trajectory trajectory;  // to the entry viewpoint
  std::vector<int> tour;            // frontier ids in tour order (for display)
  std::vector<int> failed_frontiers;
  bool relaxed = false;             // planned without the in-view rule (recovery)
  bool used_unoptimised = false;    // see CheckedTrajectory
  bool in_region = false;           // the target lies in the operator's region for this drone
  bool in_assignment = false;       // the target lies in the drone's assigned cells
  int excluded_left = 0;            // kNoFrontier: active frontiers with pairs that `excluded` held back
  bool unchanged = false;           // the same entry viewpoint as the current one: keep flying
  PlanningTiming timing;
  std::string detail;
  const exploration::Viewpoint& entry() const { return reversed ? pair.second : pair.first; }
  const exploration::Viewpoint& exit() const { return reversed ? pair.first : pair.second; }
};

/// A step's result (planning.csv, the log), named once.
enum class PlanningOutcome : std::uint8_t {
  kOk,
  kUnchanged,          // the target as before: keep flying
  kRelaxed,            // planned without the in-view rule
  kKeptFlight,         // planned, but not taken: the drone kept the flight it was on (the agent's choice)
  kNoFrontier,
  kNoReachableTarget,
  kAllTaken,           // every frontier is another drone's target
};
inline constexpr std::array<std::pair<std::string_view, PlanningOutcome>, 7> kPlanningOutcomeNames{{
    {"ok", PlanningOutcome::kOk},
    {"unchanged", PlanningOutcome::kUnchanged},
    {"relaxed", PlanningOutcome::kRelaxed},
    {"kept_flight", PlanningOutcome::kKeptFlight},
    {"no_frontier", PlanningOutcome::kNoFrontier},
    {"no_reachable_target", PlanningOutcome::kNoReachableTarget},
    {"all_taken", PlanningOutcome::kAllTaken},
}};
PlanningOutcome planningOutcome(const ExplorationPlan& plan);

class ExplorationPlanner {
 public:
  /// `shared_cost_to_go`: another planner's free-space table (trajectory::YawAwareAStar).
  /// `margin` (optional, must outlive the planner): the pose error kept from mapped surfaces
  /// by every search, optimisation and check (trajectory/clearance.h).
  ExplorationPlanner(const exploration::ExplorationMap& map, const PlannerParams& params,
                     std::shared_ptr<const trajectory::FreeSpaceCostToGo> shared_cost_to_go = nullptr,
                     const trajectory::SurfaceMargin* margin = nullptr);
  const trajectory::SurfaceMargin* margin() const { return margin_; }

  /// The next pair to visit and the trajectory to its entry viewpoint, skipping `excluded`.
  /// When the chosen entry viewpoint equals `current_entry` (the one being flown to), no
  /// trajectory is planned and the plan is marked `unchanged`.
  ExplorationPlan planNext(TimePoint now, const trajectory::StartState& start, const std::set<int>& excluded,
                           const std::optional<trajectory::PoseWaypoint>& current_entry = std::nullopt,
                           const TaskScope& scope = {}) const;
  /// A checked trajectory to a pose (the second viewpoint of a pair, the way home).
  CheckedTrajectory planTo(TimePoint now, const trajectory::StartState& start, const trajectory::PoseWaypoint& goal,
                           const trajectory::PlanOptions& options = {}, PlanningTiming* timing = nullptr) const;

  /// True when a search may pass `position` with the full clearance (YawAwareAStar::traversable).
  bool traversable(const Vec3& position) const { return optimizer_.traversable(position); }
  /// True when no search can start at `position` (YawAwareAStar::canStartFrom).
  bool startBlocked(const Vec3& position) const { return !optimizer_.canStartFrom(position); }
  /// The way out of a blocked start (EscapeParams): a straight line, flown with the yaw held, to
  /// the nearest point a search can start from, that never comes closer to a surface than the
  /// start (less the tolerance). !ok when there is none within max_distance_m.
  CheckedTrajectory planEscape(TimePoint now, const trajectory::StartState& start,
                               const trajectory::PredictedPaths* neighbours = nullptr) const;
  /// The check a way out is held to, before and during its flight: the clearance of the
  /// trajectory's start less the tolerance all along (the check measures it there).
  trajectory::TrajectoryCheckParams escapeCheck() const;
  /// A straight climb or descent to `to` with the yaw held (a look-around pair's hop), held to
  /// the full check except the field of view: vertical motion is never in the camera's view.
  CheckedTrajectory planVertical(TimePoint now, const trajectory::StartState& start, const Vec3& to,
                                 const trajectory::PredictedPaths* neighbours = nullptr) const;

  const PlannerParams& params() const { return params_; }
  /// Does the one-time work of the first searches now (TrajectoryOptimizer::prepare): a
  /// mission calls it before it flies, so that planning steps are timed for what they do.
  void prepare() const { optimizer_.prepare(); }
  /// The search's free-space table, for the planners of a mission's other drones.
  const std::shared_ptr<const trajectory::FreeSpaceCostToGo>& costToGo() const { return optimizer_.costToGo(); }

 private:
  const exploration::ExplorationMap& map_;
  PlannerParams params_;
  const trajectory::SurfaceMargin* margin_;
  trajectory::TrajectoryOptimizer optimizer_;
};

}  // namespace parallax::planning
