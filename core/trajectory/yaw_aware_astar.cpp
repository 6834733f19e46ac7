#include "core/trajectory/yaw_aware_astar.h"

#include <cstdio>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

#include "core/common/check.h"
#include "core/trajectory/clearance.h"
#include "core/trajectory/paged_array.h"

namespace parallax::trajectory {

void YawAwareAStarParams::visit(ParamVisitor& v) {
  v.value("resolution_m", resolution_m, ParamRange::between(0.02, 2.0));
  v.value("yaw_bins", yaw_bins, ParamRange::between(4, 360));
  v.value("max_yaw_bins_per_step", max_yaw_bins_per_step);
  v.value("half_fov_rad", half_fov_rad, ParamRange::between(0.05, std::numbers::pi));
  v.value("fov_margin_rad", fov_margin_rad);
  v.value("clearance_m", clearance_m, ParamRange::nonNegative());
  v.value("start_clearance_m", start_clearance_m);
  v.value("unknown_clearance_m", unknown_clearance_m, ParamRange::nonNegative());
  v.value("start_relief_radius_m", start_relief_radius_m, ParamRange::nonNegative());
  v.value("start_relief_tolerance_m", start_relief_tolerance_m, ParamRange::nonNegative());
  v.value("yaw_weight_m_per_rad", yaw_weight_m_per_rad, ParamRange::nonNegative());
  v.value("goal_yaw_tolerance_rad", goal_yaw_tolerance_rad, ParamRange::positive());
  v.value("max_expansions", max_expansions, ParamRange::between(1, 100000000));
  v.value("heuristic_weight", heuristic_weight, ParamRange::between(1.0, 100.0));
  v.value("heuristic_margin_m", heuristic_margin_m, ParamRange::nonNegative());
  v.value("heuristic_max_cells", heuristic_max_cells, ParamRange::between(0, 100000000));
  v.value("free_space_radius_m", free_space_radius_m);
  v.value("unreachable_probe_after", unreachable_probe_after, ParamRange::between(1, 100000000));
  v.value("unreachable_probe_states", unreachable_probe_states, ParamRange::between(0, 100000000));
  v.value("approach_probe_states", approach_probe_states, ParamRange::between(0, 100000000));
  v.value("free_space_margin_m", free_space_margin_m);
  v.value("max_climb_ratio", max_climb_ratio, ParamRange::nonNegative());
}

void YawAwareAStarParams::validate() const {
  checkRange("max_yaw_bins_per_step", max_yaw_bins_per_step, 1, yaw_bins / 4);
  checkRange("fov_margin_rad", fov_margin_rad, 0.0, half_fov_rad);
  checkRange("start_clearance_m", start_clearance_m, 0.0, clearance_m);
  checkRange("free_space_radius_m", free_space_radius_m, 0.0, 100.0 * resolution_m);
  checkRange("free_space_margin_m", free_space_margin_m, 0.0, 50.0 * resolution_m);
}

namespace {
const YawAwareAStarParams& validated(const YawAwareAStarParams& p) {
  validateParams(p);  // before the lattice is built from them
  return p;
}
}  // namespace

YawAwareAStar::YawAwareAStar(const map::OccupancyMap& map, const map::Esdf& esdf, const YawAwareAStarParams& params,
                             std::shared_ptr<const FreeSpaceCostToGo> shared_cost_to_go, const SurfaceMargin* surface_margin)
    : map_(map), esdf_(esdf), margin_(surface_margin), params_(validated(params)), lattice_(params_.lattice()) {
  const int radius = static_cast<int>(std::lround(params_.free_space_radius_m / params_.resolution_m));
  const int margin = static_cast<int>(std::lround(params_.free_space_margin_m / params_.resolution_m));
  if (radius <= 0) return;
  if (shared_cost_to_go && shared_cost_to_go->solves(lattice_.params(), radius, margin)) {
    cost_to_go_ = std::move(shared_cost_to_go);
  } else {
    cost_to_go_ = std::make_shared<const FreeSpaceCostToGo>(lattice_, radius, margin);
  }
}

void YawAwareAStar::prepare() const {
  if (cost_to_go_) cost_to_go_->solveAll();
}

bool YawAwareAStar::traversable(const Vec3& p) const {
  if (!map_.grid().containsPoint(p) || map_.stateAt(p) != map::VoxelState::kFree) return false;
  if (clearanceAt(p, map_, esdf_, margin_) < params_.clearance_m) return false;
  // Unknown space may hide a surface the ESDF does not know: probe the body's extent.
  return !map_.unknownWithin(p, params_.unknown_clearance_m);
}

std::string YawAwareAStar::whyNotTraversable(const Vec3& p) const {
  if (!map_.grid().containsPoint(p)) return "outside the map";
  if (const map::VoxelState state = map_.stateAt(p); state != map::VoxelState::kFree) {
    return state == map::VoxelState::kOccupied ? "in an occupied voxel" : "in unknown space";
  }
  if (const double c = clearanceAt(p, map_, esdf_, margin_); c < params_.clearance_m) {
    char text[96];
    std::snprintf(text, sizeof text, "clearance %.2f m of %.2f m", c, params_.clearance_m);
    return text;
  }
  if (map_.unknownWithin(p, params_.unknown_clearance_m)) {
    char text[64];
    std::snprintf(text, sizeof text, "unknown space within %.2f m", params_.unknown_clearance_m);
    return text;
  }
  return {};
}

double YawAwareAStar::startRelief(const Vec3& start) const {
  return startReliefClearance(clearanceAt(start, map_, esdf_, margin_), params_.start_relief_tolerance_m, params_.start_clearance_m,
                              params_.clearance_m);
}

bool YawAwareAStar::traversableFrom(const Vec3& p, const Vec3& start, double relief) const {
  if ((p - start).norm() > params_.start_relief_radius_m) return traversable(p);
  // Near the start the clearance may be the start's own (startRelief), the trajectory check's
  // rule: an absolute 0.25 m let the search creep towards a wall the drone hovered 0.42 m
  // from, which the check then refused (a way home lost at 0.3999 m).
  return map_.grid().containsPoint(p) && map_.stateAt(p) == map::VoxelState::kFree &&
         clearanceAt(p, map_, esdf_, margin_) >= relief;
}


namespace {
struct Node {
  int x, y, z, yaw;
  bool operator==(const Node&) const = default;
};
}  // namespace

YawPath YawAwareAStar::search(const PoseWaypoint& start, const PoseWaypoint& goal, double goal_yaw_tolerance_rad,
                              int max_expansions) const {
  YawPath path = searchImpl(start, goal, true, goal_yaw_tolerance_rad < 0.0 ? params_.goal_yaw_tolerance_rad : goal_yaw_tolerance_rad,
                            max_expansions);
  if (goal_yaw_tolerance_rad >= std::numbers::pi && path.waypoints.size() >= 2) {
    path.waypoints.back().yaw_rad = path.waypoints[path.waypoints.size() - 2].yaw_rad;  // arrive as it flew
  }
  return path;
}

YawPath YawAwareAStar::searchPosition(const PoseWaypoint& start, const PoseWaypoint& goal, int max_expansions) const {
  YawPath path = searchImpl(start, goal, false, params_.goal_yaw_tolerance_rad, max_expansions);
  for (std::size_t i = 1; i + 1 < path.waypoints.size(); ++i) path.waypoints[i].yaw_rad = start.yaw_rad;
  if (!path.waypoints.empty()) path.waypoints.back().yaw_rad = goal.yaw_rad;
  return path;
}

YawAwareAStar::LatticeBox YawAwareAStar::mapBox(const Vec3& origin) const {
  // A cell more on each side than the grid's extent: rounding never puts a point of the grid
  // outside the box.
  const map::VoxelGrid& grid = map_.grid();
  const double res = params_.resolution_m;
  const Vec3 lo = ((grid.origin() - origin) / res).array().floor() - 1.0;
  const Vec3 hi = ((grid.maxCorner() - origin) / res).array().ceil() + 1.0;
  LatticeBox box;
  box.lo = lo.cast<int>();
  box.dims = (hi - lo).cast<int>() + Eigen::Vector3i::Ones();
  return box;
}

bool YawAwareAStar::LatticeBox::contains(int x, int y, int z) const {
  return x >= lo.x() && y >= lo.y() && z >= lo.z() && x < lo.x() + dims.x() && y < lo.y() + dims.y() && z < lo.z() + dims.z();
}

std::size_t YawAwareAStar::LatticeBox::index(int x, int y, int z) const {
  return (std::size_t(z - lo.z()) * dims.y() + std::size_t(y - lo.y())) * dims.x() + std::size_t(x - lo.x());
}

// One search: the lattice anchored at the start, the caches and the open and closed sets.
class YawAwareAStar::Search {
 public:
  // `guided`: builds the heuristic (a search); without it the object can only probe.
  Search(const YawAwareAStar& planner, const PoseWaypoint& start, const PoseWaypoint& goal, bool yaw_aware,
         double yaw_tolerance, int max_expansions, bool guided = true);
  YawPath run();
  bool provenUnreachable(int max_states);

