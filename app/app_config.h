#pragma once
// The whole configuration of a `parallax` run, as one strict parameter tree. Grows with the
// modules: each adds its group here.

#include <array>
#include <string_view>
#include <utility>

#include "core/common/params.h"
#include "core/exploration/exploration_map.h"
#include "core/fleet/base_node.h"
#include "core/fleet/distributed_fleet.h"
#include "core/mission/exploration_agent.h"
#include "core/perception/map_anchored_odometry.h"
#include "core/perception/depth_worker_pool.h"
#include "core/record/mission_log.h"
#include "core/perception/pair_depth_estimator.h"
#include "core/perception/visual_inertial_odometry.h"
#include "drivers/sim/oracle_perception.h"
#include "drivers/sim/sim_world.h"

namespace parallax::app {

/// The oracle estimators' noise (drivers/sim/oracle_perception.h).
struct OracleParams {
  sim::OracleDepthParams depth;
  sim::OracleOdometryParams odometry;
  void visit(ParamVisitor& v) {
    visitGroup(v, "depth", depth);
    visitGroup(v, "odometry", odometry);
  }
  void validate() const {
    validateGroup("depth", depth);
    validateGroup("odometry", odometry);
  }
};

/// How the planner keeps clear of mapped surfaces on estimated poses (--odometry vio).
enum class PoseMarginMode { kFixed, kPerSurface };
inline constexpr std::array<std::pair<std::string_view, PoseMarginMode>, 2> kPoseMarginModeNames{
    {{"fixed", PoseMarginMode::kFixed}, {"per_surface", PoseMarginMode::kPerSurface}}};

/// The real estimators (core/perception).
struct PerceptionParams {
  perception::PairDepthParams pair_depth;
  perception::DepthPoolParams depth_pool;  // every drone's depth requests run on this pool
  perception::VioParams vio;               // --odometry vio
  perception::MapAnchorParams map_anchor;     // --odometry vio: the VIO held to the map it builds
  // --odometry vio: `per_surface` keeps from each surface the drift since this drone saw it
  // (agent.pose_margin, mission::PoseErrorMargin) in the searches, the optimiser and every check,
  // and widens the viewpoint sampler's clearance by pose_error_margin_m; `fixed` adds
  // pose_error_margin_m to every clearance (before 2026-12-19; docs/exploration.md, "Clearance
  // on estimated poses").
  PoseMarginMode pose_margin = PoseMarginMode::kPerSurface;
  double pose_error_margin_m = 0.15;
  // --depth pairs: consecutive frames of the stream this far apart also form pairs (the agent's
  // periodic pairs, when agent.periodic_pair_spacing_m is 0); 0 = only the planned viewpoint
  // pairs, as the paper. Our extension: a planned pair's two views overlap in less than half
  // of the reference view, and what they miss stays unknown (docs/perception.md, "Stream pairs").
  double stream_pair_spacing_m = 0.5;
  // --depth pairs: exploration.esdf.min_occupied_neighbours (when that is 0): a stray point of
  // the pairs' depth is a speckle to the planner, not an obstacle.
  int min_occupied_neighbours = 2;
  void visit(ParamVisitor& v) {
    visitEnum<PoseMarginMode>(v, "pose_margin", pose_margin, kPoseMarginModeNames);
    v.value("pose_error_margin_m", pose_error_margin_m, ParamRange::between(0.0, 1.0));
    v.value("stream_pair_spacing_m", stream_pair_spacing_m, ParamRange::between(0.0, 10.0));
    v.value("min_occupied_neighbours", min_occupied_neighbours, ParamRange::between(0, 26));
    visitGroup(v, "pair_depth", pair_depth);
    visitGroup(v, "depth_pool", depth_pool);
    visitGroup(v, "vio", vio);
    visitGroup(v, "map_anchor", map_anchor);
  }
  void validate() const {
    validateGroup("pair_depth", pair_depth);
    validateGroup("depth_pool", depth_pool);
    validateGroup("vio", vio);
    validateGroup("map_anchor", map_anchor);
  }
};

/// Where a shadow depth image's poses come from (`--depth shadow`): the odometry's estimates,
/// or the truth, which takes one of the two errors a pose makes in a map away.
enum class ShadowPoses { kEstimated, kTruth };
inline constexpr std::array<std::pair<std::string_view, ShadowPoses>, 2> kShadowPosesNames{
    {{"estimated", ShadowPoses::kEstimated}, {"truth", ShadowPoses::kTruth}}};

/// The second, scored map of `--depth shadow` (docs/perception.md, "Comparing variants on one
/// flight"). With both estimated it is the map the pair estimator would have built on the
/// flight's (or the shadow VIO's) poses.
struct ShadowDepthParams {
  // The relative pose of the pair's two views that the depth is triangulated with: its error
  // scales and bends the depth.
  ShadowPoses pair_geometry = ShadowPoses::kEstimated;
  // The reference view's pose the depth is inserted with: its error moves the whole image.
  ShadowPoses insertion = ShadowPoses::kEstimated;
  // Fit each image to the shadow map before inserting it, with exploration.alignment's
  // parameters (whatever exploration.alignment.enabled says for the flight's map).
  bool align_to_map = false;
  void visit(ParamVisitor& v) {
    visitEnum<ShadowPoses>(v, "pair_geometry", pair_geometry, kShadowPosesNames);
    visitEnum<ShadowPoses>(v, "insertion", insertion, kShadowPosesNames);
    v.value("align_to_map", align_to_map);
  }
  void validate() const {}
};

/// How a mission is scored against the scene (docs/metrics.md).
struct EvaluationParams {
  double surface_points_per_m2 = 400.0;  // >= 1 per (tau/2)^2 at tau = 0.1 m
  double fov_min_speed_mps = 0.15;       // slower: no flight direction to keep in view
  double explored_curve_period_s = 5.0;
  ShadowDepthParams shadow_depth;
  void visit(ParamVisitor& v) {
    v.value("surface_points_per_m2", surface_points_per_m2, ParamRange::between(1.0, 1e5));
    v.value("fov_min_speed_mps", fov_min_speed_mps, ParamRange::nonNegative());
    v.value("explored_curve_period_s", explored_curve_period_s, ParamRange::positive());
    visitGroup(v, "shadow_depth", shadow_depth);
  }
  void validate() const {
    validateGroup("shadow_depth", shadow_depth);
  }
};

struct AppConfig {
  sim::SimParams sim;
  exploration::ExplorationMapParams exploration;
  mission::AgentParams agent;
  fleet::BaseNodeParams fleet;
  fleet::DistributedParams racer;  // the distributed baseline (--fleet racer)
  OracleParams oracle;
  PerceptionParams perception;
  EvaluationParams evaluation;
  record::MissionLogParams recording;  // mission.mcap

