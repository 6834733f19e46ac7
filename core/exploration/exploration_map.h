#pragma once
// Everything the planner knows about the world, updated together from depth observations:
// the occupancy map, its ESDF, the hgrid and the frontier structure with viewpoint pairs.
// One instance lives in the base node (core/fleet) and serves every drone.
//
// Thread contract: thread-compatible.

#include <memory>
#include <span>

#include "core/common/params.h"
#include "core/common/time.h"
#include "core/exploration/frontier_structure.h"
#include "core/exploration/pair_sampler.h"
#include "core/map/depth_alignment.h"
#include "core/map/esdf.h"
#include "core/map/hgrid.h"
#include "core/map/occupancy_map.h"

namespace parallax::exploration {

struct ExplorationMapParams {
  map::OccupancyMapParams map;
  map::EsdfParams esdf;
  map::DepthAlignmentParams alignment;  // fit each image to the map before inserting it
  map::HGridParams hgrid;
  FrontierParams frontier;
  PairSamplerParams pairs;
  // A rebuild's changes closer than this are propagated together: one box around all of them
  // (they lie along the corrected flight) would re-detect and re-sample every frontier in it.
  double rebuild_region_m = 1.0;
  // A rebuild keeps free what was free and the corrected inputs leave unknown: the corrected
  // rays cover the fringe of the known space a little differently, and every voxel lost there
  // would be a new frontier (seed 1: 503 voxels from a 7 cm correction, and the drone went back
  // to view them). Surfaces are not kept: a copy mapped with the drifted poses must go.
  bool rebuild_keeps_free = true;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// Wall time of each stage of one integration, for the timing report and benchmarks.
struct IntegrationTiming {
  double insert_ms = 0.0;
  double esdf_ms = 0.0;
  double hgrid_ms = 0.0;
  double frontier_ms = 0.0;  // detection + pair sampling and scoring
  double sample_ms = 0.0;    // of which pair sampling and scoring
  double align_ms = 0.0;
  map::DepthAlignment alignment;  // the correction the image was inserted with (alignment.enabled)
  std::size_t changed_voxels = 0;
  std::size_t newly_known = 0;  // of which unknown before: the explored volume the image added
  FrontierUpdateStats frontiers;
};

/// One input of the map as it was inserted, kept so that the map can be rebuilt when the
/// poses are corrected (a loop closure of the odometry).
struct MapInput {
  enum class Kind : std::uint8_t { kDepth, kTraversed, kBodyClear };
  Kind kind = Kind::kDepth;
  std::shared_ptr<const DepthImage> depth;   // kDepth
  Pose T_W_C = Pose::Identity();             // kDepth: the pose it went in with (after alignment)
  double depth_scale = 1.0;                  // kDepth: the alignment's scale
  Vec3 bottom = Vec3::Zero();                // kTraversed: the capsule; kBodyClear: the body's centre
  Vec3 top = Vec3::Zero();
  double radius_m = 0.0;
  TimePoint stamp;                           // when the pose was estimated for (the camera frame, the body)

  void shift(const Vec3& d_W);
};

class ExplorationMap {
 public:
  ExplorationMap(const Vec3& box_min, const Vec3& box_max, const geometry::CameraIntrinsics& camera,
                 double gimbal_pitch_down_rad, const ExplorationMapParams& params);

  IntegrationTiming integrateDepth(const DepthImage& depth, const Pose& T_W_C,
                                   const geometry::CameraIntrinsics& intrinsics);
  /// Space the drone's body flew through, seen by no camera (OccupancyMap::markTraversed).
  IntegrationTiming integrateTraversed(const Vec3& bottom, const Vec3& top, double radius);
  /// Occupied voxels within `radius` of a body that is there become free (OccupancyMap::clearOccupied).
  IntegrationTiming clearBodySpace(const Vec3& centre, double radius);

  /// Replaces the occupancy map by one built from `inputs`, in their order and with their poses
  /// (no alignment is run again: each image goes in as it did, with the pose it had plus any
  /// correction since), and updates the ESDF, hgrid and frontiers where the two maps differ.
  /// Frontiers in changed space get new ids. Counts as a depth integration.
  IntegrationTiming rebuild(std::span<const MapInput> inputs, const geometry::CameraIntrinsics& intrinsics);

  /// Depth images integrated so far: lets a planner tell whether the map changed since.
  std::uint64_t depthIntegrations() const { return depth_integrations_; }
  const map::OccupancyMap& map() const { return *map_; }
  const map::Esdf& esdf() const { return *esdf_; }
  const map::HGrid& hgrid() const { return *hgrid_; }
  const FrontierStructure& frontiers() const { return *frontiers_; }
  FrontierStructure& frontiers() { return *frontiers_; }
  const PairSampler& sampler() const { return *sampler_; }
  const ExplorationMapParams& params() const { return params_; }

 private:
  // ESDF, hgrid and frontiers after a map change; fills the timing of those stages.
  void propagate(const map::MapChanges& changes, IntegrationTiming& timing);
  ExplorationMapParams params_;
  Vec3 box_min_, box_max_;
  std::unique_ptr<map::OccupancyMap> map_;
  std::unique_ptr<map::Esdf> esdf_;
  std::unique_ptr<map::HGrid> hgrid_;
  std::unique_ptr<PairSampler> sampler_;
  std::unique_ptr<FrontierStructure> frontiers_;
  std::uint64_t depth_integrations_ = 0;
};

}  // namespace parallax::exploration
