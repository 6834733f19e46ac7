#include "core/map/occupancy_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "core/common/errors.h"
#include "core/map/point_cloud_ply.h"

namespace parallax::map {
namespace {

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }
constexpr float kUnobserved = std::numeric_limits<float>::quiet_NaN();
constexpr std::uint8_t kAllOctants = 0xFF;

// The parameters, checked before anything is sized by them.
const OccupancyMapParams& validated(const OccupancyMapParams& params) {
  validateParams(params);
  return params;
}

// Per pixel, the farthest valid depth within `radius` pixels (0 where none is valid): a voxel
// counts as hidden only behind a surface that covers the whole window, so that an outlier
// pixel of estimated depth, or a silhouette edge between the rays, hides nothing.
DepthImage farthestDepth(const DepthImage& depth, int radius) {
  const int w = depth.width(), h = depth.height();
  auto valid_max = [](float a, float b) { return (b > 0.0f && !(b <= a)) ? b : a; };  // skips 0 and NaN
  DepthImage rows(w, h, 1, 0.0f), out(w, h, 1, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float m = 0.0f;
      for (int k = std::max(0, x - radius); k <= std::min(w - 1, x + radius); ++k) m = valid_max(m, depth.at(k, y));
      rows.at(x, y) = m;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float m = 0.0f;
      for (int k = std::max(0, y - radius); k <= std::min(h - 1, y + radius); ++k) m = valid_max(m, rows.at(x, k));
      out.at(x, y) = m;
    }
  return out;
}

// Clips the segment [a, b] to the axis-aligned box [lo, hi]. Returns false when it misses.
bool clipSegment(const Vec3& lo, const Vec3& hi, Vec3& a, Vec3& b) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    double ta = (lo[i] - a[i]) / d[i], tb = (hi[i] - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  const Vec3 a0 = a;
  a = a0 + t0 * d;
  b = a0 + t1 * d;
  return true;
}

}  // namespace

struct DepthView {
  const DepthImage& farthest;  // farthestDepth() of the frame's depth image
  Pose T_C_W;
  const geometry::CameraIntrinsics& K;
};

namespace {

// The ray from origin to a measured point: a hit, or shortened to the maximum length and then
// a miss (FUEL).
InsertionRay rayTo(const Vec3& origin, const Vec3& end, double max_length_m) {
  const Vec3 d = end - origin;
  const double len = d.norm();
  if (len > max_length_m) return InsertionRay{origin + d * (max_length_m / len), false};
  return InsertionRay{end, true};
}

// The voxels from `origin` to the ray's end, each appended to `touched` once per frame; the
// end's voxel stamped as hit.
void castRay(const VoxelGrid& grid, double hit_nudge_m, const Vec3& origin, const Vec3& measured_end, bool hit,
             FrameStamps& stamps, std::vector<std::int64_t>& touched) {
  // A hit counts in the voxel hit_nudge_m on along the ray: the surface's voxel when the end
  // lies on a voxel face. The floor is the box's bottom face: a nudge out of the box is dropped.
  Vec3 end = measured_end;
  double nudge = 0.0;
  if (hit) {
    const Vec3 ray = measured_end - origin;
    const Vec3 nudged = measured_end + ray * (hit_nudge_m / std::max(ray.norm(), 1e-12));
    if (grid.containsPoint(nudged)) {
      end = nudged;
      nudge = hit_nudge_m;
    }
  }
  Vec3 a = origin, b = end;
  // The upper bound stays strictly inside the last voxel layer.
  const Vec3 hi = grid.maxCorner() - Vec3::Constant(1e-6);
  if (!clipSegment(grid.origin(), hi, a, b)) return;
  if ((b - end).squaredNorm() > 1e-12) hit = false;  // the end left the box: a miss (FUEL)

  VoxelIndex cur = grid.indexOf(a).cwiseMax(VoxelIndex::Zero()).cwiseMin(grid.dims() - VoxelIndex::Ones());
  const Vec3 d = b - a;
  const double res = grid.resolution();
  int step[3];
  double t_max[3], t_delta[3];  // ray parameter (0 at a, 1 at b) of the next face per axis
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0) {
      step[i] = 1;
      t_max[i] = (grid.origin()[i] + (cur[i] + 1) * res - a[i]) / d[i];
      t_delta[i] = res / d[i];
    } else if (d[i] < 0) {
      step[i] = -1;
      t_max[i] = (grid.origin()[i] + cur[i] * res - a[i]) / d[i];
      t_delta[i] = -res / d[i];
    } else {
      step[i] = 0;
      t_max[i] = std::numeric_limits<double>::infinity();
      t_delta[i] = std::numeric_limits<double>::infinity();
    }
  }
  // Voxels entered within a nudge of the measured end (two nudges before the walk's end) get
  // no miss: with the end on a face, rounding may step into the surface's voxel there, or the
  // nudge may cross into it beside the hit voxel.
  const double length = d.norm();
  const double t_no_miss = length > 0.0 ? 1.0 - 2.0 * nudge / length : 1.0;
  double t_entry = 0.0;
  auto touch = [&](std::int64_t addr) {
    if (stamps.touched[addr] != stamps.frame) {
      stamps.touched[addr] = stamps.frame;
      touched.push_back(addr);
    }
  };
  // The walk ends where the next face lies beyond the segment's end, not at the voxel the end
  // point rounds into: the two can disagree by rounding, and a walk that missed its end voxel
  // went on through the surface.
  const int max_steps = grid.dims().sum() + 3;
  for (int n = 0; n < max_steps; ++n) {
    const int axis = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[axis] >= 1.0) break;
    if (t_entry < t_no_miss) touch(grid.address(cur));
    t_entry = t_max[axis];
    cur[axis] += step[axis];
    t_max[axis] += t_delta[axis];
    if (!grid.contains(cur)) {  // rounding at an end on the box's face (the floor): end inside
      cur[axis] -= step[axis];
      break;
    }
  }
  const std::int64_t addr = grid.address(cur);
  touch(addr);
  if (hit) stamps.hit[addr] = stamps.frame;  // any hit in this frame wins
}

