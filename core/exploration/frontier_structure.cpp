#include "core/exploration/frontier_structure.h"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <deque>
#include <unordered_map>

#include "core/common/stopwatch.h"

namespace parallax::exploration {

using map::VoxelBox;
using map::VoxelIndex;
using map::VoxelState;

void FrontierParams::visit(ParamVisitor& v) {
  v.value("min_cluster_cells", min_cluster_cells, ParamRange::between(1, 1000000));
  v.value("max_extent_xy_m", max_extent_xy_m, ParamRange::positive());
  v.value("downsample_m", downsample_m, ParamRange::positive());
  v.value("scan_margin_m", scan_margin_m);
  v.value("min_height_m", min_height_m);
  v.value("covered_fraction", covered_fraction, ParamRange::between(0.0, 1.0));
  v.value("resample_reach_m", resample_reach_m, ParamRange::nonNegative());
}

void FrontierParams::validate() const {
  checkSize("scan_margin_m", scan_margin_m.size(), 3);
}

FrontierGeometry Frontier::geometry() const {
  FrontierGeometry g;
  g.mean = mean;
  g.normal = normal;
  g.principal = axes.col(0);
  g.extent_m = std::sqrt(std::max(0.0, eigenvalues.x())) * std::sqrt(3.0);  // uniform spread: half-length
  g.cells = downsampled;
  return g;
}

namespace {
const VoxelIndex kSix[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
}  // namespace

FrontierStructure::FrontierStructure(const map::OccupancyMap& map, const PairSampler& sampler,
                                     const FrontierParams& params)
    : map_(map), sampler_(sampler), params_(params) {
  validateParams(params_);
  owner_.assign(static_cast<std::size_t>(map_.grid().size()), -1);
}

bool FrontierStructure::isFrontierCell(const VoxelIndex& v) const {
  if (map_.state(v) != VoxelState::kFree) return false;
  if (map_.grid().center(v).z() < params_.min_height_m) return false;
  for (const VoxelIndex& d : kSix) {
    const VoxelIndex n = v + d;
    // Outside the box is not unknown space to explore.
    if (map_.grid().contains(n) && map_.state(n) == VoxelState::kUnknown) return true;
  }
  return false;
}

std::vector<const Frontier*> FrontierStructure::active() const {
  std::vector<const Frontier*> out;
  for (const auto& [id, f] : frontiers_) {
    if (!f.dormant) out.push_back(&f);
  }
  return out;
}

std::vector<const Frontier*> FrontierStructure::dormant() const {
  std::vector<const Frontier*> out;
  for (const auto& [id, f] : frontiers_) {
    if (f.dormant) out.push_back(&f);
  }
  return out;
}

const Frontier* FrontierStructure::find(int id) const {
  const auto it = frontiers_.find(id);
  return it == frontiers_.end() ? nullptr : &it->second;
}

bool FrontierStructure::isCovered(int id) const {
  const Frontier* f = find(id);
  if (f == nullptr) return true;
  std::size_t gone = 0;
  for (const std::int64_t a : f->cells) gone += !isFrontierCell(map_.grid().fromAddress(a));
  return double(gone) >= params_.covered_fraction * double(f->cells.size());
}

void FrontierStructure::removePair(int id, const ViewpointPair& pair) {
  const auto it = frontiers_.find(id);
  if (it == frontiers_.end()) return;
  auto same = [&](const ViewpointPair& p) {
    return (p.first.position - pair.first.position).norm() < 1e-9 && (p.second.position - pair.second.position).norm() < 1e-9;
  };
  std::erase_if(it->second.pairs, same);
  if (it->second.pairs.empty() && pair.sampled_by == SamplingMode::kLine) it->second.pairs = sampler_.sampleFallback(it->second.geometry());
  if (it->second.pairs.empty()) it->second.dormant = true;
}

void FrontierStructure::makeDormant(int id) {
  auto it = frontiers_.find(id);
  if (it != frontiers_.end()) it->second.dormant = true;
}

void FrontierStructure::removeInvalid(const VoxelBox& box, FrontierUpdateStats& stats) {
  const VoxelBox probe = box.inflated(1, map_.grid());  // a state change affects 6-neighbours
  for (auto it = frontiers_.begin(); it != frontiers_.end();) {
    bool valid = true;
    if (it->second.box.overlaps(probe)) {
      for (const std::int64_t a : it->second.cells) {
        if (!isFrontierCell(map_.grid().fromAddress(a))) {
          valid = false;
          break;
        }
      }
    }
    if (valid) {
      ++it;
      continue;
    }
    for (const std::int64_t a : it->second.cells) owner_[a] = -1;
    ++stats.removed;
    it = frontiers_.erase(it);
  }
}

void FrontierStructure::detectIn(const VoxelBox& scan, std::vector<Frontier>& out) {
  const map::VoxelGrid& g = map_.grid();
  std::unordered_map<std::int64_t, char> visited;
  for (int z = scan.min.z(); z <= scan.max.z(); ++z) {
    for (int y = scan.min.y(); y <= scan.max.y(); ++y) {
      for (int x = scan.min.x(); x <= scan.max.x(); ++x) {
        const VoxelIndex seed(x, y, z);
        const std::int64_t sa = g.address(seed);
        if (owner_[sa] >= 0 || visited.contains(sa) || !isFrontierCell(seed)) continue;
        // Region growing over 26-neighbours through unowned frontier cells, anywhere in the box.
        Frontier f;
        std::deque<VoxelIndex> queue{seed};
        visited[sa] = 1;
        while (!queue.empty()) {
          const VoxelIndex v = queue.front();
          queue.pop_front();
          f.cells.push_back(g.address(v));
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                if (dx == 0 && dy == 0 && dz == 0) continue;
                const VoxelIndex n = v + VoxelIndex(dx, dy, dz);
                if (!g.contains(n)) continue;
                const std::int64_t na = g.address(n);
                if (owner_[na] >= 0 || visited.contains(na) || !isFrontierCell(n)) continue;
                visited[na] = 1;
                queue.push_back(n);
              }
        }
        out.push_back(std::move(f));
      }
    }
  }
}

void FrontierStructure::computeStatistics(Frontier& f) const {
  const map::VoxelGrid& g = map_.grid();
  f.box = VoxelBox{};
  Vec3 sum = Vec3::Zero();
  Vec3 towards_unknown = Vec3::Zero();
  for (const std::int64_t a : f.cells) {
    const VoxelIndex v = g.fromAddress(a);
    f.box.extend(v);
    sum += g.center(v);
    for (const VoxelIndex& d : kSix) {
      const VoxelIndex n = v + d;
      if (g.contains(n) && map_.state(n) == VoxelState::kUnknown) towards_unknown += d.cast<double>();
    }
  }
  f.mean = sum / double(f.cells.size());
  f.box_min_W = g.origin() + f.box.min.cast<double>() * g.resolution();
  f.box_max_W = g.origin() + (f.box.max + VoxelIndex::Ones()).cast<double>() * g.resolution();
  Mat3 cov = Mat3::Zero();
  for (const std::int64_t a : f.cells) {
    const Vec3 d = g.center(g.fromAddress(a)) - f.mean;
    cov += d * d.transpose();
  }
  cov /= double(f.cells.size());
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  // Eigen sorts ascending; store descending.
  for (int i = 0; i < 3; ++i) {
    f.axes.col(i) = eig.eigenvectors().col(2 - i);
    f.eigenvalues[i] = eig.eigenvalues()[2 - i];
  }
  // The PCA normal (least spread) oriented towards unknown space. A strip-like frontier has
  // no well-defined least-spread direction; then the unknown side itself is the normal.
  Vec3 normal = f.axes.col(2);
  const Vec3 unknown_dir = towards_unknown.norm() > 1e-9 ? Vec3(towards_unknown.normalized()) : normal;
  if (normal.dot(unknown_dir) < 0) normal = -normal;
  const bool planar = f.eigenvalues[2] < 0.25 * f.eigenvalues[1];
  f.normal = (planar && std::abs(normal.dot(unknown_dir)) > 0.3) ? normal : unknown_dir;

  // Downsample on a downsample_m grid: the mean of the cells in each bin.
  std::map<std::array<int, 3>, std::pair<Vec3, int>> bins;
  for (const std::int64_t a : f.cells) {
    const Vec3 c = g.center(g.fromAddress(a));
    const std::array<int, 3> key{int(std::floor(c.x() / params_.downsample_m)), int(std::floor(c.y() / params_.downsample_m)),
                                 int(std::floor(c.z() / params_.downsample_m))};
    auto& [s, n] = bins[key];
    if (n == 0) s.setZero();
    s += c;
    ++n;
  }
  f.downsampled.clear();
  for (const auto& [key, sn] : bins) f.downsampled.push_back(sn.first / double(sn.second));
}

std::vector<Frontier> FrontierStructure::split(Frontier f) const {
  computeStatistics(f);
  const map::VoxelGrid& g = map_.grid();
  double max_d = 0.0;
  for (const Vec3& c : f.downsampled) max_d = std::max(max_d, (c - f.mean).head<2>().norm());
  if (max_d <= params_.max_extent_xy_m || f.cells.size() < 2) return {std::move(f)};
  // Principal axis of the xy covariance; cells go to the side their projection falls on.
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Vec3& c : f.downsampled) {
    const Eigen::Vector2d d = (c - f.mean).head<2>();
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);
  Frontier a, b;
  for (const std::int64_t cell : f.cells) {
    const Eigen::Vector2d d = (g.center(g.fromAddress(cell)) - f.mean).head<2>();
    (d.dot(axis) >= 0 ? a : b).cells.push_back(cell);
  }
  if (a.cells.empty() || b.cells.empty()) return {std::move(f)};
  std::vector<Frontier> out = split(std::move(a));
  for (Frontier& part : split(std::move(b))) out.push_back(std::move(part));
  return out;
}

