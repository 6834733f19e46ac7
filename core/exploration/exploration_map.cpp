#include "core/exploration/exploration_map.h"

#include <algorithm>
#include <span>

#include <chrono>

#include "core/common/stopwatch.h"

namespace parallax::exploration {
namespace {

// `depth` with every depth times `scale` (in `buffer`), or `depth` itself when the scale is 1.
const DepthImage& scaledDepth(const DepthImage& depth, double scale, DepthImage& buffer) {
  if (scale == 1.0) return depth;
  buffer = depth;
  const float s = static_cast<float>(scale);
  for (float& z : std::span(buffer.data(), buffer.size())) z *= s;  // 0 and +inf stay
  return buffer;
}

}  // namespace

void ExplorationMapParams::visit(ParamVisitor& v) {
  visitGroup(v, "map", map);
  visitGroup(v, "esdf", esdf);
  visitGroup(v, "alignment", alignment);
  visitGroup(v, "hgrid", hgrid);
  visitGroup(v, "frontier", frontier);
  visitGroup(v, "pairs", pairs);
  v.value("rebuild_region_m", rebuild_region_m, ParamRange::positive());
  v.value("rebuild_keeps_free", rebuild_keeps_free);
}

void ExplorationMapParams::validate() const {
  validateGroup("map", map);
  validateGroup("esdf", esdf);
  validateGroup("alignment", alignment);
  validateGroup("hgrid", hgrid);
  validateGroup("frontier", frontier);
  validateGroup("pairs", pairs);
}

ExplorationMap::ExplorationMap(const Vec3& box_min, const Vec3& box_max, const geometry::CameraIntrinsics& camera,
                               double gimbal_pitch_down_rad, const ExplorationMapParams& params)
    : params_(params), box_min_(box_min), box_max_(box_max) {
  validateParams(params_);
  map_ = std::make_unique<map::OccupancyMap>(box_min, box_max, params_.map);
  esdf_ = std::make_unique<map::Esdf>(*map_, params_.esdf);
  hgrid_ = std::make_unique<map::HGrid>(*map_, params_.hgrid);
  sampler_ = std::make_unique<PairSampler>(*map_, *esdf_, camera, gimbal_pitch_down_rad, params_.pairs);
  frontiers_ = std::make_unique<FrontierStructure>(*map_, *sampler_, params_.frontier);
}

IntegrationTiming ExplorationMap::integrateDepth(const DepthImage& depth, const Pose& T_W_C,
                                                 const geometry::CameraIntrinsics& intrinsics) {
  ++depth_integrations_;
  IntegrationTiming t;
  const auto ta = SteadyClock::now();
  const DepthImage* inserted = &depth;
  Pose T_insert = T_W_C;
  DepthImage scaled;
  if (params_.alignment.enabled) {
    t.alignment = map::alignDepthToMap(depth, T_W_C, intrinsics, *map_, *esdf_, params_.alignment);
    if (t.alignment.applied) {
      T_insert = t.alignment.T_W_C;
      inserted = &scaledDepth(depth, t.alignment.scale, scaled);
    }
  }
  const auto t0 = SteadyClock::now();
  t.align_ms = msBetween(ta, t0);
  const map::MapChanges changes = map_->insertDepth(*inserted, T_insert, intrinsics);
  t.insert_ms = msBetween(t0, SteadyClock::now());
  propagate(changes, t);
  return t;
}

void MapInput::shift(const Vec3& d_W) {
  T_W_C.translation() += d_W;
  bottom += d_W;
  top += d_W;
}

IntegrationTiming ExplorationMap::rebuild(std::span<const MapInput> inputs, const geometry::CameraIntrinsics& intrinsics) {
  ++depth_integrations_;
  IntegrationTiming t;
  const auto t0 = SteadyClock::now();
  map::OccupancyMap fresh(box_min_, box_max_, params_.map);
  DepthImage scaled;
  for (const MapInput& in : inputs) {
    switch (in.kind) {
      case MapInput::Kind::kDepth: {
        if (!in.depth) break;
        fresh.insertDepth(scaledDepth(*in.depth, in.depth_scale, scaled), in.T_W_C, intrinsics);
        break;
      }
      case MapInput::Kind::kTraversed: fresh.markTraversed(in.bottom, in.top, in.radius_m); break;
      case MapInput::Kind::kBodyClear: fresh.clearOccupied(in.bottom, in.radius_m); break;
    }
  }
  if (params_.rebuild_keeps_free) fresh.keepFreeFrom(*map_);
  const map::MapChanges changes = map_->differenceTo(fresh);
  *map_ = std::move(fresh);  // in place: the ESDF, the planners and the frontiers keep their reference
  t.insert_ms = msBetween(t0, SteadyClock::now());
  const int block = std::max(1, static_cast<int>(std::lround(params_.rebuild_region_m / map_->grid().resolution())));
  for (const map::MapChanges& region : map::splitByRegion(changes, map_->grid(), block)) propagate(region, t);
  return t;
}

IntegrationTiming ExplorationMap::integrateTraversed(const Vec3& bottom, const Vec3& top, double radius) {
  IntegrationTiming t;
  const auto t0 = SteadyClock::now();
  const map::MapChanges changes = map_->markTraversed(bottom, top, radius);
  t.insert_ms = msBetween(t0, SteadyClock::now());
  propagate(changes, t);
  return t;
}

IntegrationTiming ExplorationMap::clearBodySpace(const Vec3& centre, double radius) {
  IntegrationTiming t;
  const auto t0 = SteadyClock::now();
  const map::MapChanges changes = map_->clearOccupied(centre, radius);
  t.insert_ms = msBetween(t0, SteadyClock::now());
  if (!changes.changed.empty()) propagate(changes, t);
  return t;
}

void ExplorationMap::propagate(const map::MapChanges& changes, IntegrationTiming& t) {
  const auto t1 = SteadyClock::now();
  esdf_->update(changes);
  const auto t2 = SteadyClock::now();
  hgrid_->update(changes);
  const auto t3 = SteadyClock::now();
  const FrontierUpdateStats frontiers = frontiers_->update(changes);
  std::vector<std::pair<int, Vec3>> means;
  for (const auto& [id, f] : frontiers_->frontiers()) {
    if (!f.dormant) means.emplace_back(id, f.mean);
  }
  hgrid_->assignFrontiers(means);
  const auto t4 = SteadyClock::now();
  // Accumulated: a rebuild propagates its changes region by region into one timing.
  t.esdf_ms += msBetween(t1, t2);
  t.hgrid_ms += msBetween(t2, t3);
  t.frontier_ms += msBetween(t3, t4);
  t.sample_ms += frontiers.sample_ms;
  t.frontiers.removed += frontiers.removed;
  t.frontiers.added += frontiers.added;
  t.frontiers.revived += frontiers.revived;
  t.frontiers.lattice_revived += frontiers.lattice_revived;
  t.frontiers.detect_ms += frontiers.detect_ms;
  t.frontiers.sample_ms += frontiers.sample_ms;
  t.frontiers.active = frontiers.active;  // counts of the structure, not of the change
  t.frontiers.dormant = frontiers.dormant;
  t.changed_voxels += changes.changed.size();
  t.newly_known += static_cast<std::size_t>(std::count_if(changes.changed.begin(), changes.changed.end(), [](const auto& c) {
    return c.before == map::VoxelState::kUnknown && c.after != map::VoxelState::kUnknown;
  }));
}

}  // namespace parallax::exploration