// Whether this frame shows part of the voxel at `centre` and hides no part of it that was never
// seen free; `seen`: its octants seen free so far, updated.
bool wholeVoxelSeen(std::uint8_t& seen, const Vec3& centre, double resolution, const DepthView& view,
                    const OccupancyMapParams& params) {
  if (seen == kAllOctants) return true;
  const double quarter = 0.25 * resolution;
  const auto& K = view.K;
  bool in_view = false, hidden = false;
  for (int k = 0; k < 8; ++k) {
    const Vec3 q_W = centre + quarter * Vec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    const Vec3 q_C = view.T_C_W * q_W;
    if (q_C.z() <= 0.0 || q_C.norm() > params.max_ray_length_m) continue;  // not in view
    const int u = int(std::lround(K.fx * q_C.x() / q_C.z() + K.cx));
    const int v = int(std::lround(K.fy * q_C.y() / q_C.z() + K.cy));
    if (u < 0 || v < 0 || u >= view.farthest.width() || v >= view.farthest.height()) continue;
    in_view = true;
    const float d = view.farthest.at(u, v);
    if (!(d > 0.0f)) continue;  // no depth at the pixel: no evidence either way
    const std::uint8_t bit = std::uint8_t(1u << k);
    if (std::isinf(d) || q_C.z() < double(d) * (1.0 + params.seen_tolerance_relative) + params.seen_tolerance_m) {
      seen |= bit;
    } else if (!(seen & bit)) {
      hidden = true;  // behind a nearer surface, and never seen free
    }
  }
  // A ray through the corner of a voxel at the image's border, none of whose octant centres
  // is in the image, is no sight of it: this frame must show part of the voxel.
  return in_view && !hidden;
}

}  // namespace

