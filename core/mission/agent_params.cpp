#include "core/mission/agent_params.h"

#include <algorithm>

namespace parallax::mission {

void AgentParams::visit(ParamVisitor& v) {
  v.value("capture_position_tolerance_m", capture_position_tolerance_m, ParamRange::positive());
  v.value("capture_yaw_tolerance_rad", capture_yaw_tolerance_rad, ParamRange::positive());
  v.value("capture_speed_tolerance_mps", capture_speed_tolerance_mps, ParamRange::positive());
  v.value("capture_timeout_s", capture_timeout_s, ParamRange::positive());
  v.value("initial_pair_min_height_m", initial_pair_min_height_m, ParamRange::nonNegative());
  v.value("traversed_radius_m", traversed_radius_m, ParamRange::nonNegative());
  v.value("body_clearance_radius_m", body_clearance_radius_m, ParamRange::nonNegative());
  v.value("body_mark_spacing_m", body_mark_spacing_m, ParamRange::positive());
  v.value("body_solid_radius_m", body_solid_radius_m, ParamRange::nonNegative());
  v.value("rebuild_map_on_loop_closure", rebuild_map_on_loop_closure);
  v.value("replan_period_s", replan_period_s, ParamRange::positive());
  v.value("safety_check_rate_hz", safety_check_rate_hz, ParamRange::between(10.0, 200.0)); // the issue: at least 10 Hz
  v.value("separation_yield_horizon_s", separation_yield_horizon_s, ParamRange::between(0.5, 60.0));
  v.value("max_failures_per_frontier", max_failures_per_frontier, ParamRange::between(1, 100));
  v.value("max_pairs_per_frontier", max_pairs_per_frontier, ParamRange::between(1, 100));
  v.value("revisit_radius_m", revisit_radius_m, ParamRange::between(0.0, 5.0));
  v.value("revisit_max_normal_angle_deg", revisit_max_normal_angle_deg, ParamRange::between(0.0, 180.0));
  v.value("max_escapes_in_a_row", max_escapes_in_a_row, ParamRange::between(0, 100));
  v.value("retry_delay_s", retry_delay_s, ParamRange::positive());
  v.value("retry_min_move_m", retry_min_move_m, ParamRange::nonNegative());
  v.value("max_return_attempts", max_return_attempts, ParamRange::between(1, 100));
  v.value("max_return_waits", max_return_waits, ParamRange::between(0, 100000));
  v.value("return_goal_radius_m", return_goal_radius_m, ParamRange::nonNegative());
  v.value("wait_for_work_s", wait_for_work_s, ParamRange::positive());
  v.value("max_stranded_s", max_stranded_s, ParamRange::nonNegative());
  v.value("approach_back_s", approach_back_s, ParamRange::between(0.0, 60.0));
  v.value("retrace_step_m", retrace_step_m, ParamRange::between(0.0, 100.0));
  v.value("max_open_dormant_cells", max_open_dormant_cells, ParamRange::between(0, 1000000));
  v.value("blind_turn_after_s", blind_turn_after_s, ParamRange::positive());
  v.value("max_blind_wait_s", max_blind_wait_s);
  v.value("periodic_pair_spacing_m", periodic_pair_spacing_m, ParamRange::nonNegative());
  v.value("depth_for_both_views", depth_for_both_views);
  v.value("still_timeout_s", still_timeout_s, ParamRange::between(0.1, 60.0));
  visitGroup(v, "look_around", look_around);
  visitGroup(v, "pose_margin", pose_margin);
  visitGroup(v, "narrow_passage", narrow_passage);
  visitGroup(v, "controller", controller);
  visitGroup(v, "planner", planner);
}

void AgentParams::validate() const {
  checkRange("max_blind_wait_s", max_blind_wait_s, 3.0 * blind_turn_after_s, 3600.0);
  validateGroup("look_around", look_around);
  validateGroup("pose_margin", pose_margin);
  validateGroup("narrow_passage", narrow_passage);
  validateGroup("controller", controller);
  validateGroup("planner", planner);
}

void NarrowPassageParams::visit(ParamVisitor& v) {
  v.value("enabled", enabled);
  v.value("max_speed_mps", max_speed_mps, ParamRange::between(0.05, 1.0));
  v.value("clearance_reduction_m", clearance_reduction_m, ParamRange::between(0.0, 0.15));
  v.value("max_length_m", max_length_m, ParamRange::between(0.1, 100.0));
}

void NarrowPassageParams::validate() const {}

planning::PlannerParams narrowPlannerParams(const AgentParams& agent) {
  planning::PlannerParams p = agent.planner;
  const NarrowPassageParams& n = agent.narrow_passage;
  p.trajectory.astar.clearance_m = std::max(p.trajectory.astar.start_clearance_m, p.trajectory.astar.clearance_m - n.clearance_reduction_m);
  p.trajectory.clearance_m -= n.clearance_reduction_m;
  p.check.min_clearance_m = std::max(p.check.start_relief_floor_m, p.check.min_clearance_m - n.clearance_reduction_m);
  p.trajectory.limits.max_velocity_mps = std::min(p.trajectory.limits.max_velocity_mps, n.max_speed_mps);
  p.trajectory.limits.max_vertical_velocity_mps = std::min(p.trajectory.limits.max_vertical_velocity_mps, n.max_speed_mps);
  return p;
}

}  // namespace parallax::mission
