#include "core/exploration/exploration_map.h"

#include <algorithm>
#include <span>

#include <chrono>

#include "core/common/stopwatch.h"

namespace parallax::exploration {

void ExplorationMapParams::visit(ParamVisitor& v) {
  visitGroup(v, "map", map);
  visitGroup(v, "esdf", esdf);
  visitGroup(v, "alignment", alignment);
  visitGroup(v, "hgrid", hgrid);
  visitGroup(v, "frontier", frontier);
  visitGroup(v, "pairs", pairs);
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
    : params_(params) {
  params_.validate();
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
      if (t.alignment.scale != 1.0) {
        scaled = depth;
        const float s = static_cast<float>(t.alignment.scale);
        for (float& z : std::span(scaled.data(), scaled.size())) z *= s;  // 0 and +inf stay
        inserted = &scaled;
      }
    }
  }
  const auto t0 = SteadyClock::now();
  t.align_ms = msBetween(ta, t0);
  const map::MapChanges changes = map_->insertDepth(*inserted, T_insert, intrinsics);
  t.insert_ms = msBetween(t0, SteadyClock::now());
  propagate(changes, t);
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
  t.frontiers = frontiers_->update(changes);
  std::vector<std::pair<int, Vec3>> means;
  for (const auto& [id, f] : frontiers_->frontiers()) {
    if (!f.dormant) means.emplace_back(id, f.mean);
  }
  hgrid_->assignFrontiers(means);
  const auto t4 = SteadyClock::now();
  t.esdf_ms = msBetween(t1, t2);
  t.hgrid_ms = msBetween(t2, t3);
  t.frontier_ms = msBetween(t3, t4);
  t.sample_ms = t.frontiers.sample_ms;
  t.changed_voxels = changes.changed.size();
  t.newly_known = static_cast<std::size_t>(std::count_if(changes.changed.begin(), changes.changed.end(), [](const auto& c) {
    return c.before == map::VoxelState::kUnknown && c.after != map::VoxelState::kUnknown;
  }));
}

}  // namespace parallax::exploration