void OccupancyMapParams::visit(ParamVisitor& v) {
  v.value("resolution_m", resolution_m, ParamRange::between(0.01, 1.0));
  v.value("max_ray_length_m", max_ray_length_m, ParamRange::between(0.1, 100.0));
  v.value("min_depth_m", min_depth_m);
  v.value("prob_hit", prob_hit, ParamRange::between(0.5001, 0.9999));
  v.value("prob_miss", prob_miss, ParamRange::between(0.0001, 0.4999));
  v.value("prob_miss_occupied", prob_miss_occupied);
  v.value("free_requires_whole_voxel_seen", free_requires_whole_voxel_seen);
  v.value("seen_tolerance_m", seen_tolerance_m, ParamRange::between(0.0, 1.0));
  v.value("seen_tolerance_relative", seen_tolerance_relative, ParamRange::between(0.0, 0.5));
  v.value("seen_window_px", seen_window_px, ParamRange::between(0, 16));
  v.value("hit_nudge_m", hit_nudge_m);
  v.value("clamp_min", clamp_min, ParamRange::between(0.0001, 0.4999));
  v.value("clamp_max", clamp_max, ParamRange::between(0.5001, 0.9999));
  v.value("prob_occupied", prob_occupied);
  v.value("pixel_step", pixel_step, ParamRange::between(1, 32));
}

void OccupancyMapParams::validate() const {
  checkRange("min_depth_m", min_depth_m, 0.0, max_ray_length_m);
  checkRange("prob_miss_occupied", prob_miss_occupied, prob_miss, 0.4999);
  checkRange("hit_nudge_m", hit_nudge_m, 0.0, 0.1 * resolution_m);
  checkRange("prob_occupied", prob_occupied, 0.5, clamp_max);
}

void MapChanges::merge(const MapChanges& other) {
  changed.insert(changed.end(), other.changed.begin(), other.changed.end());
  touched.extend(other.touched);
}

void MapChanges::clear() {
  changed.clear();
  touched = VoxelBox{};
}

OccupancyMap::OccupancyMap(const Vec3& box_min, const Vec3& box_max, const OccupancyMapParams& params)
    : params_(validated(params)), grid_(box_min, box_max, params.resolution_m), unknown_blocks_(grid_.dims()), tree_(params_) {
  const auto n = static_cast<std::size_t>(grid_.size());
  log_odds_.assign(n, kUnobserved);
  state_.assign(n, VoxelState::kUnknown);
  stamps_.touched.assign(n, 0);
  stamps_.hit.assign(n, 0);
  once_occupied_.assign(n, 0);
  seen_octants_.assign(n, 0);
  counts_[0] = grid_.size();
  l_hit_ = logit(params_.prob_hit);
  l_miss_ = logit(params_.prob_miss);
  l_miss_occupied_ = logit(params_.prob_miss_occupied);
  l_min_ = logit(params_.clamp_min);
  l_max_ = logit(params_.clamp_max);
  l_occ_ = logit(params_.prob_occupied);
}

std::vector<MapChanges> splitByRegion(const MapChanges& changes, const VoxelGrid& grid, int block_voxels) {
  if (block_voxels < 1) throw ConfigError("splitByRegion: block_voxels must be at least 1");
  const VoxelIndex blocks = (grid.dims().array() + block_voxels - 1) / block_voxels;
  auto blockAddress = [&](const VoxelIndex& b) {
    return (std::int64_t(b.z()) * blocks.y() + b.y()) * blocks.x() + b.x();
  };
  // The changes of each block, in the order they come.
  std::unordered_map<std::int64_t, std::vector<std::size_t>> in_block;
  std::vector<VoxelIndex> block_order;
  for (std::size_t i = 0; i < changes.changed.size(); ++i) {
    const VoxelIndex b = grid.fromAddress(changes.changed[i].address) / block_voxels;
    auto [it, fresh] = in_block.try_emplace(blockAddress(b));
    if (fresh) block_order.push_back(b);
    it->second.push_back(i);
  }
  std::unordered_map<std::int64_t, int> group_of;
  std::vector<MapChanges> groups;
  for (const VoxelIndex& seed : block_order) {
    if (group_of.contains(blockAddress(seed))) continue;
    const int g = static_cast<int>(groups.size());
    groups.emplace_back();
    std::vector<VoxelIndex> stack{seed};
    group_of[blockAddress(seed)] = g;
    std::vector<std::size_t> members;
    while (!stack.empty()) {
      const VoxelIndex b = stack.back();
      stack.pop_back();
      const auto& mine = in_block.at(blockAddress(b));
      members.insert(members.end(), mine.begin(), mine.end());
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const VoxelIndex n = b + VoxelIndex(dx, dy, dz);
            if ((n.array() < 0).any() || (n.array() >= blocks.array()).any()) continue;
            const std::int64_t na = blockAddress(n);
            if (!in_block.contains(na) || group_of.contains(na)) continue;
            group_of[na] = g;
            stack.push_back(n);
          }
    }
    std::sort(members.begin(), members.end());  // the changes' own order
    for (const std::size_t i : members) {
      groups[g].changed.push_back(changes.changed[i]);
      groups[g].touched.extend(grid.fromAddress(changes.changed[i].address));
    }
  }
  return groups;
}

