#pragma once
// A mission of one drone or a fleet, built from what reaches the drones and what estimates
// for them: a VehicleLink, an Odometry and a DepthEstimator per drone (the simulator's, or the
// relay's and the real estimators), the exploration map they share, and the clock. It makes
// one ExplorationAgent per drone and, with several drones, the paper's base node or RACER's
// pairwise scheme, and hands their components to either executor (lockstep on a SimClock, or
// threads on the wall clock). The operator's commands and the operator's view (the snapshot)
// go through it.
//
// It knows nothing of a simulator: the drones' poses in its snapshot are their estimates, and
// what only a simulator knows (the truth, the explored share of the reachable space) is added
// by the caller (app/sim_mission.h).
//
// Thread contract: thread-compatible; the mission's thread owns it. The snapshot is built on
// that thread and immutable once published.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/clock.h"
#include "core/common/vehicle_link.h"
#include "core/exploration/exploration_map.h"
#include "core/fleet/base_node.h"
#include "core/fleet/distributed_fleet.h"
#include "core/geometry/camera_model.h"
#include "core/mission/exploration_agent.h"
#include "core/mission/lockstep_executor.h"
#include "core/mission/mission_modes.h"
#include "core/mission/mission_snapshot.h"
#include "core/mission/threaded_executor.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

/// What flies one drone, owned by whoever built it (the simulator factory, the relay); each
/// must outlive the Mission.
struct MissionDrone {
  VehicleLink* link = nullptr;
  perception::Odometry* odometry = nullptr;
  perception::DepthEstimator* depth = nullptr;      // what the agent sends its pairs to
  exploration::ExplorationMap* own_map = nullptr;   // FleetScheme::kRacer: the map this drone alone keeps
};

/// What the operator asked of a drone, named once for the log.
enum class OperatorCommand : std::uint8_t { kPause, kResume, kReturnHome, kLand, kSetRegion, kClearRegion };
inline constexpr std::array<std::pair<std::string_view, OperatorCommand>, 6> kOperatorCommandNames{{
    {"pause", OperatorCommand::kPause},
    {"resume", OperatorCommand::kResume},
    {"return_home", OperatorCommand::kReturnHome},
    {"land", OperatorCommand::kLand},
    {"set_region", OperatorCommand::kSetRegion},
    {"clear_region", OperatorCommand::kClearRegion},
}};

/// One operator command as the mission took it (for the log: who asked what of which drone, when).
struct OperatorAction {
  double t_s = 0.0;
  int uav = 0;
  OperatorCommand command = OperatorCommand::kPause;
  std::optional<planning::GroundRegion> region;  // kSetRegion's
};

/// How the mission is put together (from the configuration and the command line).
struct MissionSetup {
  AgentParams agent;                    // every drone's
  FleetScheme fleet = FleetScheme::kBaseNode;  // with two or more drones
  fleet::BaseNodeParams base_node;
  fleet::DistributedParams racer;       // its channel's seed already the mission's
  Duration control_period = fromSeconds(0.05);  // agents and fleet coordination tick at this period
  double max_time_s = 5400.0;           // the mission ends here, explored or not
};

class Mission {
 public:
  /// `map`: the fleet's map (the base node plans on it; with kRacer it is only fed every
  /// drone's depth, to score and show the mission). Throws InputError without drones, a drone
  /// with a missing part, or kRacer with a drone without its own map.
  Mission(const Clock& clock, exploration::ExplorationMap& map, const geometry::CameraIntrinsics& camera,
          std::vector<MissionDrone> drones, const MissionSetup& setup);

  /// Adds the fleet coordination, then every agent, to an executor: in this order, after what
  /// the caller added before (the simulator steps first in a lockstep run).
  void schedule(LockstepExecutor& executor);
  void schedule(ThreadedExecutor& executor);

  int uavs() const { return static_cast<int>(agents_.size()); }
  bool allDone() const;
  /// Every drone done, or the time limit reached.
  bool over() const;
  double maxTime() const { return setup_.max_time_s; }

  /// Operator commands for drone `uav` (InputError for a drone the mission does not have):
  /// hover in place / carry on, return to the take-off point and land, land where it is, take
  /// this ground region first (nullopt: automatic assignment).
  void setPaused(int uav, bool paused);
  void returnHome(int uav);
  void landNow(int uav);
  void setRegion(int uav, const std::optional<planning::GroundRegion>& region);
  /// Every command taken so far, in order (one to a drone the mission does not have is not).
  const std::vector<OperatorAction>& operatorActions() const { return operator_actions_; }

  const ExplorationAgent& agent(int uav) const { return *agents_.at(static_cast<std::size_t>(uav)); }
  const exploration::ExplorationMap& map() const { return map_; }
  /// The base node (nullptr with one drone or the distributed baseline).
  const fleet::BaseNode* baseNode() const { return base_.get(); }
  /// The distributed baseline (nullptr unless kRacer with two or more drones).
  const fleet::DistributedFleet* racer() const { return racer_.get(); }
  int pairsCompleted() const;

  /// Every agent's log and the base node's, in time order (one drone: its log unchanged).
  std::vector<std::string> mergedLog() const;
  /// What the operator sees now, as the mission knows it: the drones on their estimated poses
  /// and tracks, explored_fraction < 0 (unknown). `with_map` false leaves out the occupied
  /// voxels, the frontiers' cells and the log.
  std::shared_ptr<MissionSnapshot> snapshot(bool with_map = true) const;

 private:
  ExplorationAgent& agentFor(int uav);
  void took(int uav, OperatorCommand command, const std::optional<planning::GroundRegion>& region = std::nullopt);
  DroneSnapshot droneSnapshot(int uav) const;

  const Clock& clock_;
  exploration::ExplorationMap& map_;
  MissionSetup setup_;
  std::vector<MissionDrone> drones_;
  std::vector<std::unique_ptr<ExplorationAgent>> agents_;
  std::unique_ptr<fleet::BaseNode> base_;
  std::unique_ptr<fleet::DistributedFleet> racer_;
  std::vector<OperatorAction> operator_actions_;
  // The occupied voxels of the last snapshot, and the map's revision they are of.
  mutable std::shared_ptr<const std::vector<Vec3>> occupied_;
  mutable std::uint64_t occupied_revision_ = 0;
};

}  // namespace parallax::mission
