#include "core/planning/way_home.h"

#include <cmath>
#include <numbers>

namespace parallax::planning {

std::vector<Vec3> homeGoals(const Vec3& home, double height, double radius_m) {
  std::vector<Vec3> goals{Vec3(home.x(), home.y(), height)};
  for (const double r : {0.5 * radius_m, radius_m})
    for (int k = 0; k < 8; ++k)
      goals.push_back(goals.front() + r * Vec3(std::cos(k * std::numbers::pi / 4), std::sin(k * std::numbers::pi / 4), 0.0));
  return goals;
}

WayHome planWayHome(TimePoint now, const trajectory::StartState& start, const std::vector<Vec3>& goals, double yaw,
                    const ExplorationPlanner& planner, const ExplorationPlanner* narrow_planner,
                    const trajectory::PredictedPaths* neighbours) {
  WayHome home;
  CheckedTrajectory& t = home.way;
  for (std::size_t g = 0; g < goals.size(); ++g) {
    const trajectory::PoseWaypoint goal{goals[g], yaw};
    t = planner.planTo(now, start, goal, {.free_goal_yaw = true, .neighbours = neighbours});
    if (!t.ok()) {
      t = planner.planTo(now, start, goal, {.free_goal_yaw = true, .relax_heading = true, .neighbours = neighbours});
      // Smoothing cut a corner: follow the search path itself, the in-view one first (it may
      // keep the closer margin to unknown space), then the relaxed one.
      for (const bool relax : {false, true}) {
        if (t.ok() || t.check.conflict_uav >= 0) break;
        t = planner.planTo(now, start, goal,
                           {.free_goal_yaw = true, .relax_heading = relax, .neighbours = neighbours, .follow_search_path = true});
      }
      home.relaxed = t.ok();
    }
    if (t.ok()) {
      home.goal = g;
      return home;
    }
    if (g == 0) home.home_detail = t.detail;
    if (t.check.conflict_uav >= 0) return home;  // another drone in the way: the caller waits for it
  }
  if (!narrow_planner) return home;
  for (std::size_t g = 0; g < goals.size(); ++g) {
    CheckedTrajectory narrow =
        narrow_planner->planTo(now, start, {goals[g], yaw}, {.free_goal_yaw = true, .relax_heading = true, .neighbours = neighbours});
    if (!narrow.ok()) continue;
    home.way = std::move(narrow);
    home.goal = g;
    home.narrow = true;
    return home;
  }
  return home;
}

}  // namespace parallax::planning
