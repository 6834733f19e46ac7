#include "core/mission/return_flight.h"

#include <cstdio>

#include "core/planning/way_home.h"

namespace parallax::mission {

namespace {
// A step back shorter than this, along the track or to its point, gets the drone nowhere.
constexpr double kMinRetraceM = 0.5;
}  // namespace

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
    const planning::CheckedTrajectory fresh = ws_.asIfSeenJustNow([&] {
      return ws_.planner.planTo(now, flight.startState(now, est), {goals.front(), home.yaw_rad},
                                ws_.options({.free_goal_yaw = true, .relax_heading = true}));
    });
    if (fresh.ok() && recoveries_.flyUpToMargin(now, est, fresh.plan.trajectory, "the way home")) {
      ws_.status.task = AgentTask::kNone;  // the return phase flies it
      staged_ = true;
      ++stagings_;
      return;
    }
  }
  if (retrace(now, est)) return;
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

bool ReturnFlight::retrace(TimePoint now, const perception::OdometryEstimate& est) {
  const AgentParams& p = ws_.params;
  // The drone flew the track, so the narrow planner's closer clearances are enough there; not
  // with tracking lost, which TrackingRecovery handles first.
  if (p.retrace_step_m <= 0.0 || !p.narrow_passage.enabled || est.quality == perception::OdometryQuality::kLost) return false;
  const std::vector<eval::StampedPose>& track = ws_.record.estimated;
  const std::size_t end = std::min(retraced_to_, track.size());
  if (end < 2) return false;
  const trajectory::StartState start = ws_.flight.startState(now, est);
  const trajectory::PlanOptions options = ws_.options({.free_goal_yaw = true, .relax_heading = true});
  std::string last_failure = "no point of the track far enough back";
  // The farthest step first, then halves of it.
  for (double back = p.retrace_step_m; back >= kMinRetraceM; back /= 2.0) {
    std::size_t i = end - 1;
    double along = 0.0;
    while (i > 0 && along < back) {
      along += (track[i].T_W_B.translation() - track[i - 1].T_W_B.translation()).norm();
      --i;
    }
    if (along < kMinRetraceM) break;  // at the track's start
    const Vec3 goal = track[i].T_W_B.translation();
    if ((goal - est.position_W).norm() < kMinRetraceM) continue;
    const planning::CheckedTrajectory t = ws_.narrow_planner.planTo(now, start, {goal, est.yaw_rad}, options);
    if (!t.ok()) {
      last_failure = t.detail;
      continue;
    }
    ws_.flight.follow(t.plan.trajectory, ws_.narrow_planner.params().check);
    staged_ = true;  // there, the way home is planned again
    retraced_to_ = i;
    ++ws_.record.retraces;
    char text[200];
    std::snprintf(text, sizeof text, "no way home from here: back %.1f m along the flown track to (%.2f, %.2f, %.2f), slowly (%s)", along,
                  goal.x(), goal.y(), goal.z(), describeTrajectory(t.plan.trajectory, t.used_unoptimised).c_str());
    ws_.note(now, text);
    return true;
  }
  ws_.note(now, "no step back along the flown track: " + last_failure);
  return false;
}

}  // namespace parallax::mission
