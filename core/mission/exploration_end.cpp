#include "core/mission/exploration_end.h"

#include <cstdio>

namespace parallax::mission {

ExplorationEnd judgeExplorationEnd(const planning::FrontiersLeft& left, const exploration::FrontierStructure& frontiers,
                                   const std::set<int>& excluded, const EndCriteria& criteria) {
  char text[320];
  if (left.unreachable + left.given_up == 0 && left.largest_dormant_open_cells > criteria.max_open_dormant_cells &&
      criteria.max_open_dormant_cells > 0) {
    std::snprintf(text, sizeof text,
                  "%d dormant frontiers with %d cells where a drone could be (the largest %d): unknown space a drone could reach "
                  "may lie behind them, seen through a gap no plan passed",
                  left.dormant_open, left.dormant_open_cells, left.largest_dormant_open_cells);
    return {EndReason::kFrontiersLeft, text};
  }
  if (left.unreachable + left.given_up == 0) {
    std::snprintf(text, sizeof text, "no frontier left (%d dormant: no pair can reconstruct them)", left.dormant);
    return {EndReason::kExplored, text};
  }
  // Reachable space may still be unknown behind these: the mission says so, and where.
  std::snprintf(text, sizeof text,
                "%d frontiers (%d cells) left that no trajectory reaches under the %.2f m clearance%s, %d (%d cells) left after "
                "%d pairs each did not clear them, %d dormant",
                left.unreachable, left.unreachable_cells, criteria.min_clearance_m,
                criteria.pose_margin ? " and the pose-error margin" : "", left.given_up, left.given_up_cells,
                criteria.max_pairs_per_frontier, left.dormant);
  std::string detail = text;
  int listed = 0;
  for (const exploration::Frontier* f : frontiers.active()) {
    if (!excluded.contains(f->id) || listed == 5) continue;
    char where[160];
    std::snprintf(where, sizeof where, "; frontier %d at (%.2f, %.2f, %.2f)", f->id, f->mean.x(), f->mean.y(), f->mean.z());
    detail += where;
    if (!f->pairs.empty()) {
      const Vec3& v = f->pairs.front().first.position;
      std::snprintf(where, sizeof where, " seen from (%.2f, %.2f, %.2f)", v.x(), v.y(), v.z());
      detail += where;
    }
    ++listed;
  }
  return {EndReason::kFrontiersLeft, detail};
}

}  // namespace parallax::mission
