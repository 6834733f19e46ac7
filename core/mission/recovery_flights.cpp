#include "core/mission/recovery_flights.h"

#include <cstdio>

#include "core/planning/dormant_look.h"
#include "core/trajectory/clearance.h"
#include "core/trajectory/trajectory_check.h"

namespace parallax::mission {

namespace {
// Closer than this to where the drone is, a stage gets it nowhere: new depth from here did not help.
constexpr double kMinStageDistanceM = 0.3;
}  // namespace

RecoveryFlights::RecoveryFlights(AgentWorkspace& workspace) : ws_(workspace) {}

void RecoveryFlights::planFound() {
  stranded_since_.reset();
  escapes_in_a_row_ = 0;
}

void RecoveryFlights::step(TimePoint now, const perception::OdometryEstimate& est) {
  Flight& flight = ws_.flight;
  switch (ws_.status.task) {
    case AgentTask::kApproach:
    case AgentTask::kPassage:
      // There (or stopped by the monitor): the way was seen on the approach, or flown; plan again.
      if (!flight.following() || flight.arrived(now, est, ws_.arrival)) {
        ws_.target.narrow = false;
        flight.hover(est);
        ws_.taskDone(now);
      }
      break;
    case AgentTask::kEscape:
      // Out (or stopped by the monitor): plan from where the drone is now.
      if (!flight.following() || now >= flight.trajectory().end()) ws_.taskDone(now);
      break;
    default: break;
  }
}

bool RecoveryFlights::escapeBlockedStart(TimePoint now, const perception::OdometryEstimate& est) {
  if (escapes_in_a_row_ >= ws_.params.max_escapes_in_a_row || !ws_.planner.startBlocked(est.position_W)) return false;
  ++escapes_in_a_row_;
  const planning::CheckedTrajectory t = ws_.planner.planEscape(now, ws_.flight.startState(now, est), &ws_.neighbours);
  const double clearance = trajectory::clearanceAt(est.position_W, ws_.map.map(), ws_.map.esdf(), ws_.planner.margin());
  char text[200];
  if (!t.ok()) {
    std::snprintf(text, sizeof text, "too close to the map to plan from (clearance %.2f m), and no way out: %s", clearance,
                  t.detail.c_str());
    ws_.note(now, text);
    return false;
  }
  const Vec3 to = t.plan.trajectory.at(t.plan.trajectory.duration()).position;
  std::snprintf(text, sizeof text, "too close to the map to plan from (clearance %.2f m): backing away %.2f m to (%.2f, %.2f, %.2f)",
                clearance, (to - est.position_W).norm(), to.x(), to.y(), to.z());
  ws_.note(now, text);
  ws_.flight.follow(t.plan.trajectory, ws_.planner.escapeCheck());
  ++ws_.record.escapes;
  return true;
}

bool RecoveryFlights::flyUpToMargin(TimePoint now, const perception::OdometryEstimate& est, const trajectory::Trajectory& fresh,
                                    const std::string& why) {
  // The way as it would be flown, checked under the real margin: where it first comes too
  // close, the surfaces are older than the way needs.
  const AgentParams& p = ws_.params;
  const trajectory::TrajectoryCheck c = checkUnderMargin(fresh);
  const double t_stage = c.ok() ? fresh.duration() : std::max(0.0, c.first_failure_s - p.approach_back_s);
  const trajectory::TrajectoryState stage = fresh.at(t_stage);
  if ((stage.position - est.position_W).norm() < kMinStageDistanceM) return false;
  const planning::CheckedTrajectory t =
      ws_.planner.planTo(now, ws_.flight.startState(now, est), {stage.position, stage.yaw_rad}, ws_.options());
  if (!t.ok()) return false;
  char text[320];
  std::snprintf(text, sizeof text, "%s%s%s: flying to (%.2f, %.2f, %.2f)", why.c_str(), c.ok() ? "" : ", reachable only if its way is seen again: ",
                c.ok() ? "" : c.reason.c_str(), stage.position.x(), stage.position.y(), stage.position.z());
  ws_.note(now, text);
  ws_.flight.follow(t.plan.trajectory);
  ws_.status.task = AgentTask::kApproach;
  ws_.replan.need_plan = false;
  ++ws_.record.approaches;
  return true;
}

bool RecoveryFlights::approachToSeeAgain(TimePoint now, const perception::OdometryEstimate& est, const std::set<int>& excluded) {
  const AgentParams& p = ws_.params;
  if (!p.pose_margin.enabled || p.approach_back_s <= 0.0 || !ws_.neighbours.empty()) return false;
  const planning::FrontierBookkeeping& counts = ws_.frontier_counts;
  // Frontiers flown often enough stay out; those that failed get their chance under the
  // assumption, except the ones already approached.
  std::set<int> skip = counts.flownOut();
  for (int id : excluded)
    if (!counts.hasFailed(id)) skip.insert(id);
  // Seen again at close range and still out of reach: slowly, closer, if the way allows it.
  std::set<int> narrow_skip = skip;
  for (const int id : counts.failed())
    if (!approached_.contains(id)) narrow_skip.insert(id);
  if (!approached_.empty() && flyNarrowPassage(now, est, narrow_skip, "a frontier seen again from close by")) return true;
  skip.insert(approached_.begin(), approached_.end());
  planning::TaskScope scope = ws_.scope;
  const planning::ExplorationPlan fresh =
      ws_.asIfSeenJustNow([&] { return ws_.planner.planNext(now, ws_.flight.startState(now, est), skip, std::nullopt, scope); });
  if (fresh.status != planning::ExplorationPlan::Status::kOk) return false;
  approached_.insert(fresh.frontier_id);
  if (checkUnderMargin(fresh.trajectory).ok()) return false;  // not the margin: the plan failed for another reason
  return flyUpToMargin(now, est, fresh.trajectory, "frontier " + std::to_string(fresh.frontier_id));
}

trajectory::TrajectoryCheck RecoveryFlights::checkUnderMargin(const trajectory::Trajectory& t) const {
  trajectory::CheckScope scope;
  scope.field_of_view = false;
  scope.margin = ws_.planner.margin();
  const AgentParams& p = ws_.params;
  return trajectory::checkTrajectory(t, ws_.map.map(), ws_.map.esdf(), p.planner.trajectory.limits, p.planner.check, scope);
}

bool RecoveryFlights::narrowAllowed(const perception::OdometryEstimate& est) const {
  return ws_.params.narrow_passage.enabled && ws_.neighbours.empty() && est.quality == perception::OdometryQuality::kGood;
}

void RecoveryFlights::followNarrow(const trajectory::Trajectory& t) {
  ws_.flight.follow(t, ws_.narrow_planner.params().check);  // the safety monitor holds it to the check it passed
  ws_.status.task = AgentTask::kPassage;
  ws_.replan.need_plan = false;
  ++ws_.record.narrow_passages;
}

bool RecoveryFlights::flyNarrowPassage(TimePoint now, const perception::OdometryEstimate& est, const std::set<int>& skip,
                                       const std::string& why) {
  if (!narrowAllowed(est)) return false;
  const NarrowPassageParams& narrow = ws_.params.narrow_passage;
  planning::TaskScope scope = ws_.scope;
  std::set<int> narrow_skip = skip;
  narrow_skip.insert(narrow_flown_.begin(), narrow_flown_.end());
  const planning::ExplorationPlan plan = ws_.narrow_planner.planNext(now, ws_.flight.startState(now, est), narrow_skip, std::nullopt, scope);
  if (plan.status != planning::ExplorationPlan::Status::kOk || plan.trajectory.stats().length_m > narrow.max_length_m) return false;
  narrow_flown_.insert(plan.frontier_id);
  ws_.setTarget(plan, true);
  char text[240];
  std::snprintf(text, sizeof text, "%s: a narrow way to frontier %d, flown at %.1f m/s with %.2f m less clearance (%s)", why.c_str(),
                plan.frontier_id, narrow.max_speed_mps, narrow.clearance_reduction_m,
                describeTrajectory(plan.trajectory, plan.used_unoptimised).c_str());
  ws_.note(now, text);
  followNarrow(plan.trajectory);
  return true;
}

bool RecoveryFlights::visitOpenDormantFrontier(TimePoint now, const perception::OdometryEstimate& est) {
  const AgentParams& p = ws_.params;
  if (p.max_open_dormant_cells <= 0 || !ws_.neighbours.empty()) return false;
  const std::optional<planning::DormantLook> look =
      planning::chooseDormantLook(ws_.map, ws_.planner.margin(), p.planner.check.min_clearance_m, p.max_open_dormant_cells,
                                  dormant_visited_, p.revisit_radius_m * 2.0, ws_.narrow_planner);
  if (!look) return false;
  dormant_visited_.push_back(look->mean);
  const double yaw = look->yaw.value_or(est.yaw_rad);
  const std::vector<Vec3>& goals = look->goals;
  char why[160];
  std::snprintf(why, sizeof why, "dormant frontier %d has %zu cells in the open (unknown space a drone could reach may lie behind it)",
                look->frontier_id, look->open_cells);
  const bool narrow_allowed = narrowAllowed(est);
  const trajectory::PlanOptions relaxed = ws_.options({.relax_heading = true});
  std::string last_failure;
  for (const Vec3& goal : goals) {
    const planning::CheckedTrajectory t = ws_.planner.planTo(now, ws_.flight.startState(now, est), {goal, yaw}, relaxed);
    if (t.ok()) return flyUpToMargin(now, est, t.plan.trajectory, why);
    last_failure = t.detail;
    if (!p.pose_margin.enabled) continue;
    const planning::CheckedTrajectory fresh =
        ws_.asIfSeenJustNow([&] { return ws_.planner.planTo(now, ws_.flight.startState(now, est), {goal, yaw}, relaxed); });
    if (fresh.ok() && flyUpToMargin(now, est, fresh.plan.trajectory, why)) return true;
    if (!narrow_allowed) continue;
    // Seen from as close as the normal clearances allow: slowly and closer, where the way allows it.
    const planning::CheckedTrajectory narrow = ws_.narrow_planner.planTo(now, ws_.flight.startState(now, est), {goal, yaw}, relaxed);
    if (!narrow.ok() || narrow.plan.trajectory.stats().length_m > p.narrow_passage.max_length_m) {
      last_failure = narrow.ok() ? "narrow: too long a narrow way" : "narrow: " + narrow.detail;
      continue;
    }
    ws_.note(now, std::string(why) + ": a narrow way, flown slowly (" + describeTrajectory(narrow.plan.trajectory, narrow.used_unoptimised) + ")");
    followNarrow(narrow.plan.trajectory);
    return true;
  }
  char from[120];
  std::snprintf(from, sizeof from, ": no way to look at it from (%.2f, %.2f, %.2f) (", goals.front().x(), goals.front().y(), goals.front().z());
  ws_.note(now, std::string(why) + from + last_failure + ")");
  return false;
}

bool RecoveryFlights::waitForNewDepth(TimePoint now, const perception::OdometryEstimate& est, const std::string& detail,
                                      const std::function<bool()>& look_around) {
  const std::uint64_t depth = ws_.map.depthIntegrations();
  if (stranded_since_ && depth != stranded_depth_) {
    // The map changed (another drone's depth, a late result): every frontier gets its attempts back.
    ws_.frontier_counts.forgiveFailures();
    stranded_since_.reset();
    ws_.replan.planAt(now);
    return true;
  }
  if (!stranded_since_) {
    // New depth from here may open a way: a scan where none was flown comes before waiting.
    if (ws_.params.look_around.when_stranded && look_around()) return true;
    stranded_since_ = now;
    stranded_depth_ = depth;
    ws_.note(now, "every frontier left failed (" + detail + "): waiting for new depth");
  }
  if (toSeconds(now - *stranded_since_) >= ws_.params.max_stranded_s) return false;
  ws_.flight.hover(est);
  ws_.taskDone(now + fromSeconds(ws_.params.wait_for_work_s));
  return true;
}

}  // namespace parallax::mission
