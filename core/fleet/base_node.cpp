#include "core/fleet/base_node.h"

#include <algorithm>
#include <cstdio>

#include "core/common/stopwatch.h"
#include "core/fleet/cell_problem.h"

namespace parallax::fleet {

void BaseNodeParams::visit(ParamVisitor& v) {
  v.value("assignment_period_s", assignment_period_s, ParamRange::positive());
  v.value("handover_after_s", handover_after_s, ParamRange::nonNegative());
  v.value("silent_after_s", silent_after_s, ParamRange::positive());
  v.value("cell_speed_mps", cell_speed_mps, ParamRange::positive());
  v.value("keep_bonus_s", keep_bonus_s, ParamRange::nonNegative());
  v.value("min_cell_demand_m3", min_cell_demand_m3, ParamRange::nonNegative());
  visitGroup(v, "assignment", assignment);
}

void BaseNodeParams::validate() const {
  validateGroup("assignment", assignment);
}

BaseNode::BaseNode(const exploration::ExplorationMap& map, std::vector<MemberRef> agents, const BaseNodeParams& params)
    : map_(map), agents_(std::move(agents)), params_(params), unavailable_since_(agents_.size()),
      handed_over_(agents_.size(), false) {
  validateParams(params_);
  for (std::size_t k = 0; k < agents_.size(); ++k) {
    agents_[k].get().setPathListener([this, k](const trajectory::PredictedPath& path) {
      for (std::size_t j = 0; j < agents_.size(); ++j)
        if (j != k) agents_[j].get().updateNeighbour(path);
    });
  }
}

void BaseNode::note(TimePoint now, const std::string& text) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "[%8.2f s] ", toSeconds(now));
  log_.push_back(stamp + text);
}

bool BaseNode::available(std::size_t k, TimePoint now) {
  const FleetMember& a = agents_[k];
  const bool flying = a.memberPhase() == MemberPhase::kTakingOff || a.memberPhase() == MemberPhase::kExploring;
  if (!flying || !a.position()) return false;
  const bool linked = !a.lastTelemetry() || toSeconds(now - *a.lastTelemetry()) < params_.silent_after_s;
  if (!a.paused() && linked) {
    if (handed_over_[k]) note(now, "drone " + std::to_string(a.uav()) + " is back: it gets cells again");
    unavailable_since_[k].reset();
    handed_over_[k] = false;
    return true;
  }
  // Paused or silent: it keeps its cells for a while, in case the operator resumes it or the
  // link comes back. A silent drone's clock starts at its last telemetry.
  const TimePoint since = linked ? now : *a.lastTelemetry();
  if (!unavailable_since_[k] || since < *unavailable_since_[k]) unavailable_since_[k] = since;
  if (toSeconds(now - *unavailable_since_[k]) < params_.handover_after_s) return true;
  if (!handed_over_[k]) {
    note(now, "drone " + std::to_string(a.uav()) + (a.paused() ? " paused" : " silent") + " for " +
                  std::to_string(static_cast<int>(params_.handover_after_s)) + " s: its cells go to the others");
    handed_over_[k] = true;
  }
  return false;
}

void BaseNode::shareTrajectories() {
  std::vector<trajectory::PredictedPath> paths;
  for (const FleetMember& a : agents_) paths.push_back(a.predictedPath());
  // Frontiers over an operator region belong to its drone alone.
  std::vector<std::set<int>> region_frontiers(agents_.size());
  for (std::size_t j = 0; j < agents_.size(); ++j) {
    const auto& region = agents_[j].get().region();
    if (!region) continue;
    for (const exploration::Frontier* f : map_.frontiers().active())
      if (!f->pairs.empty() && region->contains(f->pairs.front().midpoint())) region_frontiers[j].insert(f->id);
  }
  for (std::size_t k = 0; k < agents_.size(); ++k) {
    FleetMember& agent = agents_[k];
    trajectory::PredictedPaths others;
    std::set<int> taken;
    const int own_target = agent.targetFrontier();
    for (std::size_t j = 0; j < agents_.size(); ++j) {
      if (j == k) continue;
      others.push_back(paths[j]);
      taken.insert(region_frontiers[j].begin(), region_frontiers[j].end());
      const int t = agents_[j].get().targetFrontier();
      // Two drones chose the same frontier: the lower id keeps it.
      if (t >= 0 && !(t == own_target && k < j)) taken.insert(t);
    }
    agent.setNeighbours(std::move(others));
    agent.setTaken(std::move(taken));
  }
}

void BaseNode::assign(TimePoint now) {
  const map::HGrid& hgrid = map_.hgrid();
  const double res = map_.map().grid().resolution();
  std::vector<std::size_t> drones;
  for (std::size_t k = 0; k < agents_.size(); ++k)
    if (available(k, now)) drones.push_back(k);
  const std::vector<int> cells = hgrid.relevantCells();
  std::vector<int> previous = std::move(cell_owner_);
  previous.resize(hgrid.cells().size(), -1);
  cell_owner_.assign(hgrid.cells().size(), -1);
  if (drones.empty() || cells.empty()) {
    for (FleetMember& a : agents_) a.setAssigned(std::nullopt);
    return;
  }
  const int n = static_cast<int>(drones.size()), m = static_cast<int>(cells.size());
  std::vector<Vec3> positions;
  for (const std::size_t k : drones) positions.push_back(*agents_[k].get().position());
  AssignmentProblem problem = cellProblem(hgrid, res, cells, positions, {params_.cell_speed_mps, params_.min_cell_demand_m3});
  problem.fixed_drone.assign(m, -1);
  for (int a = 0; a < n; ++a) {
    const FleetMember& agent = agents_[drones[a]];
    for (int j = 0; j < m; ++j) {
      if (previous[cells[j]] == static_cast<int>(drones[a]))
        problem.drone_to_cell(a, j) = std::max(0.0, problem.drone_to_cell(a, j) - params_.keep_bonus_s);
      if (agent.region() && agent.region()->contains(hgrid.cell(cells[j]).center())) problem.fixed_drone[j] = a;
    }
  }
  const auto t0 = SteadyClock::now();
  const Assignment result = solveAssignment(problem, params_.assignment);
  records_.push_back({toSeconds(now), n, m, msSince(t0), result.objective});
  std::vector<std::set<int>> frontiers(agents_.size());
  for (int a = 0; a < n; ++a) {
    for (const int j : result.routes[a]) {
      cell_owner_[cells[j]] = static_cast<int>(drones[a]);
      const auto& ids = hgrid.cell(cells[j]).frontier_ids;
      frontiers[drones[a]].insert(ids.begin(), ids.end());
    }
  }
  for (std::size_t k = 0; k < agents_.size(); ++k) {
    const bool has = std::find(drones.begin(), drones.end(), k) != drones.end();
    agents_[k].get().setAssigned(has ? std::optional<std::set<int>>(std::move(frontiers[k])) : std::nullopt);
  }
}

void BaseNode::tick(TimePoint now) {
  if (now >= next_assignment_) {
    next_assignment_ = now + fromSeconds(params_.assignment_period_s);
    assign(now);
  }
  shareTrajectories();
}

}  // namespace parallax::fleet