 private:
  struct Entry {
    double f;
    double g;
    Node node;
    bool operator>(const Entry& o) const { return f > o.f; }
  };
  static constexpr std::size_t kOutsideMap = std::numeric_limits<std::size_t>::max();
  static constexpr std::uint16_t kNoParent = 0xFFFF;

  Vec3 position(const Node& n) const { return origin_ + Vec3(n.x, n.y, n.z) * res_; }
  bool acceptsArrivalYaw(int bin) const { return !yaw_aware_ || goal_yaw_gap_[bin] <= yaw_tolerance_ + 0.5 * lattice_.binWidth(); }
  bool atGoal(const Node& n) const {
    return n.x == goal_.x && n.y == goal_.y && n.z == goal_.z && acceptsArrivalYaw(n.yaw);
  }
  // The step from -> to: its midpoint and its end node traversable (both cached).
  bool stepFree(const Node& from, const Node& to);
  bool nodeFree(const Node& n);
  DistanceField distanceField();
  // The yaw-aware step rules that do not depend on the yaw: constraint 1 (no rotation on the
  // spot: a horizontal part in every step) and the climb ratio. Forward and backward searches
  // share them, with the FoV test at both ends.
  bool translationAllowed(int direction) const {
    const auto [dx, dy, dz] = YawLattice::directionStep(direction);
    return (dx != 0 || dy != 0) && std::abs(dz) <= params_.max_climb_ratio * lattice_.horizontalCells(direction);
  }
  double stepCost(double length, int dyaw) const { return length + params_.yaw_weight_m_per_rad * std::abs(dyaw) * lattice_.binWidth(); }
  // The heuristic's parts that do not depend on the yaw, for one cell.
  struct CellTerms {
    std::size_t slot0;  // the slot of yaw bin 0, or kOutsideMap
    double distance;    // max of the straight line and the obstacle-aware distance
  };
  CellTerms cellTerms(const Node& cell) const;
  double heuristic(const CellTerms& c, const Node& n) const;
  double heuristic(const Node& n) const { return heuristic(cellTerms(n), n); }
  std::size_t slotOf(const CellTerms& c, int yaw) const {
    return c.slot0 == kOutsideMap ? kOutsideMap : c.slot0 + (yaw_aware_ ? yaw : 0);
  }
  std::size_t slotOf(const Node& m) const { return slotOf(cellTerms(m), m.yaw); }
  double bestG(std::size_t slot) const;
  void setBestG(std::size_t slot, double g);
  void setParent(std::size_t slot, int direction, int dyaw);
  Node parentOf(const Node& m) const;
  void push(const Node& m, double g) { open_.push({g + params_.heuristic_weight * heuristic(m), g, m}); }
  void expand(const Entry& e);
  YawPath path(const Node& last);