void FrontierStructure::addFrontier(Frontier f, FrontierUpdateStats& stats) {
  f.id = next_id_++;
  if (f.box.empty()) computeStatistics(f);
  for (const std::int64_t a : f.cells) owner_[a] = f.id;
  if (static_cast<int>(f.cells.size()) < params_.min_cluster_cells) {
    f.dormant = true;  // a fragment: kept so its cells are not re-grown every update
  } else {
    const auto t = SteadyClock::now();
    f.pairs = sampler_.sample(f.geometry());
    stats.sample_ms += msSince(t);
    f.dormant = f.pairs.empty();
  }
  ++stats.added;
  frontiers_.emplace(f.id, std::move(f));
}

FrontierUpdateStats FrontierStructure::update(const map::MapChanges& changes) {
  VoxelBox changed;
  for (const auto& c : changes.changed) changed.extend(map_.grid().fromAddress(c.address));
  return refresh(changed);
}

FrontierUpdateStats FrontierStructure::refresh(const VoxelBox& changed) {
  FrontierUpdateStats stats;
  const auto t0 = SteadyClock::now();
  const int first_new_id = next_id_;
  if (!changed.empty()) {
    removeInvalid(changed, stats);
    const double r = map_.grid().resolution();
    const VoxelIndex margin(int(std::ceil(params_.scan_margin_m[0] / r)), int(std::ceil(params_.scan_margin_m[1] / r)),
                            int(std::ceil(params_.scan_margin_m[2] / r)));
    std::vector<Frontier> found;
    detectIn(changed.inflated(margin, map_.grid()), found);
    const double detect_ms = msSince(t0);
    for (Frontier& f : found) {
      if (static_cast<int>(f.cells.size()) < params_.min_cluster_cells) {
        addFrontier(std::move(f), stats);
        continue;
      }
      for (Frontier& part : split(std::move(f))) addFrontier(std::move(part), stats);
    }
    stats.detect_ms = detect_ms;
    resampleDormantNear(changed, first_new_id, stats);
  }
  for (const auto& [id, f] : frontiers_) (f.dormant ? stats.dormant : stats.active)++;
  return stats;
}

