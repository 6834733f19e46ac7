#include "core/mission/pair_visit.h"

#include <cstdio>

namespace parallax::mission {

PairVisit::PairVisit(AgentWorkspace& workspace, AgentMapping& mapping) : ws_(workspace), mapping_(mapping) {}

void PairVisit::arrivedAtFirst(TimePoint now) {
  ws_.capture.captureFrom(now);
  ws_.status.task = AgentTask::kCaptureFirst;
  ws_.target.left_in_flight.clear();
}

void PairVisit::step(TimePoint now, const perception::OdometryEstimate& est) {
  Flight& flight = ws_.flight;
  switch (ws_.status.task) {
    case AgentTask::kToFirst:
      if (flight.following() && flight.arrived(now, est, ws_.arrival)) arrivedAtFirst(now);
      break;
    case AgentTask::kCaptureFirst: captureFirst(now, est); break;
    case AgentTask::kToSecond:
      if (ws_.replan.need_plan) {  // stopped by the safety monitor: a new way to the same viewpoint
        const Hop hop = planHop(now, est);
        ws_.replan.need_plan = false;
        if (!hop.way.ok()) {
          failFrontier(ws_.target.plan.frontier_id, now, "lost the way to the second viewpoint: " + hop.way.detail);
          break;
        }
        follow(hop);
      }
      if (flight.following() && flight.arrived(now, est, ws_.arrival)) {
        ws_.capture.captureFrom(now);
        ws_.status.task = AgentTask::kCaptureSecond;
      }
      break;
    case AgentTask::kCaptureSecond:
      if (!ws_.capture.ready()) break;
      mapping_.send(now, *first_view_, *ws_.capture.take(), perception::PairKind::kViewpointPair);
      ++ws_.record.pairs_completed;
      ws_.note(now, "pair completed at frontier " + std::to_string(ws_.target.plan.frontier_id));
      countVisit(now);
      first_view_.reset();
      ws_.target.narrow = false;
      ws_.taskDone(now);
      break;
    default: break;
  }
}

void PairVisit::captureFirst(TimePoint now, const perception::OdometryEstimate& est) {
  if (!ws_.capture.ready()) return;
  first_view_ = ws_.capture.take();
  const planning::ExplorationPlan& target = ws_.target.plan;
  if (target.pair.single) {
    mapping_.send(now, *first_view_, *first_view_, perception::PairKind::kSingleView);
    ++ws_.record.pairs_completed;
    // With estimated depth a single view brings none (the none ablation's depth comes from
    // the periodic pairs): counted, the drone moves on instead of capturing it forever.
    countVisit(now);
    ws_.status.task = AgentTask::kNone;
    ws_.replan.need_plan = true;
    return;
  }
  const Hop hop = planHop(now, est);
  const planning::CheckedTrajectory& t = hop.way;
  if (!t.ok()) {
    char text[200];
    std::snprintf(text, sizeof text, "no way to the second viewpoint of a %s pair (baseline %.2f m, yaw %.2f -> %.2f): %s",
                  target.pair.sampled_by == exploration::SamplingMode::kLine ? "line" : "uniform",
                  (target.exit().position - target.entry().position).norm(), target.entry().yaw_rad, target.exit().yaw_rad,
                  t.detail.c_str());
    ws_.map.frontiers().removePair(target.frontier_id, target.pair);  // the other pairs remain
    failFrontier(target.frontier_id, now, text);
    return;
  }
  ws_.note(now, std::string(hop.narrow ? "hop (narrow): " : "hop: ") + describeTrajectory(t.plan.trajectory, t.used_unoptimised));
  follow(hop);
  ws_.status.task = AgentTask::kToSecond;
}

PairVisit::Hop PairVisit::planHop(TimePoint now, const perception::OdometryEstimate& est) {
  const planning::ExplorationPlan& target = ws_.target.plan;
  const trajectory::PoseWaypoint exit{target.exit().position, target.exit().yaw_rad};
  const trajectory::StartState start = ws_.flight.startState(now, est);
  planning::CheckedTrajectory t = ws_.planner.planTo(now, start, exit, ws_.options());
  if (t.ok()) return {t};
  // The hop between the two views of a uniform pair is sideways to both: in narrow known space
  // no in-view path may exist. The short hop through known free space is then planned without
  // the in-view rule in the search (the joint optimisation still pulls the yaw to the flight
  // direction); it is logged and counted, and the FoV metric shows its cost.
  t = ws_.planner.planTo(now, start, exit, ws_.options({.relax_heading = true}));
  if (t.ok()) {
    ++ws_.record.relaxed_hops;
    ws_.note(now, "hop to the second viewpoint planned without the in-view rule");
    return {t};
  }
  if (!ws_.target.narrow) return {t};
  // Where a narrow way led, the hop is as narrow.
  const planning::CheckedTrajectory narrow = ws_.narrow_planner.planTo(now, start, exit, ws_.options({.relax_heading = true}));
  if (!narrow.ok()) return {t};
  return {narrow, true};
}

void PairVisit::follow(const Hop& hop) {
  // A narrow hop: the safety monitor holds it to the check it passed.
  ws_.flight.follow(hop.way.plan.trajectory, hop.narrow ? std::optional(ws_.narrow_planner.params().check) : std::nullopt);
}

void PairVisit::failFrontier(int id, TimePoint now, const std::string& why) {
  ++ws_.record.plan_failures;
  ws_.target.narrow = false;
  ws_.frontier_counts.countFailure(id);
  ws_.note(now, why);
  ws_.taskDone(now + fromSeconds(ws_.params.retry_delay_s));
}

void PairVisit::countVisit(TimePoint now) {
  const std::optional<exploration::FrontierPlace>& place = ws_.target.place;
  const int id = ws_.target.plan.frontier_id;
  const planning::FrontierBookkeeping::Visit v = ws_.frontier_counts.countVisit(id, place);
  const int max_pairs = ws_.params.max_pairs_per_frontier;
  if (v.frontier_done) {
    ws_.note(now, "frontier " + std::to_string(id) + " is still there after " + std::to_string(max_pairs) + " pairs: no more pairs for it");
  }
  if (v.place_done) {
    char text[160];
    std::snprintf(text, sizeof text, "%d pairs flown at the frontiers around (%.2f, %.2f, %.2f): no more pairs there", max_pairs,
                  place->mean.x(), place->mean.y(), place->mean.z());
    ws_.note(now, text);
  }
}

}  // namespace parallax::mission