  const YawAwareAStar& planner_;
  const YawAwareAStarParams& params_;
  const YawLattice& lattice_;
  const PoseWaypoint start_pose_, goal_pose_;
  const bool yaw_aware_;
  const int max_expansions_;
  const double yaw_tolerance_, res_;
  const Vec3 origin_;  // lattice anchored at the start
  const double start_relief_;  // the clearance required near the start (startRelief)
  // Every traversable node lies in the map's box: the best costs, parents and caches are dense
  // arrays over it (hash maps were half a position search's time), one slot per yaw bin in
  // the yaw-aware search. Midpoints live on the half-step lattice, a box twice as fine.
  const LatticeBox map_box_, midpoint_box_;
  const std::size_t states_per_cell_;
  std::vector<double> goal_yaw_gap_;
  Node start_{}, goal_{};
  DistanceField field_;
  GoalCostToGo turning_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
  PagedArray<double> best_g_;
  PagedArray<std::uint16_t> parent_;
  PagedArray<std::int8_t> node_free_, midpoint_free_;  // -1: not tested yet
  // The states known to reach the goal (provenUnreachable), kept between probes.
  struct BackwardSet {
    PagedArray<std::uint8_t> reached;  // per slot; empty until the first probe
    std::vector<Node> pending;         // reached, predecessors not enumerated yet
    int size = 0;
  };
  BackwardSet backward_;
};

YawAwareAStar::Search::Search(const YawAwareAStar& planner, const PoseWaypoint& start, const PoseWaypoint& goal,
                              bool yaw_aware, double yaw_tolerance, int max_expansions, bool guided)
    : planner_(planner), params_(planner.params_), lattice_(planner.lattice_), start_pose_(start), goal_pose_(goal),
      yaw_aware_(yaw_aware),
      max_expansions_(max_expansions > 0 ? std::min(max_expansions, planner.params_.max_expansions) : planner.params_.max_expansions),
      yaw_tolerance_(yaw_tolerance), res_(params_.resolution_m), origin_(start.position),
      start_relief_(planner.startRelief(start.position)),
      map_box_(planner.mapBox(origin_)),
      midpoint_box_{2 * map_box_.lo - Eigen::Vector3i::Ones(), 2 * map_box_.dims + Eigen::Vector3i::Ones()},
      states_per_cell_(yaw_aware ? std::size_t(params_.yaw_bins) : 1),
      goal_yaw_gap_(params_.yaw_bins),
      best_g_(map_box_.size() * states_per_cell_, std::numeric_limits<double>::infinity()),
      parent_(best_g_.size(), kNoParent),
      node_free_(map_box_.size(), -1),
      midpoint_free_(midpoint_box_.size(), -1) {
  // The angles the inner loop needs come from the lattice's tables (std::remainder and atan2
  // were a quarter of a mission's CPU time when computed per neighbour).
  std::vector<int> goal_bins;  // the arrival yaws the goal test accepts; empty: any
  for (int b = 0; b < params_.yaw_bins; ++b) {
    goal_yaw_gap_[b] = std::abs(angleDiff(lattice_.yawOf(b), goal.yaw_rad));
    if (acceptsArrivalYaw(b)) goal_bins.push_back(b);
  }
  if (int(goal_bins.size()) == params_.yaw_bins) goal_bins.clear();
  const Vec3 goal_rel = (goal.position - origin_) / res_;
  goal_ = Node{int(std::lround(goal_rel.x())), int(std::lround(goal_rel.y())), int(std::lround(goal_rel.z())),
               lattice_.binOf(goal.yaw_rad)};
  start_ = Node{0, 0, 0, lattice_.binOf(start.yaw_rad)};
  if (!yaw_aware_ || !guided) return;
  // The yaw-aware search is guided by the exact obstacle-aware distance to the goal, ignoring
  // yaw (a backward Dijkstra over the position lattice in a box around start and goal), the
  // "holonomic with obstacles" heuristic of hybrid A*: still a lower bound, far better than the
  // straight line around walls; and by the free-space cost of turning, its "non-holonomic
  // without obstacles" heuristic.
  field_ = distanceField();
  if (planner_.cost_to_go_) turning_ = planner_.cost_to_go_->towards(goal_bins);
}

// A step is free when its end node and its midpoint are traversable: the lattice step
// (0.2-0.35 m) is short against the 0.4 m clearance, and the ESDF is 1-Lipschitz, so nothing
// fits between the samples. The yaw-aware search expands one position with many yaws, each
// time testing the same step midpoints and end nodes: both are cached.
bool YawAwareAStar::Search::stepFree(const Node& from, const Node& to) {
  // On the half-step lattice the midpoint's index is the sum of the ends'.
  const int mx = from.x + to.x, my = from.y + to.y, mz = from.z + to.z;
  const Vec3 mid = 0.5 * (position(from) + position(to));
  if (!midpoint_box_.contains(mx, my, mz)) return false;  // an end outside the map
  std::int8_t& m = midpoint_free_.at(midpoint_box_.index(mx, my, mz));
  if (m < 0) m = planner_.traversableFrom(mid, start_pose_.position, start_relief_) ? 1 : 0;
  return m == 1 && nodeFree(to);
}

// Per cell, whatever the yaw; the distance field's Dijkstra fills the same cache.
bool YawAwareAStar::Search::nodeFree(const Node& n) {
  if (!map_box_.contains(n.x, n.y, n.z)) return false;  // outside the map: not traversable
  std::int8_t& c = node_free_.at(map_box_.index(n.x, n.y, n.z));
  if (c < 0) c = planner_.traversableFrom(position(n), start_pose_.position, start_relief_) ? 1 : 0;
  return c == 1;
}

// The heuristic's "holonomic with obstacles" part: a backward Dijkstra from the goal over the
// position lattice, in a box around start and goal, on the search's node tests.
YawAwareAStar::DistanceField YawAwareAStar::Search::distanceField() {
  const int gx = goal_.x, gy = goal_.y, gz = goal_.z;
  DistanceField f;
  const int margin = static_cast<int>(std::ceil(params_.heuristic_margin_m / res_));
  LatticeBox& box = f.box;
  box.lo = Eigen::Vector3i(std::min(0, gx), std::min(0, gy), std::min(0, gz)) - Eigen::Vector3i::Constant(margin);
  const Eigen::Vector3i hi = Eigen::Vector3i(std::max(0, gx), std::max(0, gy), std::max(0, gz)) + Eigen::Vector3i::Constant(margin);
  box.dims = hi - box.lo + Eigen::Vector3i::Ones();
  const std::size_t size = box.size();
  if (size > static_cast<std::size_t>(params_.heuristic_max_cells)) return DistanceField{};  // too large: straight line
  f.dist.assign(size, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const std::size_t g = box.index(gx, gy, gz);
  f.dist[g] = 0.0;
  queue.push({0.0, g});
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > f.dist[i]) continue;
    const int x = int(i % box.dims.x()) + box.lo.x();
    const int y = int((i / box.dims.x()) % box.dims.y()) + box.lo.y();
    const int z = int(i / (std::size_t(box.dims.x()) * box.dims.y())) + box.lo.z();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int nx = x + dx, ny = y + dy, nz = z + dz;
          if (!box.contains(nx, ny, nz)) continue;
          const std::size_t j = box.index(nx, ny, nz);
          const double nd = d + res_ * std::sqrt(double(dx * dx + dy * dy + dz * dz));
          if (nd >= f.dist[j]) continue;
          if (!nodeFree(Node{nx, ny, nz, 0})) continue;
          f.dist[j] = nd;
          queue.push({nd, j});
        }
  }
  return f;
}