namespace {
void checkSameBox(const VoxelGrid& a, const VoxelGrid& b, const char* what) {
  if (a.dims() != b.dims() || (a.origin() - b.origin()).norm() > 1e-9 || a.resolution() != b.resolution()) {
    throw ConfigError(std::string("OccupancyMap::") + what + ": the maps cover different boxes");
  }
}
}  // namespace

void OccupancyMap::keepFreeFrom(const OccupancyMap& old) {
  checkSameBox(grid_, old.grid_, "keepFreeFrom");
  for (std::int64_t a = 0; a < static_cast<std::int64_t>(state_.size()); ++a) {
    if (state_[a] != VoxelState::kUnknown || old.state_[a] != VoxelState::kFree) continue;
    log_odds_[a] = old.log_odds_[a];
    once_occupied_[a] = old.once_occupied_[a];
    seen_octants_[a] = old.seen_octants_[a];
    tree_.set(grid_.center(grid_.fromAddress(a)), log_odds_[a]);
    setState(a, VoxelState::kFree);
  }
}

MapChanges OccupancyMap::differenceTo(const OccupancyMap& other) const {
  checkSameBox(grid_, other.grid_, "differenceTo");
  MapChanges out;
  for (std::int64_t a = 0; a < static_cast<std::int64_t>(state_.size()); ++a) {
    if (state_[a] == other.state_[a]) continue;
    out.changed.push_back({a, state_[a], other.state_[a]});
    out.touched.extend(grid_.fromAddress(a));
  }
  return out;
}

double OccupancyMap::probability(const VoxelIndex& v) const {
  if (!grid_.contains(v)) return 0.5;
  const float l = log_odds_[grid_.address(v)];
  return std::isnan(l) ? 0.5 : 1.0 / (1.0 + std::exp(-double(l)));
}

double OccupancyMap::knownVolume() const {
  const double r = grid_.resolution();
  return double(counts_[1] + counts_[2]) * r * r * r;
}

