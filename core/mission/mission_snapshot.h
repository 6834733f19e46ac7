#pragma once
// An immutable picture of a mission at one instant, for the operator's display and anything
// else that must not touch the live map: the GUI thread only ever reads these, built by the
// mission's thread and handed over as shared_ptr<const MissionSnapshot>.
//
// Thread contract: a value type; once published it is never modified.

#include <algorithm>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/common/messages.h"
#include "core/common/pose.h"
#include "core/exploration/viewpoint_pair.h"
#include "core/mission/agent_phase.h"
#include "core/mission/flown_pair.h"

namespace parallax::mission {

/// A drone's flown track keeps at most about this many samples (the GUI draws it every publish).
inline constexpr std::size_t kMaxTrackSamples = 2000;

/// Every n/kMaxTrackSamples-th of `n` samples and the last, from `position(i)`.
template <class PositionOf>
std::vector<Vec3> decimatedTrack(std::size_t n, PositionOf position) {
  std::vector<Vec3> track;
  if (n == 0) return track;
  const std::size_t stride = std::max<std::size_t>(1, n / kMaxTrackSamples);
  for (std::size_t i = 0; i < n; i += stride) track.push_back(position(i));
  track.push_back(position(n - 1));
  return track;
}

struct DroneSnapshot {
  int id = 0;
  double explored_m3 = 0.0;       // volume this drone's depth made known
  AgentPhase phase = AgentPhase::kWaitLink;
  std::string task;               // what the drone is doing inside the phase, in words
  LinkStatus link = LinkStatus::kConnecting;
  std::string odometry;           // the pose source and its quality flag, e.g. "vio: degraded"
  bool paused = false;
  Pose T_W_B = Pose::Identity();  // display pose (the simulator's truth, or the estimate on a real drone)
  Vec3 velocity_W = Vec3::Zero();
  double height_m = 0.0;
  double battery_percent = 0.0;
  int target_frontier = -1;
  Vec3 target_position = Vec3::Zero();  // the entry viewpoint of the pair being visited
  bool has_region = false;              // the operator assigned a ground region to this drone
  Eigen::Vector2d region_min = Eigen::Vector2d::Zero(), region_max = Eigen::Vector2d::Zero();
  int pairs_completed = 0;
  std::vector<Vec3> planned;      // the trajectory being flown, sampled
  std::vector<Vec3> track;        // where the drone has been, decimated
};

struct FrontierSnapshot {
  int id = -1;
  bool dormant = false;
  std::vector<Vec3> cells;
};

struct PairSnapshot {
  int frontier_id = -1;
  exploration::ViewpointPair pair;
};

/// An hgrid work cell that still needs exploring, and the drone it is assigned to (-1: none).
struct HGridCellSnapshot {
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
  int drone = -1;
};

struct MissionSnapshot {
  double sim_time_s = 0.0;
  double explored_fraction = 0.0;  // of the reachable free space (simulation only; < 0 unknown)
  double known_volume_m3 = 0.0;
  bool finished = false;
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();
  double voxel_size_m = 0.1;
  // Occupied voxel centres, shared by every snapshot taken while they did not change (null:
  // left out). occupiedVoxels() reads them either way.
  std::shared_ptr<const std::vector<Vec3>> occupied;
  const std::vector<Vec3>& occupiedVoxels() const {
    static const std::vector<Vec3> kNone;
    return occupied ? *occupied : kNone;
  }
  std::vector<FrontierSnapshot> frontiers;
  std::vector<HGridCellSnapshot> hgrid_cells;
  std::vector<PairSnapshot> pairs;  // the best pair of every active frontier
  std::vector<DroneSnapshot> drones;
  std::vector<std::shared_ptr<const FlownPair>> flown_pairs;  // every drone's, by capture time
  std::vector<std::string> log;    // the mission log so far
};

}  // namespace parallax::mission