  void visit(ParamVisitor& v) {
    visitGroup(v, "sim", sim);
    visitGroup(v, "exploration", exploration);
    visitGroup(v, "agent", agent);
    visitGroup(v, "fleet", fleet);
    visitGroup(v, "racer", racer);
    visitGroup(v, "oracle", oracle);
    visitGroup(v, "perception", perception);
    visitGroup(v, "evaluation", evaluation);
    visitGroup(v, "recording", recording);
  }
  void validate() const {
    validateGroup("sim", sim);
    validateGroup("exploration", exploration);
    validateGroup("agent", agent);
    validateGroup("fleet", fleet);
    validateGroup("racer", racer);
    validateGroup("oracle", oracle);
    validateGroup("perception", perception);
    validateGroup("evaluation", evaluation);
    validateGroup("recording", recording);
  }
};

/// Every clearance the planners and the safety check keep from mapped surfaces, widened by
/// `margin_m` (estimated poses: PerceptionParams::pose_error_margin_m).
inline void widenClearances(AppConfig& config, double margin_m) {
  config.exploration.pairs.clearance_m += margin_m;
  config.agent.planner.trajectory.clearance_m += margin_m;
  config.agent.planner.trajectory.astar.clearance_m += margin_m;
  config.agent.planner.check.min_clearance_m += margin_m;
}

/// The clearances for a drone on estimated poses (PerceptionParams::pose_margin).
inline void keepClearOnEstimatedPoses(AppConfig& config) {
  if (config.perception.pose_margin == PoseMarginMode::kFixed) {
    widenClearances(config, config.perception.pose_error_margin_m);
    return;
  }
  config.exploration.pairs.clearance_m += config.perception.pose_error_margin_m;
  config.agent.pose_margin.enabled = true;
}

}  // namespace parallax::app