void FrontierStructure::resampleDormantNear(const VoxelBox& changed, int first_new_id, FrontierUpdateStats& stats) {
  // A frontier found when little free space was known around it may get viewpoints once the
  // space around it is mapped, although its own cells did not change: re-sample dormant
  // frontiers within reach of the change (new ones were just sampled).
  if (changed.empty()) return;
  const int reach = static_cast<int>(std::ceil(params_.resample_reach_m / map_.grid().resolution()));
  const VoxelBox near = changed.inflated(reach, map_.grid());
  for (auto& [id, f] : frontiers_) {
    if (!f.dormant || id >= first_new_id || static_cast<int>(f.cells.size()) < params_.min_cluster_cells) continue;
    if (!near.overlaps(f.box)) continue;
    const auto t = SteadyClock::now();
    f.pairs = sampler_.sample(f.geometry());
    stats.sample_ms += msSince(t);
    f.lattice_tried = false;  // the space around it changed: the lattice may find pairs now
    if (!f.pairs.empty()) {
      f.dormant = false;
      ++stats.revived;
    }
  }
}

FrontierUpdateStats FrontierStructure::reviveByLattice() {
  FrontierUpdateStats stats;
  const auto t = SteadyClock::now();
  for (auto& [id, f] : frontiers_) {
    if (!f.dormant || f.lattice_tried || static_cast<int>(f.cells.size()) < params_.min_cluster_cells) continue;
    f.lattice_tried = true;
    f.pairs = sampler_.sampleLattice(f.geometry());
    if (!f.pairs.empty()) {
      f.dormant = false;
      ++stats.revived;
      ++stats.lattice_revived;
    }
  }
  stats.sample_ms = msSince(t);
  for (const auto& [id, f] : frontiers_) (f.dormant ? stats.dormant : stats.active)++;
  return stats;
}

FrontierUpdateStats FrontierStructure::rebuild() {
  frontiers_.clear();
  std::fill(owner_.begin(), owner_.end(), -1);
  VoxelBox all;
  all.extend(VoxelIndex::Zero());
  all.extend(map_.grid().dims() - VoxelIndex::Ones());
  return refresh(all);
}

}  // namespace parallax::exploration
