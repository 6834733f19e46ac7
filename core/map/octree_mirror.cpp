#include "core/map/octree_mirror.h"

#include <octomap/OcTree.h>

#include <limits>

#include "core/common/errors.h"
#include "core/map/occupancy_map.h"

namespace parallax::map {

struct OctreeMirror::Tree {
  explicit Tree(double res) : octree(res) {}
  octomap::OcTree octree;
};

namespace {
octomap::point3d point(const Vec3& c) { return octomap::point3d(float(c.x()), float(c.y()), float(c.z())); }
}  // namespace

OctreeMirror::OctreeMirror(const OccupancyMapParams& params) : tree_(std::make_unique<Tree>(params.resolution_m)) {
  auto& t = tree_->octree;
  t.setProbHit(params.prob_hit);
  t.setProbMiss(params.prob_miss);
  t.setClampingThresMin(params.clamp_min);
  t.setClampingThresMax(params.clamp_max);
  t.setOccupancyThres(params.prob_occupied);
}

OctreeMirror::~OctreeMirror() = default;
OctreeMirror::OctreeMirror(OctreeMirror&&) noexcept = default;
OctreeMirror& OctreeMirror::operator=(OctreeMirror&&) noexcept = default;

void OctreeMirror::set(const Vec3& centre, float log_odds) { tree_->octree.setNodeValue(point(centre), log_odds, true); }

double OctreeMirror::logOdds(const Vec3& centre) const {
  const auto* node = tree_->octree.search(point(centre));
  return node ? node->getLogOdds() : std::numeric_limits<double>::quiet_NaN();
}

void OctreeMirror::saveBinary(const std::filesystem::path& path) const {
  tree_->octree.updateInnerOccupancy();
  if (!tree_->octree.writeBinaryConst(path.string())) throw FileError(path.string() + ": cannot write OctoMap");
}

}  // namespace parallax::map
