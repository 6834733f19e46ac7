#include "core/trajectory/yaw_aware_astar.h"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <unordered_map>

#include "core/common/check.h"

namespace parallax::trajectory {

void YawAwareAStarParams::visit(ParamVisitor& v) {
  v.value("resolution_m", resolution_m);
  v.value("yaw_bins", yaw_bins);
  v.value("max_yaw_bins_per_step", max_yaw_bins_per_step);
  v.value("half_fov_rad", half_fov_rad);
  v.value("fov_margin_rad", fov_margin_rad);
  v.value("clearance_m", clearance_m);
  v.value("start_clearance_m", start_clearance_m);
  v.value("unknown_clearance_m", unknown_clearance_m);
  v.value("start_relief_radius_m", start_relief_radius_m);
  v.value("yaw_weight_m_per_rad", yaw_weight_m_per_rad);
  v.value("goal_yaw_tolerance_rad", goal_yaw_tolerance_rad);
  v.value("max_expansions", max_expansions);
  v.value("heuristic_weight", heuristic_weight);
  v.value("heuristic_margin_m", heuristic_margin_m);
  v.value("heuristic_max_cells", heuristic_max_cells);
  v.value("max_climb_ratio", max_climb_ratio);
}

void YawAwareAStarParams::validate() const {
  checkRange("resolution_m", resolution_m, 0.02, 2.0);
  checkRange("yaw_bins", yaw_bins, 4, 360);
  checkRange("max_yaw_bins_per_step", max_yaw_bins_per_step, 1, yaw_bins / 4);
  checkRange("half_fov_rad", half_fov_rad, 0.05, std::numbers::pi);
  checkRange("fov_margin_rad", fov_margin_rad, 0.0, half_fov_rad);
  checkNonNegative("clearance_m", clearance_m);
  checkRange("start_clearance_m", start_clearance_m, 0.0, clearance_m);
  checkNonNegative("unknown_clearance_m", unknown_clearance_m);
  checkNonNegative("start_relief_radius_m", start_relief_radius_m);
  checkNonNegative("yaw_weight_m_per_rad", yaw_weight_m_per_rad);
  checkPositive("goal_yaw_tolerance_rad", goal_yaw_tolerance_rad);
  checkRange("max_expansions", max_expansions, 1, 100000000);
  checkRange("heuristic_weight", heuristic_weight, 1.0, 100.0);
  checkNonNegative("heuristic_margin_m", heuristic_margin_m);
  checkRange("heuristic_max_cells", heuristic_max_cells, 0, 100000000);
  checkNonNegative("max_climb_ratio", max_climb_ratio);
}

YawAwareAStar::YawAwareAStar(const map::OccupancyMap& map, const map::Esdf& esdf, const YawAwareAStarParams& params)
    : map_(map), esdf_(esdf), params_(params) {
  params_.validate();
}

bool YawAwareAStar::traversable(const Vec3& p) const {
  if (!map_.grid().containsPoint(p) || map_.stateAt(p) != map::VoxelState::kFree) return false;
  if (std::min(esdf_.distance(p), map_.boundaryDistance(p)) < params_.clearance_m) return false;
  // Unknown space may hide a surface the ESDF does not know: probe the body's extent.
  return !map_.unknownWithin(p, params_.unknown_clearance_m);
}

bool YawAwareAStar::traversableFrom(const Vec3& p, const Vec3& start) const {
  if ((p - start).norm() > params_.start_relief_radius_m) return traversable(p);
  return map_.grid().containsPoint(p) && map_.stateAt(p) == map::VoxelState::kFree &&
         std::min(esdf_.distance(p), map_.boundaryDistance(p)) >= params_.start_clearance_m;
}


namespace {
struct Node {
  int x, y, z, yaw;
  bool operator==(const Node&) const = default;
};
// The 26 lattice steps (and the null step) as one index, (dx + 1) + 3 (dy + 1) + 9 (dz + 1).
constexpr int kDirections = 27;
int directionIndex(int dx, int dy, int dz) { return (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1); }
Eigen::Vector3i directionStep(int direction) { return {direction % 3 - 1, direction / 3 % 3 - 1, direction / 9 - 1}; }
struct NodeHash {
  std::size_t operator()(const Node& n) const {
    return (std::size_t(n.x) * 73856093u) ^ (std::size_t(n.y) * 19349663u) ^ (std::size_t(n.z) * 83492791u) ^
           (std::size_t(n.yaw) * 2654435761u);
  }
};
}  // namespace

YawPath YawAwareAStar::search(const PoseWaypoint& start, const PoseWaypoint& goal, double goal_yaw_tolerance_rad) const {
  YawPath path = searchImpl(start, goal, true, goal_yaw_tolerance_rad < 0.0 ? params_.goal_yaw_tolerance_rad : goal_yaw_tolerance_rad);
  if (goal_yaw_tolerance_rad >= std::numbers::pi && path.waypoints.size() >= 2) {
    path.waypoints.back().yaw_rad = path.waypoints[path.waypoints.size() - 2].yaw_rad;  // arrive as it flew
  }
  return path;
}

YawPath YawAwareAStar::searchPosition(const PoseWaypoint& start, const PoseWaypoint& goal) const {
  YawPath path = searchImpl(start, goal, false, params_.goal_yaw_tolerance_rad);
  for (std::size_t i = 1; i + 1 < path.waypoints.size(); ++i) path.waypoints[i].yaw_rad = start.yaw_rad;
  if (!path.waypoints.empty()) path.waypoints.back().yaw_rad = goal.yaw_rad;
  return path;
}

YawAwareAStar::DistanceField YawAwareAStar::distanceField(const Vec3& origin, int gx, int gy, int gz, const Vec3& start) const {
  DistanceField f;
  const double res = params_.resolution_m;
  const int margin = static_cast<int>(std::ceil(params_.heuristic_margin_m / res));
  f.lo = Eigen::Vector3i(std::min(0, gx), std::min(0, gy), std::min(0, gz)) - Eigen::Vector3i::Constant(margin);
  const Eigen::Vector3i hi = Eigen::Vector3i(std::max(0, gx), std::max(0, gy), std::max(0, gz)) + Eigen::Vector3i::Constant(margin);
  f.dims = hi - f.lo + Eigen::Vector3i::Ones();
  const std::size_t size = std::size_t(f.dims.x()) * f.dims.y() * f.dims.z();
  if (size > static_cast<std::size_t>(params_.heuristic_max_cells)) return DistanceField{};  // too large: straight line
  f.dist.assign(size, std::numeric_limits<double>::infinity());
  f.ok.assign(size, -1);
  std::vector<std::int8_t>& ok = f.ok;
  auto index = [&](int x, int y, int z) { return f.index(x, y, z); };
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const std::size_t g = index(gx, gy, gz);
  f.dist[g] = 0.0;
  queue.push({0.0, g});
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > f.dist[i]) continue;
    const int x = int(i % f.dims.x()) + f.lo.x();
    const int y = int((i / f.dims.x()) % f.dims.y()) + f.lo.y();
    const int z = int(i / (std::size_t(f.dims.x()) * f.dims.y())) + f.lo.z();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int nx = x + dx, ny = y + dy, nz = z + dz;
          if (nx < f.lo.x() || ny < f.lo.y() || nz < f.lo.z() || nx > hi.x() || ny > hi.y() || nz > hi.z()) continue;
          const std::size_t j = index(nx, ny, nz);
          const double nd = d + res * std::sqrt(double(dx * dx + dy * dy + dz * dz));
          if (nd >= f.dist[j]) continue;
          if (ok[j] < 0) ok[j] = traversableFrom(origin + Vec3(nx, ny, nz) * res, start) ? 1 : 0;
          if (!ok[j]) continue;
          f.dist[j] = nd;
          queue.push({nd, j});
        }
  }
  return f;
}

