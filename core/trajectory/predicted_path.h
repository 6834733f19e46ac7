#pragma once
// Where another drone will be: its shared trajectory, and where it rests before and after it.
// The fleet's trajectories are shared through the base node (or the simulated channel of the
// distributed baseline); the optimiser keeps away from them and the checks enforce the
// minimum separation (RACER's swarm avoidance, on the same B-splines).

#include <vector>

#include "core/common/pose.h"
#include "core/common/time.h"
#include "core/trajectory/trajectory.h"

namespace parallax::trajectory {

struct PredictedPath {
  int uav = -1;
  Trajectory trajectory;            // may be empty: the drone hovers at rest_position
  Vec3 rest_position = Vec3::Zero();  // where it is now (before the trajectory, or without one)
  TimePoint since{};                  // when the drone committed to this path (a plan or a hover)

  Vec3 positionAt(TimePoint t) const {
    if (trajectory.empty() || t < trajectory.start()) return rest_position;
    return trajectory.at(t).position;  // clamped: after the end it rests at the end point
  }
};

using PredictedPaths = std::vector<PredictedPath>;

/// Of two drones' paths, the one committed to first (ties: the lower id) has the right of way:
/// the later was planned around it and yields when they conflict.
inline bool committedBefore(const PredictedPath& a, const PredictedPath& b) {
  return a.since < b.since || (a.since == b.since && a.uav < b.uav);
}

}  // namespace parallax::trajectory
