#include "core/mission/agent_workspace.h"

#include <cstdio>

namespace parallax::mission {

AgentWorkspace::AgentWorkspace(VehicleLink& link, exploration::ExplorationMap& map_in, const AgentParams& params_in,
                               std::shared_ptr<const trajectory::FreeSpaceCostToGo> planning_tables)
    : params(params_in), map(map_in),
      margin(map_in.map(), params_in.pose_margin),
      planner(map_in, params_in.planner, std::move(planning_tables), params_in.pose_margin.enabled ? &margin : nullptr),
      narrow_planner(map_in, narrowPlannerParams(params_in), planner.costToGo(), params_in.pose_margin.enabled ? &margin : nullptr),
      flight(link, params_in.controller),
      arrival{params_in.capture_position_tolerance_m, params_in.capture_yaw_tolerance_rad, params_in.capture_speed_tolerance_mps,
              params_in.capture_timeout_s},
      frontier_counts({.max_failures_per_frontier = params_in.max_failures_per_frontier,
                       .max_pairs_per_frontier = params_in.max_pairs_per_frontier,
                       .revisit_radius_m = params_in.revisit_radius_m,
                       .revisit_max_normal_angle_deg = params_in.revisit_max_normal_angle_deg}) {
  validateParams(params);
}

void AgentWorkspace::note(TimePoint now, const std::string& text) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "[%8.2f s] ", toSeconds(now));
  record.log.push_back(stamp + text);
}

void AgentWorkspace::end(TimePoint now, EndReason reason, const std::string& detail) {
  if (record.end_reason != EndReason::kNone && !overridesEnd(reason)) return;
  record.end_reason = reason;
  record.end_detail = detail;
  note(now, "end: " + std::string(enumName<EndReason>(reason, kEndReasonNames)) + ": " + detail);
}

trajectory::PlanOptions AgentWorkspace::options(trajectory::PlanOptions base) const {
  base.neighbours = &neighbours;
  return base;
}

void AgentWorkspace::setTarget(const planning::ExplorationPlan& plan, bool narrow) {
  target.plan = plan;
  target.narrow = narrow;
  if (const exploration::Frontier* f = map.frontiers().find(plan.frontier_id)) {
    target.place = exploration::FrontierPlace{f->mean, f->normal};
  } else {
    target.place.reset();
  }
}

std::string describeTrajectory(const trajectory::Trajectory& t, bool unoptimised) {
  const trajectory::TrajectoryStats s = t.stats();
  char text[120];
  std::snprintf(text, sizeof text, "%.1f s, %.2f m, %.2f rad of yaw%s", s.duration_s, s.length_m, s.yaw_travel_rad,
                unoptimised ? " (unoptimised path)" : "");
  return text;
}

}  // namespace parallax::mission
