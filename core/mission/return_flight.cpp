#include "core/mission/return_flight.h"

#include <cstdio>

#include "core/planning/way_home.h"

namespace parallax::mission {

ReturnFlight::ReturnFlight(VehicleLink& link, AgentWorkspace& workspace, RecoveryFlights& recoveries)
    : link_(link), ws_(workspace), recoveries_(recoveries) {}

void ReturnFlight::restart(TimePoint now, const perception::OdometryEstimate& est) {
  attempts_ = 0;
  start(now, est);
}

void ReturnFlight::step(TimePoint now, const perception::OdometryEstimate& est) {
  if (retry_ && now >= *retry_) start(now, est);
  Flight& flight = ws_.flight;
  if (flight.following() && flight.arrived(now, est, ws_.arrival) && staged_) {
    // Up to where the way home was too narrow for old surfaces: seen again, plan it again.
    staged_ = false;
    flight.hover(est);
    start(now, est);
  } else if (flight.following() && flight.arrived(now, est, ws_.arrival)) {
    link_.send(VehicleAction::kLand);
    flight.stopFollowing();
    ws_.record.returned_home = true;
    ws_.status.phase = AgentPhase::kLanding;
    ws_.note(now, "home: landing");
  }
}

void ReturnFlight::start(TimePoint now, const perception::OdometryEstimate& est) {
  ws_.status.task = AgentTask::kNone;
  ws_.target.plan = planning::ExplorationPlan{};
  ws_.status.phase = AgentPhase::kReturning;
  retry_.reset();
  Flight& flight = ws_.flight;
  if (recoveries_.escapeBlockedStart(now, est)) {  // then the way home, from where it got out to
    retry_ = flight.trajectory().end();
    return;
  }
  const AgentParams& p = ws_.params;
  const HomePoint& home = ws_.home;
  const std::vector<Vec3> goals = planning::homeGoals(home.position, home.flight_height_m, p.return_goal_radius_m);
  const bool narrow_allowed = p.narrow_passage.enabled && est.quality == perception::OdometryQuality::kGood;
  const planning::WayHome way = planning::planWayHome(now, flight.startState(now, est), goals, home.yaw_rad, ws_.planner,
                                                      narrow_allowed ? &ws_.narrow_planner : nullptr, &ws_.neighbours);
  const planning::CheckedTrajectory& t = way.way;
  const std::string& home_detail = way.home_detail;
  if (t.ok() && !way.narrow) {
    if (way.relaxed) ++ws_.record.relaxed_hops;
    flight.follow(t.plan.trajectory);
    ws_.note(now, way.goal == 0 ? "returning to the start" : "returning to the start (a point beside it: the way to it is blocked)");
    return;
  }
  if (t.ok()) {
    flight.follow(t.plan.trajectory, ws_.narrow_planner.params().check);
    ++ws_.record.narrow_passages;
    char text[200];
    std::snprintf(text, sizeof text, "returning to the start%s by a narrow way, at %.1f m/s with %.2f m less clearance (%s)",
                  way.goal == 0 ? "" : " (a point beside it)", p.narrow_passage.max_speed_mps, p.narrow_passage.clearance_reduction_m,
                  describeTrajectory(t.plan.trajectory, t.used_unoptimised).c_str());
    ws_.note(now, text);
    return;
  }
  flight.hover(est);
  if (way.blockedByDrone() && waits_ < p.max_return_waits) {
    if (waits_++ == 0) ws_.note(now, "the way home passes drone " + std::to_string(t.check.conflict_uav) + ": waiting");
    retry_ = now + fromSeconds(p.wait_for_work_s);
    return;
  }
  if (p.pose_margin.enabled && p.approach_back_s > 0.0 && stagings_ < p.max_return_attempts) {
    ws_.margin.assumeFresh(true);
    const planning::CheckedTrajectory fresh = ws_.planner.planTo(now, flight.startState(now, est), {goals.front(), home.yaw_rad},
                                                                 ws_.options({.free_goal_yaw = true, .relax_heading = true}));
    ws_.margin.assumeFresh(false);
    if (fresh.ok() && recoveries_.flyUpToMargin(now, est, fresh.plan.trajectory, "the way home")) {
      ws_.status.task = AgentTask::kNone;  // the return phase flies it
      staged_ = true;
      ++stagings_;
      return;
    }
  }
  ++attempts_;
  ws_.note(now, "no way home (" + home_detail + "; the points beside it: " + t.detail + ")");
  if (attempts_ < p.max_return_attempts) {
    retry_ = now + fromSeconds(p.retry_delay_s);
    return;
  }
  ws_.status.phase = AgentPhase::kDone;
  ws_.note(now, "no way home: hovering; the operator must take over");
  ws_.end(now, EndReason::kNoWayHome, "no way home (" + home_detail + "): hovering; the operator must take over");
}

}  // namespace parallax::mission
