#pragma once
// What fleet coordination sees of one drone's mission, and how it steers it: the narrow
// interface between core/fleet and the drone's mission (core/mission's ExplorationAgent
// implements it). Coordination reads where the drone is, what it is doing and where it will
// be; it gives it a scope (cells' frontiers, frontiers taken by others), the others' paths,
// and listens to its new paths and its depth (map and path sharing).
//
// Thread contract: as the implementation's; the fleet calls it on the mission thread.

#include <functional>
#include <optional>
#include <set>

#include "core/common/time.h"
#include "core/common/ids.h"
#include "core/common/pose.h"
#include "core/perception/depth_estimator.h"
#include "core/planning/exploration_planner.h"
#include "core/trajectory/predicted_path.h"

namespace parallax::fleet {

/// The part of a drone's mission coordination cares about.
enum class MemberPhase : std::uint8_t {
  kOnGround,   // before take-off: no cells yet
  kTakingOff,  // climbing to its first pair: may be given cells
  kExploring,
  kLeaving,    // returning, landing or done: its cells go to the others
};

class FleetMember {
 public:
  virtual ~FleetMember() = default;

  virtual UavId uav() const = 0;
  virtual MemberPhase memberPhase() const = 0;
  /// The latest estimate of the body position (nullopt before the first).
  virtual std::optional<Vec3> position() const = 0;
  /// Paused by the operator (hovering).
  virtual bool paused() const = 0;
  /// When the drone's last telemetry was stamped (nullopt: none yet).
  virtual std::optional<TimePoint> lastTelemetry() const = 0;
  /// The operator's ground region for this drone (nullopt: automatic).
  virtual const std::optional<planning::GroundRegion>& region() const = 0;
  /// The frontier the drone is visiting (-1: none).
  virtual int targetFrontier() const = 0;
  /// Where this drone will be, for the others.
  virtual trajectory::PredictedPath predictedPath() const = 0;

  /// The frontiers of this drone's cells (nullopt: no assignment).
  virtual void setAssigned(std::optional<std::set<int>> assigned) = 0;
  /// The frontiers other drones are visiting. A target another drone took is given up.
  virtual void setTaken(std::set<int> taken) = 0;
  /// Where the other drones will be: plans keep away, the safety monitor keeps the separation.
  virtual void setNeighbours(trajectory::PredictedPaths neighbours) = 0;
  /// One neighbour's new path (replaces the entry of the same drone).
  virtual void updateNeighbour(const trajectory::PredictedPath& path) = 0;
  /// Called whenever this drone starts a new trajectory or holds, so that a drone planning
  /// later in the same tick already sees it.
  virtual void setPathListener(std::function<void(const trajectory::PredictedPath&)> listener) = 0;
  /// Called with every depth image this drone put into its map (map sharing).
  virtual void setDepthListener(std::function<void(const perception::DepthResult&)> listener) = 0;

 protected:
  FleetMember() = default;
  FleetMember(const FleetMember&) = default;
  FleetMember& operator=(const FleetMember&) = default;
};

}  // namespace parallax::fleet
