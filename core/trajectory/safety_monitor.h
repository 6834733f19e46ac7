#pragma once
// The in-flight safety check: at a fixed rate, the rest of the trajectory being flown is
// checked against the map, the ESDF (with the pose-error margin) and the other drones' paths.
// The planning margin to unknown space is not a hazard by itself and is not checked (on
// shifted samples it would stop trajectories the pre-flight check accepted on the same map),
// nor are the dynamic limits or the field of view, which the trajectory passed when planned.
//
// Right of way between drones: against paths committed before this drone's (earlier `since`,
// ties to the lower id) the whole rest is checked; against later ones only the next
// `yield_horizon_s`, because a later path was planned around this one and its drone yields.
// Without that rule two drones 1.25 m apart stopped each other's every new plan at 10 Hz
// for 500 s (the three-drone room test).
//
// Thread contract: thread-compatible; reads the map the mission thread writes.

#include "core/common/time.h"
#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"
#include "core/trajectory/clearance.h"
#include "core/trajectory/predicted_path.h"
#include "core/trajectory/trajectory.h"
#include "core/trajectory/trajectory_check.h"

namespace parallax::trajectory {

class SafetyMonitor {
 public:
  /// `rate_hz`: checks per second; `yield_horizon_s`: how far ahead a later path's conflict
  /// stops this drone.
  SafetyMonitor(const map::OccupancyMap& map, const map::Esdf& esdf, const DynamicLimits& limits, double rate_hz,
                double yield_horizon_s);

  /// True when a check is due at `now`; the next one is then a period later.
  bool due(TimePoint now);

  /// The rest of `flight` from `now`, flown by drone `own` (its uav and since), held to
  /// `params` (the check the trajectory was accepted with).
  TrajectoryCheck checkRest(TimePoint now, const Trajectory& flight, const PredictedPath& own, const PredictedPaths& neighbours,
                            const TrajectoryCheckParams& params, const SurfaceMargin* margin) const;

 private:
  const map::OccupancyMap& map_;
  const map::Esdf& esdf_;
  DynamicLimits limits_;
  Duration period_;
  double yield_horizon_s_;
  TimePoint next_check_{};
};

}  // namespace parallax::trajectory
