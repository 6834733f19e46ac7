#pragma once
// A whole exploration mission in the built-in simulator, in lockstep: the simulator's side of
// a mission::Mission (the scene, the drones' links, their estimators: oracles, the pair
// estimator, the VIO) and what only a simulator can do with it (the metrics against the
// scene's ground truth, the truth in the operator's view). The mission itself (the agents,
// the fleet coordination, the operator's commands) is core/mission/mission.h. `parallax run`
// is a thin CLI over this, the tests call it directly, and the GUI steps it on a worker thread.

#include <nlohmann/json.hpp>

#include <array>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "app/app_config.h"
#include "core/record/mission_log.h"
#include "core/record/mission_recorder.h"
#include "core/common/clock.h"
#include "core/exploration/exploration_map.h"
#include "core/fleet/base_node.h"
#include "core/mission/exploration_agent.h"
#include "core/mission/lockstep_executor.h"
#include "core/mission/mission.h"
#include "core/mission/mission_modes.h"
#include "core/mission/mission_snapshot.h"
#include "core/perception/shadow_odometry.h"
#include "drivers/sim/oracle_perception.h"
#include "drivers/sim/sim_world.h"

namespace parallax::app {

struct MissionOptions {
  std::string scene = "industrial";  // built-in name or path to a scene YAML
  mission::DepthSource depth = mission::DepthSource::kOracle;
  mission::OdometrySource odometry = mission::OdometrySource::kOracle;
  int uavs = 1;
  mission::FleetScheme fleet = mission::FleetScheme::kBaseNode;  // with two or more drones
  double max_sim_time_s = 5400.0;   // 90 min: the built-in scenes take 35-62 simulated minutes
  double progress_period_s = 10.0;   // simulated seconds between progress callbacks
};

struct MissionProgress {
  double sim_time_s = 0.0;
  std::string_view phase;
  double known_volume_m3 = 0.0;
  double explored_fraction = 0.0;
  std::size_t active_frontiers = 0;
  int pairs = 0;
};

/// A flown pair's two views rendered again (the oracle streams no pixels) and the
/// correspondences its depth implies: reference pixel -> the other view's pixel.
struct FlownPairViews {
  RgbImage reference, other;
  std::vector<std::array<float, 4>> matches;  // u_ref, v_ref, u_other, v_other
};

class SimMission {
 public:
  /// Loads the scene and builds everything; throws InputError/ConfigError on bad input.
  SimMission(const AppConfig& config, const MissionOptions& options);
  /// The same on a scene built in memory (tests, generated scenes); `options.scene` is unused.
  SimMission(const AppConfig& config, sim::Scene scene, const MissionOptions& options);
  ~SimMission();

  /// Runs to the end of the mission or the time limit; `progress` is called periodically, and
  /// `stop` (optional) between steps: when it returns true the mission is interrupted there.
  void run(const std::function<void(const MissionProgress&)>& progress = {}, const std::function<bool()>& stop = {});
  /// Ends the mission now (Ctrl-C, SIGTERM): the summary says `interrupted` and `why`.
  void interrupt(const std::string& why);
  bool interrupted() const { return !interrupted_.empty(); }
  /// Stepwise use (the GUI's worker thread): runs `sim_seconds` more of the mission, stopping
  /// early when it ends or reaches the time limit. Returns false once the mission is over.
  bool advance(double sim_seconds);
  bool over() const;
  double simTime() const { return toSeconds(clock_.now()); }
  /// Operator commands for drone `uav`: hover in place / carry on.
  void setPaused(int uav, bool paused);
  /// The simulator's radio to drone `uav` fails / works again (tests and experiments).
  void setLinkOutage(int uav, bool outage);
  /// Operator: drone `uav` returns to its take-off point and lands / lands where it is.
  void returnHome(int uav);
  void landNow(int uav);
  /// Operator: give drone `uav` this ground region first (nullopt: automatic assignment).
  void setRegion(int uav, const std::optional<planning::GroundRegion>& region);
  /// The two views of a flown pair and up to `max_matches` correspondences from its depth.
  FlownPairViews renderFlownPair(const mission::FlownPair& pair, int max_matches = 60) const;
  /// What the operator sees now (built on the caller's thread, immutable afterwards).
  /// `with_map` false leaves out the occupied voxels, the frontiers' cells and the log (for the
  /// mission log's scene messages each second, which record those on their own).
  std::shared_ptr<const mission::MissionSnapshot> snapshot(bool with_map = true) const;
  /// The summary (docs/metrics.md); computes the map metrics against the scene on first call.
  const nlohmann::json& summary();
  /// summary.json, estimate.tum, groundtruth.tum, map.bt, map.ply, unexplored.ply, explored.csv, planning.csv,
  /// log.txt (and map_shadow.bt/.ply with --depth shadow). Each file is written under a
  /// temporary name and renamed, summary.json last: a file there is complete, and a summary
  /// means every other file is. A write that fails throws FileError naming the file.
  void writeOutputs(const std::filesystem::path& dir);
  /// Writes the mission's log to `path` as it runs (mission.mcap: core/record/mission_log.h); call
  /// before run(). writeOutputs() then closes it with the summary attached. Throws FileError.
  void recordTo(const std::filesystem::path& path);
  /// Why the log stopped (a write failed: the mission flew on unrecorded); empty when it did not.
  const std::string& recordingError() const { return recorder_ ? recorder_->recordingError() : kNoError; }

