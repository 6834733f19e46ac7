#pragma once
// Yaw-aware A* (paper, "Trajectory Planning"): search over (x, y, z, yaw) that initialises the
// joint position/yaw optimisation. Two constraints act in the node expansion:
//   1. no rotation on the spot: every step has a non-zero horizontal translation;
//   2. the step's velocity direction stays inside the camera's field of view: the heading of
//      the step differs from the yaw (before and after the step) by at most half the
//      horizontal field of view minus a margin.
// The yaw may change by a few bins per step, so the drone can turn in narrow known space by
// creeping forward; the yaw rate is bounded later by the trajectory's time allocation (a
// tight turn is flown slowly), and the FoV rule at both ends of a step bounds the turn per
// step to twice the usable half field of view. Positions keep an ESDF clearance and never enter
// unknown space.
//
// Thread contract: thread-compatible; a search allocates its own open/closed sets.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/map/esdf.h"
#include "core/trajectory/clearance.h"
#include "core/map/occupancy_map.h"
#include "core/trajectory/yaw_lattice.h"

namespace parallax::trajectory {

struct YawAwareAStarParams {
  double resolution_m = 0.2;
  int yaw_bins = 32;                  // 11.25 deg
  int max_yaw_bins_per_step = 3;      // turning while creeping forward; the optimiser's time
                                      // allocation slows such steps to the yaw-rate limit
  double half_fov_rad = 0.608;        // DJI Mini 3 Pro: half of 69.7 deg
  double fov_margin_rad = 0.087;      // 5 deg
  double clearance_m = 0.4;           // ESDF distance kept from obstacles
  double unknown_clearance_m = 0.25;  // probed along the axes: unknown space may hide surfaces
  double start_clearance_m = 0.25;    // near the start: a drone that hovers closer can still leave,
  double start_relief_radius_m = 0.6;  // keeping its own clearance less the tolerance (the check's rule)
  double start_relief_tolerance_m = 0.02;
  double yaw_weight_m_per_rad = 0.3;  // cost of turning, in metres of path per radian
  double goal_yaw_tolerance_rad = 0.2;
  int max_expansions = 100000;
  double heuristic_weight = 2.0;      // weighted A*: paths within 2x of optimal, far fewer expansions
  double heuristic_margin_m = 1.5;    // the distance-field box: start and goal plus this margin
  int heuristic_max_cells = 300000;   // larger boxes fall back to the straight-line heuristic
  // The free-space cost-to-go (turning costs distance) is exact within this radius of the
  // goal, solved in a box wider by the margin; 0 turns it off.
  double free_space_radius_m = 6.0;
  double free_space_margin_m = 1.0;
  // A search still running after `unreachable_probe_after` expansions, and again after twice,
  // four times as many, ..., enumerates the states that can reach the goal backwards, each
  // time up to as many states as it has expanded and at most `unreachable_probe_states` (0:
  // never; the probe with that many is the last); a set that closes without the start proves
  // the goal unreachable.
  int unreachable_probe_after = 2000;
  int unreachable_probe_states = 30000;
  // approachProvenBlocked's set, enumerated before any search (0: never). Most goals that no
  // in-view path reaches are closed in by a few states (a wall right behind the viewpoint).
  int approach_probe_states = 2000;
  double max_climb_ratio = 1.0;       // |dz| / |dxy| allowed per step

