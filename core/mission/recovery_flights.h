#pragma once
// The flights that get a drone out of a place it cannot plan on from, each tried where the
// normal plan failed:
// - escape: too close to the map for any search to start (planning::EscapeParams), back away;
// - approach: no target reachable under the pose-error margin, but one would be with its way
//   seen just now: fly towards it up to approach_back_s before where the way is too narrow,
//   and see it again from there (once per frontier);
// - narrow passage: with good tracking, the narrow planner's slow, closer way to a target
//   (NarrowPassageParams; one way per frontier);
// - dormant look: before exploration ends, look at the largest dormant frontier in the open
//   (max_open_dormant_cells), which may hide reachable unknown space;
// - waiting for new depth: every frontier left failed, hover while a late answer or another
//   drone's depth may still open a way (max_stranded_s).
// The approach, the narrow passage and the dormant look are for a drone alone: in a fleet the
// others' depth changes the map anyway.
//
// Thread contract: thread-compatible; the agent owns it.

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/mission/agent_workspace.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

class RecoveryFlights {
 public:
  explicit RecoveryFlights(AgentWorkspace& workspace);

  /// When no search can start where the drone is, flies the planner's way out and returns true.
  bool escapeBlockedStart(TimePoint now, const perception::OdometryEstimate& est);
  /// An approach (or, once one was flown, a narrow passage) to a target skipped or failed so
  /// far, except those in `excluded` that never failed; true when on the way.
  bool approachToSeeAgain(TimePoint now, const perception::OdometryEstimate& est, const std::set<int>& excluded);
  /// Flies `fresh` (planned as if every surface were seen just now) up to approach_back_s
  /// before where it is too close under the real margin, or whole when it is not; false when
  /// that gets the drone nowhere.
  bool flyUpToMargin(TimePoint now, const perception::OdometryEstimate& est, const trajectory::Trajectory& fresh,
                     const std::string& why);
  /// Flies to look at the largest dormant frontier in the open not looked at yet; true when on the way.
  bool visitOpenDormantFrontier(TimePoint now, const perception::OdometryEstimate& est);
  /// Every frontier left failed: hover while new depth may still open a way (true), or give up.
  /// `look_around` is tried first, once, when the wait starts (true: a scan was started).
  bool waitForNewDepth(TimePoint now, const perception::OdometryEstimate& est, const std::string& detail,
                       const std::function<bool()>& look_around);
  /// One step of an escape, approach or passage: at its end (or stopped), plan again.
  void step(TimePoint now, const perception::OdometryEstimate& est);
  /// A plan found a target: the escapes and the wait start over.
  void planFound();

 private:
  /// With good tracking, the narrow-passage planner's way to the next target (slow, closer):
  /// true when the drone is on it.
  bool flyNarrowPassage(TimePoint now, const perception::OdometryEstimate& est, const std::set<int>& skip, const std::string& why);
  bool narrowAllowed(const perception::OdometryEstimate& est) const;
  /// `t` checked as it would be flown under the real margin (no field-of-view rule): where it
  /// first comes too close, the surfaces are older than the way needs.
  trajectory::TrajectoryCheck checkUnderMargin(const trajectory::Trajectory& t) const;
  void followNarrow(const trajectory::Trajectory& t);

  AgentWorkspace& ws_;
  int escapes_in_a_row_ = 0;
  std::set<int> approached_;  // frontiers an approach was flown for
  // Frontiers a narrow way was flown to, one way each: a way that brought no pair is not flown
  // again (indoor-9 of the sweep flew the same 0 m narrow way 742 times).
  std::set<int> narrow_flown_;
  std::vector<Vec3> dormant_visited_;  // dormant frontiers in the open looked at (their means)
  std::optional<TimePoint> stranded_since_;
  std::uint64_t stranded_depth_ = 0;  // the map's depth integrations when the wait began
};

}  // namespace parallax::mission