  const mission::ExplorationAgent& agent(int uav = 0) const { return mission_->agent(uav); }
  int uavs() const { return static_cast<int>(drones_.size()); }
  /// The base node (nullptr with one drone or the distributed baseline).
  const fleet::BaseNode* baseNode() const { return mission_->baseNode(); }
  /// The map the metrics and the display use: the base node's, or (racer) every drone's depth.
  const exploration::ExplorationMap& map() const { return *map_; }
  /// Closest approach of two drones' bodies so far (ground truth; +inf with one drone).
  double minSeparation() const;
  const sim::SimWorld& world() const { return *world_; }

 private:
  double exploredFraction() const;
  /// The simulator's parts of one drone (the Mission flies it with them).
  struct Drone {
    std::unique_ptr<sim::SimLink> link;
    std::unique_ptr<perception::Odometry> odometry;  // the oracle or the VIO
    const perception::VisualInertialOdometry* vio = nullptr;  // the VIO, flying or in the shadow (its statistics)
    const perception::MapAnchoredOdometry* anchor = nullptr;   // the VIO held to the map (in `odometry` or its shadow)
    const perception::ShadowedOdometry* shadow = nullptr;     // `odometry` when the VIO runs in the shadow
    std::unique_ptr<perception::DepthEstimator> estimator;  // the pair estimator (depth = pairs) or the oracle
    std::unique_ptr<perception::DepthEstimator> tapped;     // `estimator`, seen by the log
    std::unique_ptr<perception::DepthEstimator> depth;      // what the agent talks to: `tapped` on the pool
    // --depth shadow: the pair estimator beside the flight, and the flight's pool client
    // (`depth` then wraps both). The views' stills come over the link for both.
    std::unique_ptr<perception::DepthEstimator> shadow_estimator, flight_depth;
    int shadow_depth_images = 0, shadow_depth_failures = 0;
    std::unique_ptr<exploration::ExplorationMap> own_map;   // racer: the map this drone alone keeps
  };
  /// Drone `uav` (link outages); InputError for an unknown drone.
  Drone& droneFor(int uav);
  /// The shadow's version of drone `uav`'s depth request: the shadow odometry's poses (or the
  /// truth, evaluation.shadow_depth); nullopt when a pose is no longer known.
  std::optional<perception::DepthRequest> shadowRequest(int uav, const perception::DepthRequest& request) const;
  /// The error of the relative pose a shadow request hands the estimator (rotation,
  /// baseline direction in degrees, baseline length in per cent), kept for the summary.
  void recordPairGeometryError(int uav, const perception::DepthRequest& request, const Pose& T_W_ref, const Pose& T_W_other);
  void insertShadowDepth(int uav, const perception::DepthResult& result, const perception::DepthRequest& request);
  nlohmann::json droneSummary(int uav, double half_fov);
  std::string_view fleetName() const { return enumName<mission::FleetScheme>(options_.fleet, mission::kFleetSchemeNames); }
  /// Drone `uav`'s estimated trajectory against its ground truth (ATE, RPE, the alignment);
  /// for the map's alignment (droneSummary has the ground truth at hand and asks directly).
  eval::TrajectoryError odometryError(int uav) const;
  void recordCurve(double t);
  void finish();
  AppConfig config_;
  MissionOptions options_;
  std::unique_ptr<sim::SimWorld> world_;
  std::unique_ptr<exploration::ExplorationMap> map_;
  std::unique_ptr<exploration::ExplorationMap> shadow_map_;  // --depth shadow: the scored second map
  std::vector<exploration::IntegrationTiming> shadow_integration_;  // one per image it took
  std::vector<std::array<double, 3>> pair_geometry_errors_;  // rotation [deg], direction [deg], length [%]
  SimClock clock_;
  record::DepthTap depth_tap_;  // outlives the pool's jobs
  std::unique_ptr<perception::DepthWorkerPool> depth_pool_;  // outlives the drones' clients
  std::vector<Drone> drones_;
  std::unique_ptr<mission::Mission> mission_;  // flies `drones_`
  std::vector<std::uint8_t> reference_free_;
  std::vector<std::array<double, 3>> explored_curve_;  // t, known m^3, explored fraction
  std::unique_ptr<mission::LockstepExecutor> executor_;
  double next_curve_s_ = 0.0;
  double stepped_wall_s_ = 0.0;
  double wall_time_s_ = 0.0;
  bool ran_ = false;
  std::string interrupted_;  // why the mission was interrupted (empty: it was not)
  nlohmann::json summary_;
  std::unique_ptr<record::MissionRecorder> recorder_;  // mission.mcap (recordTo)
  std::size_t logged_curve_ = 0;               // explored_curve_ entries in the log
  inline static const std::string kNoError;
};

}  // namespace parallax::app
