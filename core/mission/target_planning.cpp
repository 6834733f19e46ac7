#include "core/mission/target_planning.h"

#include <cstdio>

#include "core/common/stopwatch.h"
#include "core/mission/exploration_end.h"

namespace parallax::mission {

using Status = planning::ExplorationPlan::Status;

TargetPlanning::TargetPlanning(AgentWorkspace& workspace, RecoveryFlights& recoveries, ReturnFlight& returning, LookAround look_around)
    : ws_(workspace), recoveries_(recoveries), returning_(returning), look_around_(std::move(look_around)) {}

void TargetPlanning::planNext(TimePoint now, const perception::OdometryEstimate& est) {
  const planning::ExplorationPlan& current = ws_.target.plan;
  std::optional<trajectory::PoseWaypoint> flying_to;
  if (ws_.status.task == AgentTask::kToFirst && ws_.flight.onTrajectory()) {
    flying_to = trajectory::PoseWaypoint{current.entry().position, current.entry().yaw_rad};
  }
  if (!flying_to && recoveries_.escapeBlockedStart(now, est)) {
    ws_.status.task = AgentTask::kEscape;
    ws_.replan.need_plan = false;
    return;
  }
  const std::set<int> excluded = ws_.frontier_counts.excluded(ws_.map.frontiers());
  const planning::ExplorationPlan plan = planWithLatticePass(now, est, excluded, flying_to);
  ws_.record.planning.push_back({toSeconds(now), plan.timing, planning::planningOutcome(plan), plan.frontier_id});
  ReplanTriggers& replan = ws_.replan;
  replan.need_plan = false;
  replan.target_changed = false;
  replan.map_changed = false;
  replan.plan_time = now;
  if (plan.status != Status::kAllTaken) waiting_for_work_ = false;
  if (plan.status == Status::kOk) recoveries_.planFound();
  switch (plan.status) {
    case Status::kOk:
      if (!plan.unchanged) adopt(now, plan, flying_to.has_value());  // depth arrives only at pairs: a periodic replan mostly confirms the target
      break;
    case Status::kNoFrontier: noFrontierLeft(now, est, plan); break;
    case Status::kAllTaken:
      if (!waiting_for_work_) ws_.note(now, "waiting for work: " + plan.detail);
      waiting_for_work_ = true;
      if (!flying_to) {
        ws_.flight.hover(est);
        ws_.status.task = AgentTask::kNone;
      }
      replan.planAt(now + fromSeconds(ws_.params.wait_for_work_s));
      break;
    case Status::kNoReachableTarget:
      countFailedStep(plan, est);
      if (flying_to) {  // a replan found nothing: the checked flight to the current target stands
        ws_.note(now, "replanning found no reachable target (" + plan.detail + "); keeping the current one");
        break;
      }
      if (recoveries_.approachToSeeAgain(now, est, excluded)) break;
      ws_.note(now, "no reachable target (" + plan.detail + "); hovering");
      ws_.flight.hover(est);
      ws_.taskDone(now + fromSeconds(ws_.params.retry_delay_s));
      break;
  }
}

void TargetPlanning::adopt(TimePoint now, const planning::ExplorationPlan& plan, bool flying) {
  CurrentTarget& target = ws_.target;
  const int current_id = target.plan.frontier_id;
  if (flying && plan.frontier_id != current_id) {
    // A relaxed plan goes to the head of the tour; when the way to it keeps failing in view,
    // the drone would switch between it and a target it reaches in view at every new image
    // (measured: industrial 3 for 180 s, until a relaxed hop hit a wall). So a relaxed
    // replan may not take the drone back to a target it left in flight; the flight stands.
    if (plan.relaxed && target.left_in_flight.contains(plan.frontier_id)) {
      if (target.kept_flight_noted != ws_.flight.since()) {
        ws_.note(now, "no in-view path to any target; not switching back to frontier " + std::to_string(plan.frontier_id) +
                          " without the in-view rule");
        target.kept_flight_noted = ws_.flight.since();
      }
      ws_.record.planning.back().outcome = planning::PlanningOutcome::kKeptFlight;  // planned, but not taken
      return;
    }
    target.left_in_flight.insert(current_id);
  }
  if (plan.frontier_id != current_id) {
    char text[160];
    std::snprintf(text, sizeof text, "target frontier %d (%s pair): viewpoint (%.2f, %.2f, %.2f) yaw %.2f; ", plan.frontier_id,
                  std::string(enumName<exploration::SamplingMode>(plan.pair.sampled_by, exploration::kSamplingModeNames)).c_str(),
                  plan.entry().position.x(), plan.entry().position.y(), plan.entry().position.z(), plan.entry().yaw_rad);
    ws_.note(now, text + describeTrajectory(plan.trajectory, plan.used_unoptimised));
  }
  if (plan.relaxed) {
    ++ws_.record.relaxed_hops;
    ws_.note(now, "no in-view path to any target: planned without the in-view rule");
  }
  ws_.setTarget(plan, false);
  ws_.flight.follow(plan.trajectory);
  ws_.status.task = AgentTask::kToFirst;
  for (int id : plan.failed_frontiers) ws_.frontier_counts.countFailure(id);
}

void TargetPlanning::noFrontierLeft(TimePoint now, const perception::OdometryEstimate& est, const planning::ExplorationPlan& plan) {
  // Only frontiers still active count: the excluded set keeps the ids of frontiers long gone.
  if (plan.excluded_left > 0 && recoveries_.approachToSeeAgain(now, est, {})) return;
  if (recoveries_.visitOpenDormantFrontier(now, est)) return;
  const auto look_around = [&] { return look_around_(now, est, "before giving up (" + plan.detail + ")"); };
  if (plan.excluded_left > 0 && recoveries_.waitForNewDepth(now, est, plan.detail, look_around)) return;
  ws_.record.exploration_finished = true;
  ws_.record.exploration_time_s = toSeconds(now - ws_.home.take_off);
  ws_.note(now, plan.detail.empty() ? "no frontier left: exploration finished"
                                    : "no reachable frontier left (" + plan.detail + "): exploration finished");
  endExploration(now);
  returning_.start(now, est);
}

planning::ExplorationPlan TargetPlanning::planWithLatticePass(TimePoint now, const perception::OdometryEstimate& est,
                                                              const std::set<int>& excluded,
                                                              const std::optional<trajectory::PoseWaypoint>& flying_to) {
  planning::TaskScope scope = ws_.scope;
  scope.neighbours = &ws_.neighbours;
  planning::ExplorationPlan plan = ws_.planner.planNext(now, ws_.flight.startState(now, est), excluded, flying_to, scope);
  if (plan.status != Status::kNoFrontier) return plan;
  // Before exploration ends, the frontiers no line or ring pair could reconstruct get a second
  // chance on the sampler's lattice; the step's time includes the pass and the first attempt.
  const auto t_pass = SteadyClock::now();
  const exploration::FrontierUpdateStats pass = ws_.map.frontiers().reviveByLattice();
  if (pass.lattice_revived == 0) return plan;
  ws_.note(now, std::to_string(pass.lattice_revived) + " frontiers without a pair got lattice pairs (of " +
                    std::to_string(pass.lattice_revived + pass.dormant) + " dormant)");
  const double spent_ms = plan.timing.total_ms + msSince(t_pass);
  plan = ws_.planner.planNext(now, ws_.flight.startState(now, est), excluded, flying_to, scope);
  plan.timing.total_ms += spent_ms;
  return plan;
}

void TargetPlanning::countFailedStep(const planning::ExplorationPlan& plan, const perception::OdometryEstimate& est) {
  // Planning is deterministic: the same map and nearly the same start fail the same targets
  // again. So a drone alone gives them up at once, instead of searching again, when it is at
  // rest (a retry would start where it is) or where its last failed step started. In a fleet
  // the other drones' paths change between attempts.
  const AgentParams& p = ws_.params;
  const FailedStep step{ws_.map.depthIntegrations(), est.position_W};
  const bool at_rest = est.velocity_W.norm() < p.capture_speed_tolerance_mps;
  const bool same_start = last_failed_step_ && last_failed_step_->depth == step.depth &&
                          (last_failed_step_->start - step.start).norm() < p.retry_min_move_m;
  const bool same_problem = p.retry_min_move_m > 0.0 && ws_.neighbours.empty() && (at_rest || same_start);
  last_failed_step_ = step;
  for (int id : plan.failed_frontiers) {
    if (same_problem) ws_.frontier_counts.giveUp(id);
    else ws_.frontier_counts.countFailure(id);
  }
  ++ws_.record.plan_failures;
}

void TargetPlanning::endExploration(TimePoint now) {
  const AgentParams& p = ws_.params;
  ws_.record.frontiers_left = ws_.frontier_counts.left(ws_.map, ws_.planner.margin(), p.planner.check.min_clearance_m);
  const ExplorationEnd judged =
      judgeExplorationEnd(ws_.record.frontiers_left, ws_.map.frontiers(), ws_.frontier_counts.excluded(ws_.map.frontiers()),
                          {.max_open_dormant_cells = p.max_open_dormant_cells,
                           .min_clearance_m = p.planner.check.min_clearance_m,
                           .pose_margin = p.pose_margin.enabled,
                           .max_pairs_per_frontier = p.max_pairs_per_frontier});
  ws_.end(now, judged.reason, judged.detail);
}

}  // namespace parallax::mission
