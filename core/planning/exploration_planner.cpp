#include "core/planning/exploration_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/common/stopwatch.h"
#include "core/trajectory/clearance.h"

namespace parallax::planning {

void EscapeParams::visit(ParamVisitor& v) {
  v.value("enabled", enabled);
  v.value("max_distance_m", max_distance_m, ParamRange::between(0.1, 5.0));
  v.value("step_m", step_m, ParamRange::between(0.01, 0.5));
  v.value("horizontal_directions", horizontal_directions, ParamRange::between(4, 64));
  v.value("clearance_tolerance_m", clearance_tolerance_m, ParamRange::between(0.0, 0.1));
}

void EscapeParams::validate() const {
  checkThat(step_m <= max_distance_m, "step_m", "must not exceed max_distance_m");
}

void PlannerParams::visit(ParamVisitor& v) {
  visitGroup(v, "cost", cost);
  visitGroup(v, "tour", tour);
  v.value("window_frontiers", window_frontiers, ParamRange::between(1, 50));
  v.value("window_radius_m", window_radius_m, ParamRange::positive());
  v.value("max_targets_tried", max_targets_tried, ParamRange::between(1, 100));
  v.value("step_expansion_budget", step_expansion_budget, ParamRange::between(0, 100000000));
  visitGroup(v, "trajectory", trajectory);
  visitGroup(v, "check", check);
  visitGroup(v, "escape", escape);
}

void PlannerParams::validate() const {
  validateGroup("cost", cost);
  validateGroup("tour", tour);
  validateGroup("trajectory", trajectory);
  validateGroup("check", check);
  validateGroup("escape", escape);
  // A relaxed plan comes from the position search: a check stricter than the search refuses
  // every path it finds (industrial seed 2 hovered stranded with a way home in sight).
  checkThat(check.relaxed_unknown_clearance_m <= trajectory.astar.unknown_clearance_m + 1e-9,
            "check.relaxed_unknown_clearance_m", "must not exceed trajectory.astar.unknown_clearance_m");
}

PlanningOutcome planningOutcome(const ExplorationPlan& plan) {
  switch (plan.status) {
    case ExplorationPlan::Status::kOk:
      return plan.unchanged ? PlanningOutcome::kUnchanged : plan.relaxed ? PlanningOutcome::kRelaxed : PlanningOutcome::kOk;
    case ExplorationPlan::Status::kNoFrontier: return PlanningOutcome::kNoFrontier;
    case ExplorationPlan::Status::kNoReachableTarget: return PlanningOutcome::kNoReachableTarget;
    case ExplorationPlan::Status::kAllTaken: return PlanningOutcome::kAllTaken;
  }
  return PlanningOutcome::kNoReachableTarget;
}

namespace {
double straightLength(const Vec3& a, const Vec3& b) { return (b - a).norm(); }
}  // namespace

ExplorationPlanner::ExplorationPlanner(const exploration::ExplorationMap& map, const PlannerParams& params,
                                       std::shared_ptr<const trajectory::FreeSpaceCostToGo> shared_cost_to_go,
                                       const trajectory::SurfaceMargin* margin)
    : map_(map), params_(params), margin_(margin),
      optimizer_(map.map(), map.esdf(), params.trajectory, std::move(shared_cost_to_go), margin) {
  validateParams(params_);
}

CheckedTrajectory ExplorationPlanner::planTo(TimePoint now, const trajectory::StartState& start,
                                             const trajectory::PoseWaypoint& goal, const trajectory::PlanOptions& options,
                                             PlanningTiming* timing) const {
  CheckedTrajectory out;
  out.plan = optimizer_.plan(now, start, goal, options);
  if (timing) {
    timing->search_ms += out.plan.timing.search_ms;
    timing->optimise_ms += out.plan.timing.optimise_ms;
    ++timing->plans;
    timing->expansions += out.plan.expansions;
  }
  if (out.plan.status != trajectory::PlanStatus::kOk) {
    out.detail = out.plan.detail;
    return out;
  }
  const auto t0 = SteadyClock::now();
  trajectory::CheckScope scope;
  // The baseline makes no field-of-view promise; checking it would reject FUEL's behaviour.
  scope.field_of_view = params_.trajectory.mode != trajectory::TrajectoryMode::kBaseline && !options.relax_heading;
  scope.heading_relaxed = options.relax_heading;
  scope.neighbours = options.neighbours;
  scope.margin = margin_;
  out.check = trajectory::checkTrajectory(out.plan.trajectory, map_.map(), map_.esdf(), params_.trajectory.limits,
                                          params_.check, scope);
  // The optimiser knows obstacles, not unknown space: a smoothed corner may cut into it. The
  // B-spline of the searched path itself stays in the path's convex hull; fly that instead.
  if (!out.check.ok() && params_.trajectory.mode != trajectory::TrajectoryMode::kConstrained) {
    const trajectory::TrajectoryCheck fallback = trajectory::checkTrajectory(
        out.plan.unoptimised, map_.map(), map_.esdf(), params_.trajectory.limits, params_.check, scope);
    if (fallback.ok()) {
      out.plan.trajectory = out.plan.unoptimised;
      out.check = fallback;
      out.used_unoptimised = true;
    }
  }
  if (timing) timing->check_ms += msSince(t0);
  out.judge();
  return out;
}

trajectory::TrajectoryCheckParams ExplorationPlanner::escapeCheck() const {
  trajectory::TrajectoryCheckParams check = params_.check;
  // The whole way out lies within the start relief, down to the start's own clearance: the
  // straight line is at most max_distance_m, its B-spline a little longer where it brakes.
  check.start_relief_m = 2.0 * params_.escape.max_distance_m;
  check.start_relief_floor_m = 0.0;
  check.start_relief_tolerance_m = params_.escape.clearance_tolerance_m;
  return check;
}

namespace {
// Level directions around the drone, as many 45 deg up and down, and straight up and down.
std::vector<Vec3> escapeDirections(int horizontal) {
  std::vector<Vec3> out;
  for (int k = 0; k < horizontal; ++k) {
    const double a = 2.0 * std::numbers::pi * k / horizontal;
    const Vec3 level(std::cos(a), std::sin(a), 0.0);
    out.push_back(level);
    out.push_back((level + Vec3::UnitZ()).normalized());
    out.push_back((level - Vec3::UnitZ()).normalized());
  }
  out.push_back(Vec3::UnitZ());
  out.push_back(-Vec3::UnitZ());
  return out;
}
}  // namespace

CheckedTrajectory ExplorationPlanner::planVertical(TimePoint now, const trajectory::StartState& start, const Vec3& to,
                                                   const trajectory::PredictedPaths* neighbours) const {
  CheckedTrajectory out;
  const Vec3 goal(start.position.x(), start.position.y(), to.z());
  out.plan = optimizer_.straight(now, start, {goal, start.yaw_rad});
  trajectory::CheckScope scope;
  scope.field_of_view = false;
  scope.neighbours = neighbours;
  scope.margin = margin_;
  out.check = trajectory::checkTrajectory(out.plan.trajectory, map_.map(), map_.esdf(), params_.trajectory.limits, params_.check,
                                          scope);
  out.judge();
  return out;
}

CheckedTrajectory ExplorationPlanner::planEscape(TimePoint now, const trajectory::StartState& start,
                                                 const trajectory::PredictedPaths* neighbours) const {
  CheckedTrajectory out;
  const EscapeParams& e = params_.escape;
  if (!e.enabled) {
    out.verdict = TrajectoryVerdict::kTurnedOff;
    out.detail = "escape turned off";
    return out;
  }
  const map::OccupancyMap& map = map_.map();
  const double floor = trajectory::clearanceAt(start.position, map, map_.esdf(), margin_) - e.clearance_tolerance_m;
  // The straight line to p, sampled every step_m from the first step on, stays in free space
  // and never comes closer to a surface than `floor`.
  auto movesAway = [&](const Vec3& p) {
    const Vec3 d = p - start.position;
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / e.step_m)));
    for (int k = 1; k <= n; ++k) {
      const Vec3 q = start.position + d * (double(k) / n);
      if (!map.grid().containsPoint(q) || map.stateAt(q) != map::VoxelState::kFree) return false;
      if (trajectory::clearanceAt(q, map, map_.esdf(), margin_) < floor) return false;
    }
    return true;
  };
  const trajectory::TrajectoryCheckParams check_params = escapeCheck();
  trajectory::CheckScope scope;
  scope.field_of_view = false;  // it may back away from what the camera faces
  scope.heading_relaxed = true;
  // Only the points themselves must be free, as the safety monitor holds a flight: the planning
  // margin to unknown space may be what blocks the start. The end point keeps the full margin.
  scope.unknown_margin = false;
  scope.neighbours = neighbours;
  scope.margin = margin_;
  const std::vector<Vec3> directions = escapeDirections(e.horizontal_directions);
  char none[96];
  std::snprintf(none, sizeof none, "no point within %.2f m that a search can start from", e.max_distance_m);
  out.detail = none;
  // Nearest first; at one distance, the point with the most clearance first.
  for (double r = e.step_m; r <= e.max_distance_m + 1e-9; r += e.step_m) {
    std::vector<std::pair<double, Vec3>> candidates;
    for (const Vec3& dir : directions) {
      const Vec3 p = start.position + r * dir;
      if (!optimizer_.traversable(p) || !movesAway(p)) continue;
      candidates.emplace_back(trajectory::clearanceAt(p, map, map_.esdf(), margin_), p);
    }
    std::stable_sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [clearance, p] : candidates) {
      out.plan = optimizer_.straight(now, start, {p, start.yaw_rad});
      out.check = trajectory::checkTrajectory(out.plan.trajectory, map, map_.esdf(), params_.trajectory.limits,
                                              check_params, scope);
      out.judge();
      if (out.ok()) return out;
    }
  }
  return out;
}

