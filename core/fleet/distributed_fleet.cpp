#include "core/fleet/distributed_fleet.h"

#include <algorithm>
#include <limits>

#include "core/common/stopwatch.h"
#include "core/fleet/cell_problem.h"

namespace parallax::fleet {

void ChannelParams::visit(ParamVisitor& v) {
  v.value("latency_s", latency_s, ParamRange::nonNegative());
  v.value("bandwidth_bytes_per_s", bandwidth_bytes_per_s, ParamRange::positive());
  v.value("loss_probability", loss_probability, ParamRange::between(0.0, 1.0));
  v.value("seed", seed);
}

void ChannelParams::validate() const {}

void DistributedParams::visit(ParamVisitor& v) {
  v.value("interaction_period_s", interaction_period_s, ParamRange::positive());
  v.value("path_share_period_s", path_share_period_s, ParamRange::positive());
  v.value("cell_speed_mps", cell_speed_mps, ParamRange::positive());
  v.value("min_cell_demand_m3", min_cell_demand_m3, ParamRange::nonNegative());
  visitGroup(v, "assignment", assignment);
  visitGroup(v, "channel", channel);
}

void DistributedParams::validate() const {
  validateGroup("assignment", assignment);
  validateGroup("channel", channel);
}

namespace {
// Bytes on the radio: the valid depth pixels (float each) plus the pose and header.
constexpr double kHeaderBytes = 64.0;
constexpr double kPathBytes = 4.0 * 8.0 * 40.0;  // a B-spline of ~40 4-D control points
}  // namespace

DistributedFleet::DistributedFleet(std::vector<DistributedMember> members, const geometry::CameraIntrinsics& intrinsics,
                                   const DistributedParams& params, std::function<void(const perception::DepthResult&)> on_depth)
    : members_(std::move(members)), intrinsics_(intrinsics), params_(params), on_depth_(std::move(on_depth)),
      channel_(params.channel), beliefs_(members_.size()) {
  validateParams(params_);
  const std::size_t n = members_.size();
  for (std::size_t k = 0; k < n; ++k) {
    Belief& b = beliefs_[k];
    b.last_contact.assign(n, TimePoint{});
    b.partner_position.assign(n, std::nullopt);
    // Interactions are staggered so that the drones do not all negotiate in the same tick.
    b.next_interaction = timeFromSeconds(params_.interaction_period_s * (1.0 + double(k) / double(n)));
    FleetMember& agent = members_[k].agent;
    agent.setPathListener([this, k](const trajectory::PredictedPath&) { pending_path_.insert(k); });
    agent.setDepthListener([this, k](const perception::DepthResult& r) {
      if (on_depth_) on_depth_(r);
      double valid = 0.0;
      for (std::size_t i = 0; i < r.depth.size(); ++i) valid += r.depth.data()[i] > 0.0f ? 1.0 : 0.0;
      for (std::size_t j = 0; j < members_.size(); ++j)
        if (j != k) channel_.send(now_, static_cast<int>(k), static_cast<int>(j), DepthShare{r}, kHeaderBytes + 4.0 * valid);
    });
  }
}

void DistributedFleet::broadcastPath(TimePoint now, std::size_t k) {
  const trajectory::PredictedPath path = members_[k].agent.get().predictedPath();
  for (std::size_t j = 0; j < members_.size(); ++j)
    if (j != k) channel_.send(now, static_cast<int>(k), static_cast<int>(j), PathShare{path}, kHeaderBytes + kPathBytes);
  beliefs_[k].next_path_share = now + fromSeconds(params_.path_share_period_s);
}

void DistributedFleet::deliver(TimePoint now, std::size_t k) {
  Belief& b = beliefs_[k];
  FleetMember& agent = members_[k].agent;
  for (auto& [from, message] : channel_.receive(now, static_cast<int>(k))) {
    if (auto* depth = std::get_if<DepthShare>(&message)) {
      members_[k].map.get().integrateDepth(depth->result.depth, depth->result.T_W_C, intrinsics_);
    } else if (auto* path = std::get_if<PathShare>(&message)) {
      agent.updateNeighbour(path->path);
      b.partner_position[from] = path->path.positionAt(now);
    } else if (auto* cells = std::get_if<CellsShare>(&message)) {
      for (std::size_t i = 0; i < cells->cells.size(); ++i) {
        const int c = cells->cells[i];
        if (cells->decided > b.decided[c]) {  // a newer decision of ours stands
          b.owner[c] = cells->owners[i];
          b.decided[c] = cells->decided;
        }
      }
      b.last_contact[from] = now;
    }
  }
}

void DistributedFleet::interact(TimePoint now, std::size_t k) {
  Belief& b = beliefs_[k];
  b.next_interaction = now + fromSeconds(params_.interaction_period_s);
  const FleetMember& agent = members_[k].agent;
  if (agent.memberPhase() != MemberPhase::kExploring || !agent.position()) return;
  // The partner not spoken with for longest, among those whose position is known.
  int partner = -1;
  for (std::size_t j = 0; j < members_.size(); ++j) {
    if (j == k || !b.partner_position[j]) continue;
    if (partner < 0 || b.last_contact[j] < b.last_contact[static_cast<std::size_t>(partner)]) partner = static_cast<int>(j);
  }
  if (partner < 0) return;
  const auto pj = static_cast<std::size_t>(partner);
  const exploration::ExplorationMap& map = members_[k].map;
  const double res = map.map().grid().resolution();
  std::vector<int> cells;
  for (const int c : map.hgrid().relevantCells())
    if (b.owner[c] == static_cast<int>(k) || b.owner[c] == partner || b.owner[c] < 0) cells.push_back(c);
  b.last_contact[pj] = now;
  if (cells.empty()) return;
  // The two-vehicle CVRP over the pair's cells (RACER's pairwise interaction).
  const AssignmentProblem problem = cellProblem(map.hgrid(), res, cells, {*agent.position(), *b.partner_position[pj]},
                                                {params_.cell_speed_mps, params_.min_cell_demand_m3});
  const auto t0 = SteadyClock::now();
  const Assignment result = solveAssignment(problem, params_.assignment);
  solve_ms_.push_back(msSince(t0));
  ++interactions_;
  CellsShare share;
  share.decided = now;
  const std::array<int, 2> ids{static_cast<int>(k), partner};
  for (int d = 0; d < 2; ++d) {
    for (const int i : result.routes[d]) {
      b.owner[cells[i]] = ids[d];
      b.decided[cells[i]] = now;
      share.cells.push_back(cells[i]);
      share.owners.push_back(ids[d]);
    }
  }
  const double bytes = kHeaderBytes + 8.0 * static_cast<double>(share.cells.size());
  channel_.send(now, static_cast<int>(k), partner, std::move(share), bytes);
}

void DistributedFleet::updateAssigned(std::size_t k) {
  const map::HGrid& hgrid = members_[k].map.get().hgrid();
  std::set<int> frontiers;
  for (const int c : hgrid.relevantCells()) {
    if (beliefs_[k].owner[c] != static_cast<int>(k)) continue;
    const auto& ids = hgrid.cell(c).frontier_ids;
    frontiers.insert(ids.begin(), ids.end());
  }
  members_[k].agent.get().setAssigned(std::move(frontiers));
}

void DistributedFleet::tick(TimePoint now) {
  now_ = now;
  if (!initialised_) {
    // RACER's start: every drone knows the start poses and splits the cells the same way,
    // each cell to the nearest drone.
    for (const DistributedMember& m : members_)
      if (!m.agent.get().position()) return;
    const map::HGrid& hgrid = members_.front().map.get().hgrid();
    for (Belief& b : beliefs_) {
      b.owner.assign(hgrid.cells().size(), -1);
      b.decided.assign(hgrid.cells().size(), TimePoint{});
    }
    for (const map::HGridCell& cell : hgrid.cells()) {
      double best = std::numeric_limits<double>::infinity();
      int owner = -1;
      for (std::size_t k = 0; k < members_.size(); ++k) {
        const double d = (*members_[k].agent.get().position() - cell.center()).head<2>().norm();
        if (d < best) {
          best = d;
          owner = static_cast<int>(k);
        }
      }
      for (Belief& b : beliefs_) b.owner[cell.id] = owner;
    }
    for (std::size_t k = 0; k < members_.size(); ++k)
      for (std::size_t j = 0; j < members_.size(); ++j)
        if (j != k) beliefs_[k].partner_position[j] = members_[j].agent.get().position();
    initialised_ = true;
  }
  for (std::size_t k = 0; k < members_.size(); ++k) {
    if (pending_path_.contains(k) || now >= beliefs_[k].next_path_share) broadcastPath(now, k);
  }
  pending_path_.clear();
  for (std::size_t k = 0; k < members_.size(); ++k) {
    deliver(now, k);
    if (now >= beliefs_[k].next_interaction) interact(now, k);
    updateAssigned(k);
  }
}

}  // namespace parallax::fleet
