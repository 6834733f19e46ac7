#pragma once
// Probabilistic occupancy map of the exploration box, on OctoMap.
//
// The OctoMap tree holds the log-odds and is what gets saved (.bt). Because exploration
// queries voxels millions of times per planning step, the map also keeps a dense mirror of
// the log-odds and of the three-valued state for the box; both are updated together and the
// tree is only written where a value changes. Insertion follows FUEL's rules: per frame every
// voxel is updated once (any hit wins), rays beyond the maximum length are shortened and end
// in a miss, and a voxel's first observation starts from logit(p_occupied) so that one
// observation decides between free and occupied.
//
// Thread contract: thread-compatible. Readers on other threads use snapshots.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "core/common/image.h"
#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/geometry/camera_model.h"
#include "core/map/octree_mirror.h"
#include "core/map/unknown_blocks.h"
#include "core/map/voxel_grid.h"

namespace parallax::map {

enum class VoxelState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct OccupancyMapParams {
  double resolution_m = 0.1;       // FUEL sdf_map/resolution
  double max_ray_length_m = 4.5;   // FUEL max_ray_length
  double min_depth_m = 0.2;        // FUEL depth_filter_mindist: nearer depths are dropped
  double prob_hit = 0.65;          // FUEL p_hit
  double prob_miss = 0.45;         // FUEL p_miss is 0.35; weaker misses keep thin surfaces seen at
                                   // grazing angles (a shelf top, a pillar's edge) from being carved free
  // A miss on a voxel that has been occupied: a thin surface (a 5 cm shelf plate in a 10 cm
  // voxel) seen edge-on or from below gets rays through the rest of its voxel in every frame
  // and only a few hits; with prob_miss four such frames cleared a plate the drone then flew
  // into. Once a surface is seen, it takes about 16 frames seen through to clear it.
  double prob_miss_occupied = 0.49;
  // A depth image's miss on an unknown voxel counts only when no part of the voxel that the
  // image shows lies behind a nearer surface: each of its eight octant centres is out of view,
  // has no depth, or lies in front of the depth at its pixel (in this frame or an earlier one),
  // and one at least is in the image. A 5 cm plate fills half of its 10 cm voxel; a camera level with the half below it sees under the plate
  // along whole rows of voxels and hits it almost never, so plain misses turned the plate's
  // voxels free and a viewpoint was sampled 0.25 m above it (warehouse seed 1,
  // docs/exploration.md). Here the octants inside the plate are in view but hidden behind the
  // plate's edge or underside: the voxels stay unknown (or occupied, once hit) until a camera
  // sees the plate. A point cloud (no image) counts every miss.
  bool free_requires_whole_voxel_seen = true;
  // An octant centre counts as seen up to this far behind the measured depth, so that a
  // surface measured a little too near (estimated depth) does not leave unknown voxels in
  // front of it: seen_tolerance_m + seen_tolerance_relative x depth.
  double seen_tolerance_m = 0.05;
  double seen_tolerance_relative = 0.02;
  int seen_window_px = 2;  // the farthest depth within this many pixels decides (= pixel_step: the rays' spacing)
  // A hit is moved this far on along its ray before its voxel is looked up. A surface on a
  // voxel face (the simulator's walls, at whole decimetres) is otherwise hit on either side of
  // the face by rounding, mostly in the voxel in front of it: that voxel is free space, and
  // rays grazing the wall on their way farther carve it free, while the voxel behind the face,
  // which holds the surface, is never hit and stays unknown. A corridor wall was mapped that
  // way up to 0.2 m behind its face, and a variant of the planner flew into it (warehouse 1).
  double hit_nudge_m = 0.001;
  double clamp_min = 0.12;         // FUEL p_min
  double clamp_max = 0.90;         // FUEL p_max
  double prob_occupied = 0.80;     // FUEL p_occ: occupied above this
  int pixel_step = 2;              // FUEL skip_pixel: every 2nd pixel in u and v

  void visit(ParamVisitor& v);
  void validate() const;
};

/// What an insertion changed: voxels whose state changed (with the old state) and the box
/// around every voxel that was updated at all.
struct MapChanges {
  struct Change {
    std::int64_t address;
    VoxelState before;
    VoxelState after;
  };
  std::vector<Change> changed;
  VoxelBox touched;
  void merge(const MapChanges& other);
  void clear();
};

/// `changes` split into groups that lie apart: blocks of `block_voxels` voxels holding a change,
/// connected through faces, edges or corners, form one group. Each group's `touched` box is
/// the box around its changes. Groups come in the order of their first change.
std::vector<MapChanges> splitByRegion(const MapChanges& changes, const VoxelGrid& grid, int block_voxels);

/// One ray of an insertion: to a hit, or shortened to the maximum length and then a miss (FUEL).
struct InsertionRay {
  Vec3 end;
  bool hit;
};
struct DepthView;  // the depth image an insertion's rays came from (occupancy_map.cpp)

/// Per-frame de-duplication of an insertion's voxels: each is updated once per frame, and any
/// hit in the frame wins.
struct FrameStamps {
  std::vector<std::uint32_t> touched;  // the frame that last touched each voxel
  std::vector<std::uint32_t> hit;      // the frame that last hit it
  std::uint32_t frame = 0;
};

class OccupancyMap {
 public:
  /// The map covers the box [box_min, box_max] (snapped outwards to the resolution).
  OccupancyMap(const Vec3& box_min, const Vec3& box_max, const OccupancyMapParams& params);

