#pragma once
// Yaw-aware A* (paper, "Trajectory Planning"): search over (x, y, z, yaw) that initialises the
// joint position/yaw optimisation. Two constraints act in the node expansion:
//   1. no rotation on the spot: every step has a non-zero horizontal translation;
//   2. the step's velocity direction stays inside the camera's field of view: the heading of
//      the step differs from the yaw (before and after the step) by at most half the
//      horizontal field of view minus a margin.
// The yaw may change by at most one bin per step, which bounds the yaw rate at the planned
// speed (step length / v_max per step). Positions keep an ESDF clearance and never enter
// unknown space.
//
// Thread contract: thread-compatible; a search allocates its own open/closed sets.

#include <optional>
#include <vector>

#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"

namespace parallax::trajectory {

struct YawAwareAStarParams {
  double resolution_m = 0.2;
  int yaw_bins = 32;                  // 11.25 deg: one bin per 0.2 m step ~ 0.9 rad/s at 1 m/s
  double half_fov_rad = 0.608;        // DJI Mini 3 Pro: half of 69.7 deg
  double fov_margin_rad = 0.087;      // 5 deg
  double clearance_m = 0.4;           // ESDF distance kept from obstacles
  double yaw_weight_m_per_rad = 0.3;  // cost of turning, in metres of path per radian
  double goal_yaw_tolerance_rad = 0.2;
  int max_expansions = 200000;
  double max_climb_ratio = 1.0;       // |dz| / |dxy| allowed per step

  void visit(ParamVisitor& v);
  void validate() const;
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
  YawAwareAStar(const map::OccupancyMap& map, const map::Esdf& esdf, const YawAwareAStarParams& params);
  YawPath search(const PoseWaypoint& start, const PoseWaypoint& goal) const;
  /// FUEL's geometric search for the baseline: the same lattice and clearance without the yaw
  /// dimension and its two constraints (26-connected, vertical steps allowed); the waypoints
  /// keep the start yaw and end at the goal yaw.
  YawPath searchPosition(const PoseWaypoint& start, const PoseWaypoint& goal) const;
  bool traversable(const Vec3& p) const;
  const YawAwareAStarParams& params() const { return params_; }

 private:
  YawPath searchImpl(const PoseWaypoint& start, const PoseWaypoint& goal, bool yaw_aware) const;
  bool segmentFree(const Vec3& a, const Vec3& b) const;
  const map::OccupancyMap& map_;
  const map::Esdf& esdf_;
  YawAwareAStarParams params_;
};

}  // namespace parallax::trajectory
