#pragma once
// The incremental frontier information structure (FUEL's FIS, with viewpoint pairs).
//
// A frontier cell is a known-free voxel with at least one unknown 6-neighbour. After each
// map update only the changed region is revisited: frontiers overlapping it lose their
// validity if any of their cells stopped being a frontier cell and are removed; new frontier
// cells in the changed box (inflated by `scan_margin_m`) seed region growing over
// 26-neighbours; clusters smaller than `min_cluster_cells` are kept as dormant fragments;
// clusters wider than `max_extent_xy_m` are split along their principal axis (recursively).
// Each frontier gets its statistics (mean, box, principal axes, the PCA normal oriented
// towards unknown space) and its viewpoint pairs; a frontier no pair can reconstruct is
// dormant and does not block exploration. Before exploration ends, a second pass samples the
// dormant frontiers again on the pair sampler's denser lattice (a corridor's frontiers).
//
// Thread contract: thread-compatible.

#include <map>
#include <vector>

#include "core/common/params.h"
#include "core/exploration/pair_sampler.h"
#include "core/map/occupancy_map.h"

namespace parallax::exploration {

struct FrontierParams {
  int min_cluster_cells = 100;                 // FUEL cluster_min
  double max_extent_xy_m = 2.0;                // FUEL cluster_size_xy: split trigger
  double downsample_m = 0.3;                   // FUEL down_sample x resolution
  std::vector<double> scan_margin_m = {1.0, 1.0, 0.5};  // FUEL update-box inflation
  double min_height_m = 0.2;                   // RACER ground filter: no frontier below
  double covered_fraction = 0.2;               // FUEL min_view_finish_fraction
  double resample_reach_m = 3.0;               // dormant frontiers this close to a change are re-sampled

  void visit(ParamVisitor& v);
  void validate() const;
};

struct Frontier {
  int id = -1;                       // stable for the frontier's lifetime
  std::vector<std::int64_t> cells;   // voxel addresses
  std::vector<Vec3> downsampled;     // cell centres averaged on a downsample_m grid
  Vec3 mean = Vec3::Zero();
  map::VoxelBox box;
  Vec3 box_min_W = Vec3::Zero(), box_max_W = Vec3::Zero();
  Mat3 axes = Mat3::Identity();      // principal axes as columns, largest spread first
  Vec3 eigenvalues = Vec3::Zero();   // descending
  Vec3 normal = Vec3::UnitX();       // PCA normal, oriented towards unknown space
  std::vector<ViewpointPair> pairs;  // best first
  bool dormant = false;
  bool lattice_tried = false;        // the second pass sampled it since the space around it last changed
  FrontierGeometry geometry() const;
};

struct FrontierUpdateStats {
  int removed = 0;
  int added = 0;
  int active = 0;
  int dormant = 0;
  int revived = 0;  // dormant frontiers that found a pair after new space became known
  int lattice_revived = 0;  // of those, by the second pass (reviveByLattice)
  double detect_ms = 0.0;
  double sample_ms = 0.0;
};

class FrontierStructure {
 public:
  FrontierStructure(const map::OccupancyMap& map, const PairSampler& sampler, const FrontierParams& params);

  /// Incremental update after the map changed.
  FrontierUpdateStats update(const map::MapChanges& changes);
  /// Re-detects everything from scratch (the reference for tests; also after loading a map).
  FrontierUpdateStats rebuild();

  bool isFrontierCell(const map::VoxelIndex& v) const;
  const std::map<int, Frontier>& frontiers() const { return frontiers_; }
  std::vector<const Frontier*> active() const;
  std::vector<const Frontier*> dormant() const;
  const Frontier* find(int id) const;
  /// True once a share of the frontier's cells are no longer frontier cells (FUEL replan trigger).
  bool isCovered(int id) const;
  /// Marks a frontier dormant (e.g. the planner found its pairs unreachable).
  void makeDormant(int id);
  /// Removes a pair the planner could not fly (matched by its viewpoint positions); the
  /// frontier turns dormant when no pair is left.
  void removePair(int id, const ViewpointPair& pair);
  /// The second pass, for when no active frontier is left: every dormant frontier (not a
  /// fragment) not yet tried is sampled on the lattice (PairSampler::sampleLattice), and those
  /// that get pairs are active again. A frontier is tried once until the space within
  /// `resample_reach_m` of it changes.
  FrontierUpdateStats reviveByLattice();

 private:
  /// Removes invalidated frontiers overlapping `changed` and detects new ones around it.
  FrontierUpdateStats refresh(const map::VoxelBox& changed);
  void removeInvalid(const map::VoxelBox& box, FrontierUpdateStats& stats);
  void detectIn(const map::VoxelBox& scan, std::vector<Frontier>& out);
  std::vector<Frontier> split(Frontier f) const;
  void computeStatistics(Frontier& f) const;
  void addFrontier(Frontier f, FrontierUpdateStats& stats);
  void resampleDormantNear(const map::VoxelBox& changed, int first_new_id, FrontierUpdateStats& stats);

  const map::OccupancyMap& map_;
  const PairSampler& sampler_;
  FrontierParams params_;
  std::map<int, Frontier> frontiers_;
  std::vector<int> owner_;  // per voxel: the id of the frontier holding it, -1 if none
  int next_id_ = 0;
};

}  // namespace parallax::exploration