  /// Inserts a z-depth image seen from the optical frame T_W_C. Depth 0 or NaN means "no
  /// information"; +infinity means "nothing within range" (a free ray of maximum length).
  MapChanges insertDepth(const DepthImage& depth, const Pose& T_W_C,
                         const geometry::CameraIntrinsics& intrinsics);
  /// Inserts world points measured from `origin_W` (each a hit unless beyond the max range).
  /// With no image to check a voxel against, every miss counts.
  MapChanges insertPointCloud(std::span<const Vec3> points_W, const Vec3& origin_W);
  /// Marks the unknown voxels whose centres lie inside the vertical capsule from `bottom` to
  /// `top` with `radius` as free, as if seen free once, whole: the drone's body has been there
  /// (the take-off column, which no camera sees). Known voxels keep their state.
  MapChanges markTraversed(const Vec3& bottom, const Vec3& top, double radius);
  /// Marks the occupied voxels whose centres lie within `radius` of `centre` as free: a body
  /// is there, so what a depth image put there is an outlier (a stray match). Other voxels
  /// keep their state.
  MapChanges clearOccupied(const Vec3& centre, double radius);

  /// Voxels unknown here and free in `old` (a map of the same box) take `old`'s free state and
  /// log-odds: after a rebuild with corrected poses, space seen free before stays free.
  void keepFreeFrom(const OccupancyMap& old);
  /// What would change were this map's voxel states replaced by `other`'s (a map of the same
  /// box and resolution, else ConfigError): the changes to propagate after a rebuild.
  MapChanges differenceTo(const OccupancyMap& other) const;

  VoxelState state(const VoxelIndex& v) const {
    return grid_.contains(v) ? state_[grid_.address(v)] : VoxelState::kUnknown;
  }
  VoxelState stateAt(const Vec3& p) const { return state(grid_.indexOf(p)); }
  VoxelState stateAtAddress(std::int64_t a) const { return state_[a]; }
  /// Occupancy probability, 0.5 for unknown voxels.
  double probability(const VoxelIndex& v) const;

  const VoxelGrid& grid() const { return grid_; }
  /// Distance from p to the box's side walls and ceiling (the floor is mapped ground). The box
  /// is the exploration boundary: beyond it nothing is mapped, so planners keep clear of it as
  /// of an obstacle. Negative outside. `gradient` (optional) points away from the nearest face.
  double boundaryDistance(const Vec3& p, Vec3* gradient = nullptr) const;
  /// True when p or a point up to `radius` away along an axis or an axis-plane diagonal (18
  /// directions, probed every voxel) is unknown (or outside the box). The ESDF treats unknown space as free
  /// (FUEL's optimistic mapping), so a body near unknown space may touch a surface no camera
  /// has seen yet.
  bool unknownWithin(const Vec3& p, double radius) const;
  const OccupancyMapParams& params() const { return params_; }
  std::int64_t count(VoxelState s) const { return counts_[static_cast<int>(s)]; }
  /// Changes whenever a voxel becomes or stops being occupied, and when another map is moved
  /// in: a copy of occupiedCenters() made at one revision is current while it stays.
  std::uint64_t occupiedRevision() const { return occupied_revision_.value; }
  /// Known (free or occupied) volume in cubic metres.
  double knownVolume() const;

  /// Centres of all occupied voxels.
  std::vector<Vec3> occupiedCenters() const;
  /// The OctoMap tree that mirrors the log-odds: what is saved as .bt.
  const OctreeMirror& tree() const { return tree_; }

 private:
  MapChanges integrate(const Vec3& origin, std::span<const InsertionRay> rays, const DepthView* view);
  /// Writes a voxel's state and keeps the counts (per state, per block) in step.
  void setState(std::int64_t address, VoxelState after);
  // The voxels in state `from` whose centres lie in the capsule become free, as seen free once.
  MapChanges freeCapsule(const Vec3& bottom, const Vec3& top, double radius, VoxelState from);

  OccupancyMapParams params_;
  VoxelGrid grid_;
  std::vector<float> log_odds_;        // NaN = never observed
  std::vector<std::uint8_t> once_occupied_;  // misses weigh prob_miss_occupied on these
  std::vector<std::uint8_t> seen_octants_;   // octants seen free so far (bit x + 2y + 4z)
  std::vector<VoxelState> state_;
  FrameStamps stamps_;
  std::int64_t counts_[3] = {0, 0, 0};
  // Never goes back, not even when a map (with its own count) is moved in.
  struct MonotonicRevision {
    std::uint64_t value = 0;
    MonotonicRevision() = default;
    MonotonicRevision(MonotonicRevision&& other) noexcept : value(other.value) {}
    MonotonicRevision& operator=(MonotonicRevision&& other) noexcept {
      value = std::max(value, other.value) + 1;
      return *this;
    }
  };
  MonotonicRevision occupied_revision_;
  UnknownBlocks unknown_blocks_;
  float l_hit_, l_miss_, l_miss_occupied_, l_min_, l_max_, l_occ_;
  OctreeMirror tree_;
};

/// Writes the centres of the occupied voxels as an ASCII PLY coloured by height. Throws FileError.
void saveOccupiedPly(const OccupancyMap& map, const std::filesystem::path& path);

}  // namespace parallax::map