YawAwareAStar::Search::CellTerms YawAwareAStar::Search::cellTerms(const Node& cell) const {
  CellTerms c{kOutsideMap, (position(cell) - position(goal_)).norm()};
  if (map_box_.contains(cell.x, cell.y, cell.z)) c.slot0 = map_box_.index(cell.x, cell.y, cell.z) * states_per_cell_;
  if (!field_.box.contains(cell.x, cell.y, cell.z)) return c;
  if (const double d = field_.dist[field_.box.index(cell.x, cell.y, cell.z)]; std::isfinite(d)) c.distance = std::max(c.distance, d);
  return c;
}

double YawAwareAStar::Search::heuristic(const CellTerms& c, const Node& n) const {
  if (!yaw_aware_) return c.distance;
  const double dyaw = std::max(0.0, goal_yaw_gap_[n.yaw] - yaw_tolerance_);
  // Hybrid A*'s max of "holonomic with obstacles" and "non-holonomic without".
  return std::max(c.distance + params_.yaw_weight_m_per_rad * dyaw, turning_.at(n.x - goal_.x, n.y - goal_.y, n.yaw));
}

double YawAwareAStar::Search::bestG(std::size_t slot) const {
  return slot == kOutsideMap ? std::numeric_limits<double>::infinity() : best_g_.get(slot);
}