MapChanges OccupancyMap::insertDepth(const DepthImage& depth, const Pose& T_W_C,
                                     const geometry::CameraIntrinsics& K) {
  const int step = params_.pixel_step;
  const Mat3 R = T_W_C.linear();
  const Vec3 origin = T_W_C.translation();
  std::vector<InsertionRay> rays;
  rays.reserve(static_cast<std::size_t>(depth.width() / step + 1) * (depth.height() / step + 1));
  for (int v = 0; v < depth.height(); v += step) {
    for (int u = 0; u < depth.width(); u += step) {
      const float d = depth.at(u, v);
      if (!(d > 0.0f) || d < params_.min_depth_m) continue;  // no information (0, NaN, too near)
      const Vec3 dir_C((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      rays.push_back(rayTo(origin, origin + R * (dir_C * (std::isinf(d) ? 1e6 : double(d))), params_.max_ray_length_m));
    }
  }
  if (!params_.free_requires_whole_voxel_seen) return integrate(origin, rays, nullptr);
  const DepthImage farthest = farthestDepth(depth, params_.seen_window_px);
  const DepthView view{farthest, T_W_C.inverse(), K};
  return integrate(origin, rays, &view);
}

MapChanges OccupancyMap::insertPointCloud(std::span<const Vec3> points_W, const Vec3& origin_W) {
  std::vector<InsertionRay> rays;
  rays.reserve(points_W.size());
  for (const Vec3& p : points_W) {
    const double len = (p - origin_W).norm();
    if (!std::isfinite(len) || len < params_.min_depth_m) continue;
    rays.push_back(rayTo(origin_W, p, params_.max_ray_length_m));
  }
  return integrate(origin_W, rays, nullptr);
}

MapChanges OccupancyMap::integrate(const Vec3& origin, std::span<const InsertionRay> rays, const DepthView* view) {
  ++stamps_.frame;
  if (stamps_.frame == 0) {  // stamp wrap-around: clear and restart
    std::fill(stamps_.touched.begin(), stamps_.touched.end(), 0);
    std::fill(stamps_.hit.begin(), stamps_.hit.end(), 0);
    stamps_.frame = 1;
  }
  std::vector<std::int64_t> touched;
  touched.reserve(rays.size() * 8);
  for (const InsertionRay& r : rays) castRay(grid_, params_.hit_nudge_m, origin, r.end, r.hit, stamps_, touched);

  MapChanges changes;
  for (const std::int64_t addr : touched) {
    const bool hit = stamps_.hit[addr] == stamps_.frame;
    float l = log_odds_[addr];
    // Only a voxel's first observation needs to see it whole: once it is known, misses carve
    // it as usual (a surface mapped at a wrong pose must still be cleared; a voxel once
    // occupied resists with prob_miss_occupied).
    if (!hit && view && std::isnan(l) &&
        !wholeVoxelSeen(seen_octants_[addr], grid_.center(grid_.fromAddress(addr)), grid_.resolution(), *view, params_)) {
      continue;
    }
    if (std::isnan(l)) l = l_occ_;  // first observation starts from p_occupied (FUEL)
    const float miss = once_occupied_[addr] ? l_miss_occupied_ : l_miss_;
    const float updated = std::clamp(l + (hit ? l_hit_ : miss), l_min_, l_max_);
    const VoxelIndex v = grid_.fromAddress(addr);
    changes.touched.extend(v);
    if (updated == log_odds_[addr]) continue;  // saturated: nothing to write
    log_odds_[addr] = updated;
    tree_.set(grid_.center(v), updated);
    const VoxelState before = state_[addr];
    const VoxelState after = updated > l_occ_ ? VoxelState::kOccupied : VoxelState::kFree;
    if (after == VoxelState::kOccupied) once_occupied_[addr] = 1;
    if (after != before) {
      setState(addr, after);
      changes.changed.push_back(MapChanges::Change{addr, before, after});
    }
  }
  return changes;
}

double OccupancyMap::boundaryDistance(const Vec3& p, Vec3* gradient) const {
  const Vec3 lo = grid_.origin(), hi = grid_.maxCorner();
  const double faces[5] = {p.x() - lo.x(), hi.x() - p.x(), p.y() - lo.y(), hi.y() - p.y(), hi.z() - p.z()};
  static const Vec3 kNormals[5] = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(), -Vec3::UnitZ()};
  int best = 0;
  for (int k = 1; k < 5; ++k) {
    if (faces[k] < faces[best]) best = k;
  }
  if (gradient) *gradient = kNormals[best];
  return faces[best];
}

namespace {
// The six axes and the twelve diagonals of the axis planes, unit length.
std::array<Vec3, 18> probeDirections() {
  static constexpr double kDiagonal = std::numbers::sqrt2 / 2.0;
  static constexpr int kSigns[2] = {-1, 1};
  std::array<Vec3, 18> directions;
  int k = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int s : kSigns) directions[k++] = double(s) * Vec3::Unit(axis);
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    for (int si : kSigns)
      for (int sj : kSigns) directions[k++] = kDiagonal * (double(si) * Vec3::Unit(i) + double(sj) * Vec3::Unit(j));
  }
  return directions;
}
}  // namespace

void OccupancyMap::setState(std::int64_t address, VoxelState after) {
  const VoxelState before = state_[address];
  if (before == after) return;
  state_[address] = after;
  if (before == VoxelState::kOccupied || after == VoxelState::kOccupied) ++occupied_revision_.value;
  --counts_[static_cast<int>(before)];
  ++counts_[static_cast<int>(after)];
  if (before == VoxelState::kUnknown || after == VoxelState::kUnknown) {
    unknown_blocks_.update(grid_.fromAddress(address), before == VoxelState::kUnknown);
  }
}

