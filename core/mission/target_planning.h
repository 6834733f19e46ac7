#pragma once
// One planning step of a drone's mission and what it does with the answer: the planner's next
// target (ExplorationPlanner::planNext, with the frontier structure's lattice pass before it
// gives up), and then
// - a target: fly to its pair's first viewpoint; a relaxed replan (no in-view path) may not
//   take the drone back to a target it left in flight;
// - none reachable: count the targets' failures (given up at once when a retry would solve the
//   same problem), try an approach, or hover and retry;
// - all taken by other drones: wait for work;
// - no frontier left: the recoveries before the end (an approach, a dormant look, waiting for
//   new depth), then judge the end (ExplorationEnd) and fly home.
//
// Thread contract: thread-compatible; the agent owns it.

#include <functional>
#include <optional>
#include <set>
#include <string_view>

#include "core/mission/agent_workspace.h"
#include "core/mission/recovery_flights.h"
#include "core/mission/return_flight.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

class TargetPlanning {
 public:
  /// Starts a look-around scan here (false when one was flown at this place).
  using LookAround = std::function<bool(TimePoint, const perception::OdometryEstimate&, std::string_view why)>;
  TargetPlanning(AgentWorkspace& workspace, RecoveryFlights& recoveries, ReturnFlight& returning, LookAround look_around);

  /// Plans from where `est` is (on the way to the target's first viewpoint: keeping it unless
  /// a better one is found) and acts on the answer.
  void planNext(TimePoint now, const perception::OdometryEstimate& est);
  /// The map was rebuilt: a failed step's problem is not the same any more.
  void forgetFailedStep() { last_failed_step_.reset(); }

 private:
  planning::ExplorationPlan planWithLatticePass(TimePoint now, const perception::OdometryEstimate& est, const std::set<int>& excluded,
                                                const std::optional<trajectory::PoseWaypoint>& flying_to);
  /// A target found: its pair next, unless the rule against switching back keeps the flight.
  void adopt(TimePoint now, const planning::ExplorationPlan& plan, bool flying);
  void noFrontierLeft(TimePoint now, const perception::OdometryEstimate& est, const planning::ExplorationPlan& plan);
  /// A step that found no reachable target: its targets' failures, given up at once when a
  /// retry would solve the same problem.
  void countFailedStep(const planning::ExplorationPlan& plan, const perception::OdometryEstimate& est);
  /// No frontier left to try: what is left, and whether that means reachable space is unknown.
  void endExploration(TimePoint now);

  AgentWorkspace& ws_;
  RecoveryFlights& recoveries_;
  ReturnFlight& returning_;
  LookAround look_around_;
  bool waiting_for_work_ = false;
  // The last step that found no reachable target: its map and start. The same problem again
  // (no new depth, the drone where it was) would fail the same way.
  struct FailedStep {
    std::uint64_t depth = 0;
    Vec3 start = Vec3::Zero();
  };
  std::optional<FailedStep> last_failed_step_;
};

}  // namespace parallax::mission
