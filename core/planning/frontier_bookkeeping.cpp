#include "core/planning/frontier_bookkeeping.h"

#include <algorithm>

namespace parallax::planning {

std::vector<Vec3> openCells(const exploration::Frontier& f, const exploration::ExplorationMap& map,
                            const trajectory::SurfaceMargin* margin, double min_clearance_m) {
  const map::VoxelGrid& grid = map.map().grid();
  std::vector<Vec3> open;
  for (const std::int64_t a : f.cells) {
    const Vec3 p = grid.center(grid.fromAddress(a));
    if (trajectory::clearanceAt(p, map.map(), map.esdf(), margin) >= min_clearance_m) open.push_back(p);
  }
  return open;
}

FrontierBookkeeping::FrontierBookkeeping(const FrontierLimits& limits)
    : limits_(limits), visited_places_(limits.revisit_radius_m, limits.revisit_max_normal_angle_deg) {}

void FrontierBookkeeping::countFailure(int id) {
  if (id >= 0) ++failures_[id];
}

void FrontierBookkeeping::giveUp(int id) {
  if (id < 0) return;
  int& n = failures_[id];
  n = std::max(n + 1, limits_.max_failures_per_frontier);
}

std::set<int> FrontierBookkeeping::failed() const {
  std::set<int> ids;
  for (const auto& [id, n] : failures_) ids.insert(id);
  return ids;
}

FrontierBookkeeping::Visit FrontierBookkeeping::countVisit(int id, const std::optional<exploration::FrontierPlace>& place) {
  Visit v;
  v.frontier_done = ++visits_[id] == limits_.max_pairs_per_frontier;
  if (!place) return v;
  visited_places_.add(*place);
  v.place_done = visited_places_.pairsAt(*place) == limits_.max_pairs_per_frontier;
  return v;
}

std::set<int> FrontierBookkeeping::flownOut() const {
  std::set<int> ids;
  for (const auto& [id, n] : visits_)
    if (n >= limits_.max_pairs_per_frontier) ids.insert(id);
  return ids;
}

bool FrontierBookkeeping::placeDone(const exploration::Frontier& f) const {
  return visited_places_.pairsAt({f.mean, f.normal}) >= limits_.max_pairs_per_frontier;
}

std::set<int> FrontierBookkeeping::excluded(const exploration::FrontierStructure& frontiers) const {
  std::set<int> excluded;
  for (const auto& [id, n] : failures_) {
    if (n >= limits_.max_failures_per_frontier) excluded.insert(id);
  }
  // A frontier keeps its id while it does not change: pairs that left it as it was would be
  // flown again and again (measured: one drone flew the same pair 60 times in the warehouse).
  const std::set<int> flown = flownOut();
  excluded.insert(flown.begin(), flown.end());
  // Each pair may change such a frontier a little, and a changed frontier gets a new id: the
  // place counts too.
  for (const exploration::Frontier* f : frontiers.active()) {
    if (placeDone(*f)) excluded.insert(f->id);
  }
  return excluded;
}

FrontiersLeft FrontierBookkeeping::left(const exploration::ExplorationMap& map, const trajectory::SurfaceMargin* margin,
                                        double min_clearance_m) const {
  FrontiersLeft left;
  const std::set<int> given_up = flownOut();
  for (const exploration::Frontier* f : map.frontiers().active()) {
    const int cells = static_cast<int>(f->cells.size());
    const auto failed = failures_.find(f->id);
    if (failed != failures_.end() && failed->second >= limits_.max_failures_per_frontier) {
      ++left.unreachable;
      left.unreachable_cells += cells;
    } else if (given_up.contains(f->id) || placeDone(*f)) {
      ++left.given_up;
      left.given_up_cells += cells;
    }
  }
  for (const exploration::Frontier* f : map.frontiers().dormant()) {
    ++left.dormant;
    left.dormant_cells += static_cast<int>(f->cells.size());
    const int open = static_cast<int>(openCells(*f, map, margin, min_clearance_m).size());
    left.dormant_open_cells += open;
    left.dormant_open += open > 0;
    left.largest_dormant_open_cells = std::max(left.largest_dormant_open_cells, open);
  }
  return left;
}

}  // namespace parallax::planning