  void visit(ParamVisitor& v);
  void validate() const;
  /// The search's motion model: the lattice, the yaw steps and the usable FoV.
  YawLatticeParams lattice() const {
    return {.resolution_m = resolution_m,
            .yaw_bins = yaw_bins,
            .max_yaw_bins_per_step = max_yaw_bins_per_step,
            .usable_half_fov_rad = half_fov_rad - fov_margin_rad,
            .yaw_weight_m_per_rad = yaw_weight_m_per_rad};
  }
};

struct PoseWaypoint {
  Vec3 position = Vec3::Zero();
  double yaw_rad = 0.0;
};

enum class SearchStatus { kFound, kStartInCollision, kGoalInCollision, kNoPath, kExpansionLimit };

struct YawPath {
  SearchStatus status = SearchStatus::kNoPath;
  std::vector<PoseWaypoint> waypoints;  // start ... goal
  int expansions = 0;
  double length_m = 0.0;
};

class YawAwareAStar {
 public:
  /// `shared_cost_to_go`: another search's free-space table (another drone's, a mission's),
  /// used when it is the one these parameters need; else the search builds its own.
  /// `margin` (optional): the pose error kept from mapped surfaces on top of the clearance
  /// (clearance.h); it must outlive the search.
  YawAwareAStar(const map::OccupancyMap& map, const map::Esdf& esdf, const YawAwareAStarParams& params,
                std::shared_ptr<const FreeSpaceCostToGo> shared_cost_to_go = nullptr, const SurfaceMargin* margin = nullptr);
  /// `goal_yaw_tolerance_rad` < 0: the configured tolerance; pi accepts any arrival yaw (and
  /// the path ends with the yaw it arrived with).
  /// `max_expansions` > 0 lowers the configured limit for this call (a planning step's budget).
  YawPath search(const PoseWaypoint& start, const PoseWaypoint& goal, double goal_yaw_tolerance_rad = -1.0,
                 int max_expansions = 0) const;
  /// FUEL's geometric search for the baseline: the same lattice and clearance without the yaw
  /// dimension and its two constraints (26-connected, vertical steps allowed); the waypoints
  /// keep the start yaw and end at the goal yaw.
  YawPath searchPosition(const PoseWaypoint& start, const PoseWaypoint& goal, int max_expansions = 0) const;
  /// True when no in-view path from `start` can arrive at `goal`: the states that reach the
  /// goal (with the yaw tolerance as in `search`) close, within `approach_probe_states`,
  /// without the start. Exact and cheap (no heuristic is built); false means "not proven".
  bool approachProvenBlocked(const PoseWaypoint& start, const PoseWaypoint& goal,
                             double goal_yaw_tolerance_rad = -1.0) const;
  bool traversable(const Vec3& p) const;
  /// Why `p` is not traversable, in a few words with the numbers ("clearance 0.52 m of 0.65 m
  /// (0.25 m of it the pose-error margin)"); empty when it is.
  std::string whyNotTraversable(const Vec3& p) const;
  /// True when a search may start at `p`: its voxel free and its clearance at least the start
  /// relief (its own less the tolerance, never below start_clearance_m).
  bool canStartFrom(const Vec3& p) const { return traversableFrom(p, p, startRelief(p)); }
  /// Computes now what the searches would otherwise compute on first use (the turning
  /// cost-to-go tables, tens of ms each), so that no planning step pays for it.
  void prepare() const;
  /// The free-space table (null when off), to share with the searches of other drones.
  const std::shared_ptr<const FreeSpaceCostToGo>& costToGo() const { return cost_to_go_; }
  const YawAwareAStarParams& params() const { return params_; }

 private:
  // A box of lattice cells, x fastest; the default box is empty.
  struct LatticeBox {
    Eigen::Vector3i lo = Eigen::Vector3i::Zero(), dims = Eigen::Vector3i::Zero();
    std::size_t size() const { return std::size_t(dims.x()) * dims.y() * dims.z(); }
    bool contains(int x, int y, int z) const;
    std::size_t index(int x, int y, int z) const;
  };
  // Obstacle-aware distances to the goal on the position lattice (0 where unknown).
  struct DistanceField {
    LatticeBox box;
    std::vector<double> dist;
  };
  class Search;
  // The lattice anchored at `origin` (a search's start) over the map's grid.
  LatticeBox mapBox(const Vec3& origin) const;
  YawPath searchImpl(const PoseWaypoint& start, const PoseWaypoint& goal, bool yaw_aware, double yaw_tolerance,
                     int max_expansions) const;
  // The clearance required within start_relief_radius_m of `start`: the check's relief.
  double startRelief(const Vec3& start) const;
  // traversable(), but within start_relief_radius_m of `start` the clearance is `relief`.
  bool traversableFrom(const Vec3& p, const Vec3& start, double relief) const;
  const map::OccupancyMap& map_;
  const map::Esdf& esdf_;
  const SurfaceMargin* margin_;
  YawAwareAStarParams params_;
  YawLattice lattice_;
  std::shared_ptr<const FreeSpaceCostToGo> cost_to_go_;  // shared by copies; null when off
};

}  // namespace parallax::trajectory