void YawAwareAStar::Search::setBestG(std::size_t slot, double g) {
  PARALLAX_CHECK(slot != kOutsideMap);  // only traversable nodes are reached, all in the map
  best_g_.at(slot) = g;
}

// The parent of a node is kept as the step that reached it:
// direction x (2 max_dyaw + 1) + yaw change + max_dyaw, below 27 x 181 (yaw_bins <= 360).
void YawAwareAStar::Search::setParent(std::size_t slot, int direction, int dyaw) {
  PARALLAX_CHECK(slot != kOutsideMap);
  const int max_dyaw = params_.max_yaw_bins_per_step;
  parent_.at(slot) = std::uint16_t(direction * (2 * max_dyaw + 1) + dyaw + max_dyaw);
}

Node YawAwareAStar::Search::parentOf(const Node& m) const {
  const std::size_t slot = slotOf(m);
  PARALLAX_CHECK(slot != kOutsideMap);
  const int code = parent_.get(slot);
  PARALLAX_CHECK(code != kNoParent);
  const int max_dyaw = params_.max_yaw_bins_per_step;
  const auto [dx, dy, dz] = YawLattice::directionStep(code / (2 * max_dyaw + 1));
  const int dyaw = code % (2 * max_dyaw + 1) - max_dyaw;
  return Node{m.x - dx, m.y - dy, m.z - dz, lattice_.wrapBin(m.yaw - dyaw)};
}