bool YawAwareAStar::DistanceField::contains(int x, int y, int z) const {
  return !dist.empty() && x >= lo.x() && y >= lo.y() && z >= lo.z() && x < lo.x() + dims.x() && y < lo.y() + dims.y() &&
         z < lo.z() + dims.z();
}

std::size_t YawAwareAStar::DistanceField::index(int x, int y, int z) const {
  return (std::size_t(z - lo.z()) * dims.y() + std::size_t(y - lo.y())) * dims.x() + std::size_t(x - lo.x());
}

double YawAwareAStar::DistanceField::at(int x, int y, int z) const {
  if (!contains(x, y, z)) return 0.0;
  const double d = dist[index(x, y, z)];
  return std::isfinite(d) ? d : 0.0;
}

YawPath YawAwareAStar::searchImpl(const PoseWaypoint& start, const PoseWaypoint& goal, bool yaw_aware, double yaw_tolerance) const {
  YawPath out;
  if (!traversableFrom(start.position, start.position)) {
    out.status = SearchStatus::kStartInCollision;
    return out;
  }
  if (!traversable(goal.position)) {
    out.status = SearchStatus::kGoalInCollision;
    return out;
  }
  const double res = params_.resolution_m;
  const double bin = 2.0 * std::numbers::pi / params_.yaw_bins;
  const Vec3 origin = start.position;  // lattice anchored at the start
  auto yawBin = [&](double yaw) {
    return ((static_cast<int>(std::lround(wrapAngle(yaw) / bin)) % params_.yaw_bins) + params_.yaw_bins) % params_.yaw_bins;
  };
  // Explicit Vec3: returning the Eigen expression would dangle on the temporary.
  auto position = [&](const Node& n) -> Vec3 { return origin + Vec3(n.x, n.y, n.z) * res; };
  // Per yaw bin and per lattice direction, the angles the inner loop needs (std::remainder and
  // atan2 were a quarter of a mission's CPU time when computed per neighbour).
  std::vector<double> yaw_of(params_.yaw_bins), goal_yaw_gap(params_.yaw_bins);
  for (int b = 0; b < params_.yaw_bins; ++b) {
    yaw_of[b] = wrapAngle(b * bin);
    goal_yaw_gap[b] = std::abs(angleDiff(yaw_of[b], goal.yaw_rad));
  }
  auto yawOf = [&](int b) { return yaw_of[b]; };
  const Vec3 goal_rel = (goal.position - origin) / res;
  const Node goal_node{int(std::lround(goal_rel.x())), int(std::lround(goal_rel.y())), int(std::lround(goal_rel.z())),
                       yawBin(goal.yaw_rad)};
  const double fov = params_.half_fov_rad - params_.fov_margin_rad;
  // in_view[direction x yaw_bins + bin]: a step along the lattice direction lies within the
  // FoV of yaw bin `bin`.
  std::vector<std::uint8_t> in_view(kDirections * std::size_t(params_.yaw_bins), 0);
  std::array<double, kDirections> horizontal_of{};
  for (int direction = 0; direction < kDirections; ++direction) {
    const Eigen::Vector3i d = directionStep(direction);
    const double heading = std::atan2(double(d.y()), double(d.x()));
    horizontal_of[direction] = std::hypot(double(d.x()), double(d.y()));
    for (int b = 0; b < params_.yaw_bins; ++b)
      in_view[direction * params_.yaw_bins + b] = std::abs(angleDiff(heading, yaw_of[b])) <= fov ? 1 : 0;
  }

  struct Entry {
    double f;
    double g;
    Node node;
    bool operator>(const Entry& o) const { return f > o.f; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  std::unordered_map<Node, double, NodeHash> best_g;
  std::unordered_map<Node, Node, NodeHash> parent;
  const Node s{0, 0, 0, yawBin(start.yaw_rad)};
  // The yaw-aware search is guided by the exact obstacle-aware distance to the goal, ignoring
  // yaw (a backward Dijkstra over the position lattice in a box around start and goal), the
  // "holonomic with obstacles" heuristic of hybrid A*: still a lower bound, far better than the
  // straight line around walls.
  const DistanceField field = yaw_aware ? distanceField(origin, goal_node.x, goal_node.y, goal_node.z, start.position)
                                        : DistanceField{};
  // A step is free when its end node (cached per node) and its midpoint are traversable: the
  // lattice step (0.2-0.35 m) is short against the 0.4 m clearance, and the ESDF is
  // 1-Lipschitz, so nothing fits between the samples.
  // The yaw-aware search expands one position with many yaws, each time testing the same
  // step midpoints: they are cached by their place on the half-step lattice.
  std::unordered_map<std::int64_t, bool> midpoint_free;
  auto midpointKey = [](int x2, int y2, int z2) {
    constexpr std::int64_t kOffset = std::int64_t(1) << 20;  // lattice indices stay within +-2^20
    return (std::int64_t(x2) + kOffset) | (std::int64_t(y2) + kOffset) << 21 | (std::int64_t(z2) + kOffset) << 42;
  };
  auto stepFree = [&](int x, int y, int z, const Vec3& from, const Vec3& to) {
    const Vec3 mid = 0.5 * (from + to);
    const Vec3 mid_rel = 2.0 * (mid - origin) / res;
    const auto [it, fresh] = midpoint_free.try_emplace(
        midpointKey(int(std::lround(mid_rel.x())), int(std::lround(mid_rel.y())), int(std::lround(mid_rel.z()))), false);
    if (fresh) it->second = traversableFrom(mid, start.position);
    if (!it->second) return false;
    if (!field.contains(x, y, z)) return traversableFrom(to, start.position);
    std::int8_t& c = field.ok[field.index(x, y, z)];
    if (c < 0) c = traversableFrom(to, start.position) ? 1 : 0;
    return c == 1;
  };
  // Best cost so far per node: inside the heuristic's box (where nearly all expansions are) a
  // dense array, a node beyond it in a hash map. The search looks a node up for every
  // neighbour and yaw it tries, a hundred times per expansion.
  const bool dense = !field.dist.empty();
  constexpr std::size_t kNotDense = std::numeric_limits<std::size_t>::max();
  auto denseSlot = [&](const Node& m) {
    return dense && field.contains(m.x, m.y, m.z) ? field.index(m.x, m.y, m.z) * params_.yaw_bins + m.yaw : kNotDense;
  };
  std::vector<double> dense_g(dense ? field.dist.size() * std::size_t(params_.yaw_bins) : 0,
                              std::numeric_limits<double>::infinity());
  auto bestG = [&](const Node& m) -> double {
    if (const std::size_t slot = denseSlot(m); slot != kNotDense) return dense_g[slot];
    const auto it = best_g.find(m);
    return it == best_g.end() ? std::numeric_limits<double>::infinity() : it->second;
  };
  auto setBestG = [&](const Node& m, double g) {
    if (const std::size_t slot = denseSlot(m); slot != kNotDense) {
      dense_g[slot] = g;
    } else {
      best_g[m] = g;
    }
  };
  // The parent of a node in the box as the step that reached it:
  // direction x (2 max_dyaw + 1) + yaw change + max_dyaw, below 27 x 181 (yaw_bins <= 360).
  constexpr std::uint16_t kNoParent = 0xFFFF;
  std::vector<std::uint16_t> dense_parent(dense_g.size(), kNoParent);
  const int max_dyaw = params_.max_yaw_bins_per_step;
  auto setParent = [&](const Node& m, int direction, int dyaw, const Node& from) {
    if (const std::size_t slot = denseSlot(m); slot != kNotDense) {
      dense_parent[slot] = std::uint16_t(direction * (2 * max_dyaw + 1) + dyaw + max_dyaw);
    } else {
      parent[m] = from;
    }
  };
  auto parentOf = [&](const Node& m) -> Node {
    const std::size_t slot = denseSlot(m);
    if (slot == kNotDense) return parent.at(m);
    const int code = dense_parent[slot];
    PARALLAX_CHECK(code != kNoParent);
    const Eigen::Vector3i d = directionStep(code / (2 * max_dyaw + 1));
    const int dyaw = code % (2 * max_dyaw + 1) - max_dyaw;
    return Node{m.x - d.x(), m.y - d.y(), m.z - d.z(), ((m.yaw - dyaw) % params_.yaw_bins + params_.yaw_bins) % params_.yaw_bins};
  };
  auto heuristic = [&](const Node& n) {
    double dist = (position(n) - position(goal_node)).norm();
    if (!yaw_aware) return dist;
    dist = std::max(dist, field.at(n.x, n.y, n.z));
    const double dyaw = std::max(0.0, goal_yaw_gap[n.yaw] - yaw_tolerance);
    return dist + params_.yaw_weight_m_per_rad * dyaw;
  };
  open.push({params_.heuristic_weight * heuristic(s), 0.0, s});
  setBestG(s, 0.0);
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    if (e.g > bestG(e.node) + 1e-12) continue;  // stale entry
    const Node& n = e.node;
    if (++out.expansions > params_.max_expansions) {
      out.status = SearchStatus::kExpansionLimit;
      return out;
    }
    const bool at_goal = n.x == goal_node.x && n.y == goal_node.y && n.z == goal_node.z &&
                         (!yaw_aware || goal_yaw_gap[n.yaw] <= yaw_tolerance + 0.5 * bin);
    if (at_goal) {
      std::vector<Node> chain{n};
      while (!(chain.back() == s)) chain.push_back(parentOf(chain.back()));
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) out.waypoints.push_back({position(*it), yawOf(it->yaw)});
      out.waypoints.front() = start;
      out.waypoints.back() = {goal.position, out.waypoints.back().yaw_rad};
      for (std::size_t i = 1; i < out.waypoints.size(); ++i) {
        out.length_m += (out.waypoints[i].position - out.waypoints[i - 1].position).norm();
      }
      out.status = SearchStatus::kFound;
      return out;
    }
    const Vec3 p = position(n);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && (yaw_aware || dz == 0)) continue;  // constraint 1: no rotation on the spot, no pure climbs
          const int direction = directionIndex(dx, dy, dz);
          const double horizontal = horizontal_of[direction];
          if (yaw_aware && std::abs(dz) > params_.max_climb_ratio * horizontal) continue;
          const auto inView = [&](int yaw_bin) { return in_view[direction * params_.yaw_bins + yaw_bin] != 0; };
          // Constraint 2 at the start of the step, before any collision check.
          if (yaw_aware && !inView(n.yaw)) continue;
          const Vec3 q = position(Node{n.x + dx, n.y + dy, n.z + dz, 0});
          int free = -1;  // the segment test does not depend on the yaw: once per direction, lazily
          const double step = (q - p).norm();
          for (int dyaw = yaw_aware ? -params_.max_yaw_bins_per_step : 0; dyaw <= (yaw_aware ? params_.max_yaw_bins_per_step : 0); ++dyaw) {
            const int yb = (n.yaw + dyaw + params_.yaw_bins) % params_.yaw_bins;
            // Constraint 2: the step's velocity direction inside the FoV at both ends.
            if (yaw_aware && !inView(yb)) continue;
            const Node m{n.x + dx, n.y + dy, n.z + dz, yb};
            const double g = e.g + step + params_.yaw_weight_m_per_rad * std::abs(dyaw) * bin;
            if (bestG(m) <= g) continue;
            if (free < 0) free = stepFree(n.x + dx, n.y + dy, n.z + dz, p, q) ? 1 : 0;
            if (free == 0) break;
            setBestG(m, g);
            setParent(m, direction, dyaw, n);
            open.push({g + params_.heuristic_weight * heuristic(m), g, m});
          }
        }
      }
    }
  }
  out.status = SearchStatus::kNoPath;
  return out;
}

}  // namespace parallax::trajectory