bool OccupancyMap::unknownWithin(const Vec3& p, double radius) const {
  // Probes the point and 18 directions: the six axes and the twelve diagonals of the axis
  // planes. Axis probes alone miss an unknown corner diagonally beside the body (a crate's
  // edge 0.2 m away at 45 deg, measured); cube corners add little for a flat drone. Each
  // direction is probed every voxel out to the radius: a probe at the radius alone steps over
  // a one-voxel unknown layer nearer than it (the voxel behind a wall's face, never hit, that
  // a warehouse corridor left unknown between a free and an occupied layer).
  static const std::array<Vec3, 18> kDirections = probeDirections();
  // Every probe is p + d u with d <= radius and |u_i| <= 1: in the cube of the radius around p.
  // When the blocks holding that cube are all known, so is every probe.
  const VoxelIndex a = grid_.indexOf(p - Vec3::Constant(radius)), b = grid_.indexOf(p + Vec3::Constant(radius));
  if (grid_.contains(a) && grid_.contains(b) && unknown_blocks_.allKnown(a, b)) return false;
  if (state(grid_.indexOf(p)) == VoxelState::kUnknown) return true;
  const double res = grid_.resolution();
  const int steps = std::max(1, static_cast<int>(std::ceil(radius / res - 1e-9)));
  for (const Vec3& u : kDirections) {
    for (int n = 1; n <= steps; ++n) {
      if (state(grid_.indexOf(p + std::min(n * res, radius) * u)) == VoxelState::kUnknown) return true;
    }
  }
  return false;
}

MapChanges OccupancyMap::markTraversed(const Vec3& bottom, const Vec3& top, double radius) {
  return freeCapsule(bottom, top, radius, VoxelState::kUnknown);
}

MapChanges OccupancyMap::clearOccupied(const Vec3& centre, double radius) {
  return freeCapsule(centre, centre, radius, VoxelState::kOccupied);
}

MapChanges OccupancyMap::freeCapsule(const Vec3& bottom, const Vec3& top, double radius, VoxelState from) {
  MapChanges changes;
  const Vec3 r = Vec3::Constant(radius);
  const VoxelIndex lo = grid_.indexOf(bottom.cwiseMin(top) - r).cwiseMax(VoxelIndex::Zero());
  const VoxelIndex hi = grid_.indexOf(bottom.cwiseMax(top) + r).cwiseMin(grid_.dims() - VoxelIndex::Ones());
  const Vec3 axis = top - bottom;
  const double len2 = std::max(axis.squaredNorm(), 1e-12);
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const VoxelIndex v(x, y, z);
        const Vec3 c = grid_.center(v);
        const double s = std::clamp((c - bottom).dot(axis) / len2, 0.0, 1.0);
        if ((c - (bottom + s * axis)).norm() > radius) continue;
        const std::int64_t addr = grid_.address(v);
        if (state_[addr] != from) continue;
        const float l = l_occ_ + l_miss_;  // one free observation from the FUEL prior
        seen_octants_[addr] = kAllOctants;
        log_odds_[addr] = l;
        tree_.set(c, l);
        setState(addr, VoxelState::kFree);
        changes.changed.push_back(MapChanges::Change{addr, from, VoxelState::kFree});
        changes.touched.extend(v);
      }
  return changes;
}

std::vector<Vec3> OccupancyMap::occupiedCenters() const {
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(counts_[2]));
  for (std::int64_t a = 0; a < grid_.size(); ++a) {
    if (state_[a] == VoxelState::kOccupied) out.push_back(grid_.center(grid_.fromAddress(a)));
  }
  return out;
}

void saveOccupiedPly(const OccupancyMap& map, const std::filesystem::path& path) {
  const VoxelGrid& grid = map.grid();
  char comment[64];
  std::snprintf(comment, sizeof comment, "occupied voxel centres, resolution %.3f m", grid.resolution());
  writePointCloudPly(path, map.occupiedCenters(), comment, grid.origin().z(), grid.maxCorner().z());
}

}  // namespace parallax::map
