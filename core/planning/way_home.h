#pragma once
// The way back to the take-off spot at the end of a mission.
//
// Home at the flight height first; when the checks reject every way there (a corner the
// optimiser cuts, a margin missed by centimetres), the points around it within the return
// radius: the drone lands beside its take-off spot rather than hover forever. Each goal is
// tried in view, then without the in-view rule, then along the search path itself (which
// hugs the path's clearance where smoothing cut a corner). Where a narrow way led the drone
// (a pocket entered at less clearance), the way home may be as narrow: the narrow planner's
// way, flown slowly, beats hovering until the operator takes over.
//
// Thread contract: pure functions of the planners' map.

#include <string>
#include <vector>

#include "core/planning/exploration_planner.h"

namespace parallax::planning {

/// The take-off spot at `height`, then 8 points at half `radius_m` and 8 at `radius_m` around it.
std::vector<Vec3> homeGoals(const Vec3& home, double height, double radius_m);

struct WayHome {
  CheckedTrajectory way;       // ok: the way to fly; else the last attempt's failure
  std::size_t goal = 0;        // which of the goals it reaches (0: the take-off spot itself)
  bool relaxed = false;        // planned without the in-view rule
  bool narrow = false;         // by the narrow planner: held to its check, flown slowly
  std::string home_detail;     // why the way to the take-off spot itself failed
  bool blockedByDrone() const { return !way.ok() && way.check.conflict_uav >= 0; }
};

/// The first goal (in order) a way reaches from `start`, with `yaw` free at arrival; the
/// narrow planner is tried (when given) only after every normal way failed, and not when
/// another drone is in the way (it moves on: wait for it).
WayHome planWayHome(TimePoint now, const trajectory::StartState& start, const std::vector<Vec3>& goals, double yaw,
                    const ExplorationPlanner& planner, const ExplorationPlanner* narrow_planner,
                    const trajectory::PredictedPaths* neighbours);

}  // namespace parallax::planning