void YawAwareAStar::Search::expand(const Entry& e) {
  const Node& n = e.node;
  const Vec3 p = position(n);
  const int max_dyaw = yaw_aware_ ? params_.max_yaw_bins_per_step : 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const int direction = YawLattice::directionIndex(dx, dy, dz);
        if (yaw_aware_ && !translationAllowed(direction)) continue;
        // Constraint 2 at the start of the step, before any collision check.
        if (yaw_aware_ && !lattice_.inView(direction, n.yaw)) continue;
        const Node cell{n.x + dx, n.y + dy, n.z + dz, 0};
        const Vec3 q = position(cell);
        // The segment test and the heuristic's distance do not depend on the yaw: once per
        // direction (the test lazily).
        int free = -1;
        const double step = (q - p).norm();
        const CellTerms terms = cellTerms(cell);
        for (int dyaw = -max_dyaw; dyaw <= max_dyaw; ++dyaw) {
          const Node m{cell.x, cell.y, cell.z, lattice_.wrapBin(n.yaw + dyaw)};
          // Constraint 2: the step's velocity direction inside the FoV at both ends.
          if (yaw_aware_ && !lattice_.inView(direction, m.yaw)) continue;
          const double g = e.g + stepCost(step, dyaw);
          const std::size_t slot = slotOf(terms, m.yaw);
          if (bestG(slot) <= g) continue;
          if (free < 0) free = stepFree(n, m) ? 1 : 0;
          if (free == 0) break;
          setBestG(slot, g);
          setParent(slot, direction, dyaw);
          open_.push({g + params_.heuristic_weight * heuristic(terms, m), g, m});
        }
      }
    }
  }
}

// A goal that no in-view path reaches makes the forward search flood every state it can reach,
// the whole known map, before it gives up. The set of states that can reach the goal is often
// small (a goal whose approach from behind is blocked by a wall or unknown space), so the
// forward search now and then extends an enumeration of that set, backwards from the goal
// states with the same step rules, up to `max_states` in all: a set that closes without the
// start proves that no path exists. (Letting the backward costs guide the forward search, as
// perimeter search does, cut the expansions further but flew the drone into places with no way
// on in view: three of fifteen warehouse missions failed; docs/benchmarks.md.) The position
// search enumerates cells the same way: a goal in a pocket cut off by unknown space made it
// flood the known map (60 000 cells, 60 ms) for a relaxed plan that could not exist.
bool YawAwareAStar::Search::provenUnreachable(int max_states) {
  BackwardSet& set = backward_;
  auto reach = [&](const Node& n) {
    const std::size_t slot = slotOf(n);
    PARALLAX_CHECK(slot != kOutsideMap);  // the goal, or a node a free step starts from
    if (set.reached.get(slot)) return;
    set.reached.at(slot) = 1;
    ++set.size;
    set.pending.push_back(n);
  };
  if (set.reached.empty()) {
    set.reached = PagedArray<std::uint8_t>(best_g_.size(), 0);
    if (yaw_aware_) {
      for (int b = 0; b < params_.yaw_bins; ++b)
        if (acceptsArrivalYaw(b)) reach(Node{goal_.x, goal_.y, goal_.z, b});
    } else {
      reach(Node{goal_.x, goal_.y, goal_.z, start_.yaw});  // the position search keeps the start's yaw
    }
  }
  const int max_dyaw = yaw_aware_ ? params_.max_yaw_bins_per_step : 0;
  while (!set.pending.empty()) {
    const Node m = set.pending.back();
    if (m == start_) return false;
    // A state is expanded whole or not at all, so that the enumeration can resume with it (the
    // last one may take the set a little past `max_states`).
    if (set.size >= max_states) return false;  // too many to tell yet
    set.pending.pop_back();
    for (int direction = 0; direction < YawLattice::kDirections; ++direction) {
      if (yaw_aware_ && (!translationAllowed(direction) || !lattice_.inView(direction, m.yaw))) continue;
      const auto [dx, dy, dz] = YawLattice::directionStep(direction);
      if (dx == 0 && dy == 0 && dz == 0) continue;
      const Node cell{m.x - dx, m.y - dy, m.z - dz, 0};
      int free = -1;
      for (int dyaw = -max_dyaw; dyaw <= max_dyaw; ++dyaw) {
        const Node n{cell.x, cell.y, cell.z, lattice_.wrapBin(m.yaw - dyaw)};
        if (yaw_aware_ && !lattice_.inView(direction, n.yaw)) continue;
        // The forward step n -> m's test: its midpoint and n itself free (the start cell passed
        // it before the search began).
        if (free < 0) free = stepFree(m, n) ? 1 : 0;
        if (free == 0) break;
        reach(n);
      }
    }
  }
  return true;
}

