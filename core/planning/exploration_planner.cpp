#include "core/planning/exploration_planner.h"

#include <chrono>

#include "core/common/stopwatch.h"

namespace parallax::planning {

void PlannerParams::visit(ParamVisitor& v) {
  visitGroup(v, "cost", cost);
  visitGroup(v, "tour", tour);
  v.value("window_frontiers", window_frontiers);
  v.value("window_radius_m", window_radius_m);
  v.value("max_targets_tried", max_targets_tried);
  v.value("step_expansion_budget", step_expansion_budget);
  visitGroup(v, "trajectory", trajectory);
  visitGroup(v, "check", check);
}

void PlannerParams::validate() const {
  validateGroup("cost", cost);
  validateGroup("tour", tour);
  checkRange("window_frontiers", window_frontiers, 1, 50);
  checkPositive("window_radius_m", window_radius_m);
  checkRange("max_targets_tried", max_targets_tried, 1, 100);
  checkRange("step_expansion_budget", step_expansion_budget, 0, 100000000);
  validateGroup("trajectory", trajectory);
  validateGroup("check", check);
  // A relaxed plan comes from the position search: a check stricter than the search refuses
  // every path it finds (industrial seed 2 hovered stranded with a way home in sight).
  checkThat(check.relaxed_unknown_clearance_m <= trajectory.astar.unknown_clearance_m + 1e-9,
            "check.relaxed_unknown_clearance_m", "must not exceed trajectory.astar.unknown_clearance_m");
}

std::string_view planningOutcome(const ExplorationPlan& plan) {
  switch (plan.status) {
    case ExplorationPlan::Status::kOk: return plan.unchanged ? "unchanged" : plan.relaxed ? "relaxed" : "ok";
    case ExplorationPlan::Status::kNoFrontier: return "no_frontier";
    case ExplorationPlan::Status::kNoReachableTarget: return "no_reachable_target";
    case ExplorationPlan::Status::kAllTaken: return "all_taken";
  }
  return "unknown";
}

namespace {
double straightLength(const Vec3& a, const Vec3& b) { return (b - a).norm(); }
}  // namespace

ExplorationPlanner::ExplorationPlanner(const exploration::ExplorationMap& map, const PlannerParams& params,
                                       std::shared_ptr<const trajectory::FreeSpaceCostToGo> shared_cost_to_go)
    : map_(map), params_(params), optimizer_(map.map(), map.esdf(), params.trajectory, std::move(shared_cost_to_go)) {
  params_.validate();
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
  out.check = trajectory::checkTrajectory(out.plan.trajectory, map_.map(), map_.esdf(), params_.trajectory.limits,
                                          params_.check, scope);
  // The optimiser knows obstacles, not unknown space: a smoothed corner may cut into it. The
  // B-spline of the searched path itself stays in the path's convex hull; fly that instead.
  if (!out.check.ok && params_.trajectory.mode != trajectory::TrajectoryMode::kConstrained) {
    const trajectory::TrajectoryCheck fallback = trajectory::checkTrajectory(
        out.plan.unoptimised, map_.map(), map_.esdf(), params_.trajectory.limits, params_.check, scope);
    if (fallback.ok) {
      out.plan.trajectory = out.plan.unoptimised;
      out.check = fallback;
      out.used_unoptimised = true;
    }
  }
  if (timing) timing->check_ms += msSince(t0);
  out.ok = out.check.ok;
  if (!out.ok) out.detail = "rejected: " + out.check.reason;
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
    if (t.ok) return accept(t);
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
    if (t.ok) {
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
