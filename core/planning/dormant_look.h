#pragma once
// Before a drone's exploration ends: the largest dormant frontier in the open, which it flies
// to look at. A dormant frontier no pair can reconstruct may still be unknown space a drone
// could reach, seen through a gap (a doorway) whose pairs are out of reach from where the
// drone saw it: its cells where a drone could be (free with the planner's clearance) say so.
//
// Thread contract: pure functions of the map they read.

#include <optional>
#include <vector>

#include "core/exploration/exploration_map.h"
#include "core/planning/exploration_planner.h"
#include "core/planning/frontier_bookkeeping.h"
#include "core/trajectory/clearance.h"

namespace parallax::planning {

struct DormantLook {
  int frontier_id = -1;
  Vec3 mean = Vec3::Zero();     // the frontier's, which marks it looked at
  std::size_t open_cells = 0;   // its cells where a drone could be
  std::optional<double> yaw;    // facing its unknown side (nullopt: a horizontal normal is undefined)
  std::vector<Vec3> goals;      // where to look from, nearest first (at most three)
};

/// The dormant frontier with the most open cells, above `min_open_cells`, whose mean is not
/// within `looked_radius_m` of one in `looked_at`; nullopt when there is none. The places to
/// look from are on the frontier's known side, 0.5-2 m from its open cells' centre, where
/// `place_planner` (the narrow planner: the way may be narrow, the place need not be) may pass.
std::optional<DormantLook> chooseDormantLook(const exploration::ExplorationMap& map, const trajectory::SurfaceMargin* margin,
                                             double min_clearance_m, int min_open_cells, const std::vector<Vec3>& looked_at,
                                             double looked_radius_m, const ExplorationPlanner& place_planner);

}  // namespace parallax::planning