YawPath YawAwareAStar::Search::path(const Node& last) {
  YawPath out;
  std::vector<Node> chain{last};
  while (!(chain.back() == start_)) chain.push_back(parentOf(chain.back()));
  std::reverse(chain.begin(), chain.end());
  for (const Node& n : chain) out.waypoints.push_back({position(n), lattice_.yawOf(n.yaw)});
  out.waypoints.front() = start_pose_;
  out.waypoints.back() = {goal_pose_.position, out.waypoints.back().yaw_rad};
  for (std::size_t i = 1; i < out.waypoints.size(); ++i) {
    out.length_m += (out.waypoints[i].position - out.waypoints[i - 1].position).norm();
  }
  out.status = SearchStatus::kFound;
  return out;
}

YawPath YawAwareAStar::Search::run() {
  setBestG(slotOf(start_), 0.0);
  push(start_, 0.0);
  int expansions = 0;
  constexpr int kNever = -1;
  int next_probe = params_.unreachable_probe_states > 0 ? params_.unreachable_probe_after : kNever;
  auto finish = [&](YawPath out) {
    out.expansions = expansions;
    return out;
  };
  auto failed = [&](SearchStatus status) {
    YawPath out;
    out.status = status;
    return finish(out);
  };
  while (!open_.empty()) {
    const Entry e = open_.top();
    open_.pop();
    if (e.g > bestG(slotOf(e.node)) + 1e-12) continue;  // stale entry
    if (++expansions > max_expansions_) return failed(SearchStatus::kExpansionLimit);
    if (atGoal(e.node)) return finish(path(e.node));
    // Probes at 1, 2, 4, ... times `unreachable_probe_after` expansions, each allowed as many
    // states as the forward search has expanded: an unproven probe costs about what the search
    // spent so far, and a proof that needs a larger set comes once the search has earned it.
    if (expansions == next_probe) {
      const int states = std::min(expansions, params_.unreachable_probe_states);
      if (provenUnreachable(states)) return failed(SearchStatus::kNoPath);
      next_probe = states < params_.unreachable_probe_states ? 2 * expansions : kNever;
    }
    expand(e);
  }
  return failed(SearchStatus::kNoPath);
}

YawPath YawAwareAStar::searchImpl(const PoseWaypoint& start, const PoseWaypoint& goal, bool yaw_aware, double yaw_tolerance,
                                  int max_expansions) const {
  if (!traversableFrom(start.position, start.position, startRelief(start.position))) {
    YawPath out;
    out.status = SearchStatus::kStartInCollision;
    return out;
  }
  if (!traversable(goal.position)) {
    YawPath out;
    out.status = SearchStatus::kGoalInCollision;
    return out;
  }
  return Search(*this, start, goal, yaw_aware, yaw_tolerance, max_expansions).run();
}

bool YawAwareAStar::approachProvenBlocked(const PoseWaypoint& start, const PoseWaypoint& goal,
                                          double goal_yaw_tolerance_rad) const {
  // A blocked start or goal is the search's to report.
  if (params_.approach_probe_states <= 0 || !traversable(goal.position) ||
      !traversableFrom(start.position, start.position, startRelief(start.position))) {
    return false;
  }
  const double tolerance = goal_yaw_tolerance_rad < 0.0 ? params_.goal_yaw_tolerance_rad : goal_yaw_tolerance_rad;
  Search probe(*this, start, goal, true, tolerance, 0, false);
  return probe.provenUnreachable(params_.approach_probe_states);
}

}  // namespace parallax::trajectory