ExplorationPlan ExplorationPlanner::planNext(TimePoint now, const trajectory::StartState& start,
                                             const std::set<int>& excluded,
                                             const std::optional<trajectory::PoseWaypoint>& current_entry,
                                             const TaskScope& scope) const {
  const auto t_total = SteadyClock::now();
  ExplorationPlan out;
  std::vector<const exploration::Frontier*> candidates;
  int unreachable = 0, taken = 0;
  for (const exploration::Frontier* f : map_.frontiers().active()) {
    if (f->pairs.empty()) continue;
    if (excluded.contains(f->id)) {
      ++unreachable;
    } else if (scope.taken.contains(f->id)) {
      ++taken;
    } else {
      candidates.push_back(f);
    }
  }
  // Keeps the candidates `first` accepts when there are any (an explored region or cell set
  // no longer binds); tells whether it did.
  auto prefer = [&](auto&& first) {
    std::vector<const exploration::Frontier*> inside;
    for (const auto* f : candidates)
      if (first(*f)) inside.push_back(f);
    if (inside.empty()) return false;
    candidates = std::move(inside);
    return true;
  };
  if (scope.region) {
    out.in_region = prefer([&](const exploration::Frontier& f) { return scope.region->contains(f.pairs.front().midpoint()); });
  }
  if (!out.in_region && scope.assigned) {
    out.in_assignment = prefer([&](const exploration::Frontier& f) { return scope.assigned->contains(f.id); });
  }
  if (candidates.empty()) {
    out.status = taken > 0 ? ExplorationPlan::Status::kAllTaken : ExplorationPlan::Status::kNoFrontier;
    out.excluded_left = unreachable;
    if (taken > 0) {
      out.detail = std::to_string(taken) + " frontiers left, all visited by other drones";
    } else if (unreachable > 0) {
      out.detail = std::to_string(unreachable) + " frontiers left that no trajectory reaches";
    }
    out.timing.total_ms = msSince(t_total);
    return out;
  }
  // 1. Global tour over pair midpoints (node 0: the drone).
  const auto t_tour = SteadyClock::now();
  const int n = static_cast<int>(candidates.size()) + 1;
  std::vector<Vec3> pos{start.position};
  std::vector<double> yaw{start.yaw_rad};
  for (const auto* f : candidates) {
    pos.push_back(f->pairs.front().midpoint());
    yaw.push_back(f->pairs.front().first.yaw_rad);
  }
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 1; j < n; ++j)
      if (i != j) cost(i, j) = exploration::connectionCost(pos[i], yaw[i], pos[j], yaw[j], straightLength(pos[i], pos[j]), params_.cost);
  const exploration::TourResult tour = exploration::solveOpenTour(cost, params_.tour);
  std::vector<const exploration::Frontier*> ordered;
  for (std::size_t k = 1; k < tour.order.size(); ++k) ordered.push_back(candidates[tour.order[k] - 1]);
  for (const auto* f : ordered) out.tour.push_back(f->id);
  out.timing.tour_ms = msSince(t_tour);

  // A checked trajectory to the current target ends the step.
  auto accept = [&](const CheckedTrajectory& t) {
    out.status = ExplorationPlan::Status::kOk;
    out.trajectory = t.plan.trajectory;
    out.used_unoptimised = t.used_unoptimised;
    out.timing.total_ms = msSince(t_total);
    return out;
  };
  // 2-3. Refine the window at the head of the tour, plan to the entry; on failure move on.
  const int attempts = std::min<int>(params_.max_targets_tried, static_cast<int>(ordered.size()));
  int budget_left = params_.step_expansion_budget;
  for (int a = 0; a < attempts; ++a) {
    if (params_.step_expansion_budget > 0 && budget_left <= 0) break;  // on to the relaxed plans
    const auto t_refine = SteadyClock::now();
    std::vector<std::vector<exploration::ViewpointPair>> window;
    for (std::size_t k = a; k < ordered.size() && static_cast<int>(window.size()) < params_.window_frontiers; ++k) {
      const double d = (ordered[k]->pairs.front().midpoint() - start.position).norm();
      if (window.size() >= 2 && d > params_.window_radius_m) break;
      window.push_back(ordered[k]->pairs);
    }
    const exploration::RefinementResult refined =
        exploration::refineWindow({start.position, start.yaw_rad}, window, params_.cost, straightLength);
    out.timing.refine_ms += msSince(t_refine);
    const exploration::Frontier* target = ordered[a];
    const exploration::RefinedVisit visit = refined.visits.front();
    out.frontier_id = target->id;
    out.pair = target->pairs[visit.pair_index];
    out.reversed = visit.reversed;
    if (a == 0 && current_entry && (out.entry().position - current_entry->position).norm() < 1e-6 &&
        std::abs(angleDiff(out.entry().yaw_rad, current_entry->yaw_rad)) < 1e-6) {
      out.status = ExplorationPlan::Status::kOk;
      out.unchanged = true;
      out.timing.total_ms = msSince(t_total);
      return out;
    }
    const CheckedTrajectory t =
        planTo(now, start, {out.entry().position, out.entry().yaw_rad},
               trajectory::PlanOptions{.neighbours = scope.neighbours,
                                       .max_expansions = params_.step_expansion_budget > 0 ? budget_left : 0},
               &out.timing);
    budget_left -= t.plan.expansions;
    if (t.ok()) return accept(t);
    out.failed_frontiers.push_back(target->id);
    out.detail = "frontier " + std::to_string(target->id) + ": " + t.detail;
  }
  // Nothing reachable in view, e.g. the drone faces the edge of known space and may not turn
  // on the spot (there is no known space to fly a turn in): plan to the same targets without
  // the in-view rule in the search, rather than strand the drone.
  for (int a = 0; a < attempts; ++a) {
    const exploration::Frontier* target = ordered[a];
    out.frontier_id = target->id;
    out.pair = target->pairs.front();
    out.reversed = false;
    const CheckedTrajectory t = planTo(now, start, {out.entry().position, out.entry().yaw_rad},
                                       trajectory::PlanOptions{.relax_heading = true, .neighbours = scope.neighbours},
                                       &out.timing);
    if (t.ok()) {
      out.relaxed = true;
      std::erase(out.failed_frontiers, target->id);
      return accept(t);
    }
  }
  out.status = ExplorationPlan::Status::kNoReachableTarget;
  out.timing.total_ms = msSince(t_total);
  return out;
}

}  // namespace parallax::planning
