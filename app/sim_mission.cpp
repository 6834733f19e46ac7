#include "app/sim_mission.h"

#include <algorithm>
#include <sstream>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "app/app_context.h"
#include "app/log_messages.h"
#include "core/record/mission_outputs.h"
#include "core/record/mission_summary.h"
#include "core/record/output_files.h"
#include "app/trajectory_io.h"
#include "core/record/trajectory_files.h"
#include "core/common/errors.h"
#include "core/common/yaml_params.h"
#include "core/eval/metrics.h"
#include "core/map/point_cloud_ply.h"
#include "core/mission/lockstep_executor.h"
#include "core/perception/pair_depth_estimator.h"
#include "core/perception/shadow_depth.h"
#include "drivers/sim/ground_truth.h"

namespace parallax::app {

namespace {

std::vector<eval::StampedPose> stampedTruth(const std::vector<sim::GroundTruthSample>& samples) {
  std::vector<eval::StampedPose> out;
  out.reserve(samples.size());
  for (const auto& g : samples) out.push_back({toSeconds(g.stamp), g.T_W_B});
  return out;
}

// Map quality at the headline τ (eval::kHeadlineTauM) at the top level and at every τ under "at"
// (docs/metrics.md).
nlohmann::json mapQualityJson(const eval::MapQuality& mq) {
  nlohmann::json out = {{"ahd_m", mq.ahd_m}, {"mean_map_to_mesh_m", mq.mean_r_to_g_m}, {"mean_mesh_to_map_m", mq.mean_g_to_r_m},
                        {"occupied_voxels", mq.reconstruction_points}, {"mesh_points", mq.reference_points}};
  for (const auto& at : mq.at) {
    if (std::abs(at.tau_m - eval::kHeadlineTauM) < 1e-9) {
      out["acc"] = at.acc;
      out["cov"] = at.cov;
    }
    char key[16];
    std::snprintf(key, sizeof key, "tau_%.2f", at.tau_m);
    out["at"][key] = {{"acc", at.acc}, {"cov", at.cov}};
  }
  out["tau_m"] = eval::kHeadlineTauM;
  return out;
}

}  // namespace

SimMission::SimMission(const AppConfig& config, const MissionOptions& options)
    : SimMission(config, sim::loadScene(sim::resolveScenePath(options.scene, resourceDir())), options) {}

SimMission::SimMission(const AppConfig& config, sim::Scene scene, const MissionOptions& options)
    : config_(config), options_(options) {
  using mission::DepthSource;
  using mission::OdometrySource;
  validateParams(config_);
  if (!(options_.max_sim_time_s > 0.0)) throw InputError("--max-sim-time must be positive");
  if (options_.uavs < 1 || options_.uavs > static_cast<int>(scene.starts.size())) {
    throw InputError("--uavs " + std::to_string(options_.uavs) + ": scene '" + scene.name + "' has " +
                     std::to_string(scene.starts.size()) + " start poses");
  }
  // The VIO drifts against surfaces mapped minutes earlier: the margins grow (the shadow mode
  // flies on the oracle, as the oracle mission does).
  if (options_.odometry == OdometrySource::kVio) keepClearOnEstimatedPoses(config_);
  // Estimated depth also takes pairs from the stream. Not in the shadow mode: its flight must
  // be the oracle mission's, whose depth comes from the planned pairs only.
  if (options_.depth == DepthSource::kPairs && config_.agent.periodic_pair_spacing_m == 0.0) {
    config_.agent.periodic_pair_spacing_m = config_.perception.stream_pair_spacing_m;
  }
  if (options_.depth == DepthSource::kPairs && config_.exploration.esdf.min_occupied_neighbours == 0) {
    config_.exploration.esdf.min_occupied_neighbours = config_.perception.min_occupied_neighbours;
  }
  // The oracle needs no pixels; the VIO tracks the video stream (depth pairs render their
  // full-size stills on demand either way).
  config_.sim.sensors.stream_images = options_.odometry != OdometrySource::kOracle;
  const Vec3 box_min = scene.box.min, box_max = scene.box.max;
  world_ = std::make_unique<sim::SimWorld>(std::move(scene), config_.sim, options_.uavs);
  // One global map for the whole fleet: every drone's depth goes into it (the base node's map).
  // The distributed baseline has none: each drone keeps its own, and this one, fed with every
  // drone's depth, only scores the mission.
  auto newMap = [&](const exploration::ExplorationMapParams& params) {
    return std::make_unique<exploration::ExplorationMap>(box_min, box_max, world_->cameraIntrinsics(),
                                                         world_->gimbalPitchDownRad(), params);
  };
  map_ = newMap(config_.exploration);
  if (options_.depth == DepthSource::kShadow) {
    exploration::ExplorationMapParams shadow = config_.exploration;
    shadow.alignment.enabled = config_.evaluation.shadow_depth.align_to_map;
    shadow_map_ = newMap(shadow);
  }
  depth_pool_ = std::make_unique<perception::DepthWorkerPool>(clock_, config_.perception.depth_pool);
  const bool distributed = options_.uavs > 1 && options_.fleet == mission::FleetScheme::kRacer;
  std::vector<mission::MissionDrone> flown;
  for (int k = 0; k < options_.uavs; ++k) {
    Drone d;
    d.link = std::make_unique<sim::SimLink>(*world_, k);
    if (distributed) d.own_map = newMap(config_.exploration);
    exploration::ExplorationMap& drone_map = distributed ? *d.own_map : *map_;
    if (options_.odometry != OdometrySource::kOracle) {
      // The operator places the drone: its start is known, everything after is estimated.
      auto vio = std::make_unique<perception::VisualInertialOdometry>(
          world_->streamIntrinsics(), world_->gimbalPitchDownRad(), perception::VioStart{world_->droneState(k).position_W},
          config_.perception.vio);
      d.vio = vio.get();
      auto anchored = std::make_unique<perception::MapAnchoredOdometry>(std::move(vio), drone_map.map(), drone_map.esdf(),
                                                                     config_.perception.map_anchor);
      d.anchor = anchored.get();
      if (options_.odometry == OdometrySource::kVio) {
        d.odometry = std::move(anchored);
      } else {  // shadow: the oracle flies, the VIO estimates beside it from the same inputs (held to the oracle's map)
        auto shadowed = std::make_unique<perception::ShadowedOdometry>(
            std::make_unique<sim::OracleOdometry>(*world_, k, config_.oracle.odometry), std::move(anchored));
        d.shadow = shadowed.get();
        d.odometry = std::move(shadowed);
      }
    } else {
      d.odometry = std::make_unique<sim::OracleOdometry>(*world_, k, config_.oracle.odometry);
    }
    if (options_.depth == DepthSource::kPairs) {
      d.estimator = std::make_unique<perception::PairDepthEstimator>(world_->cameraIntrinsics(), config_.perception.pair_depth);
    } else {
      d.estimator = std::make_unique<sim::OracleDepthEstimator>(*world_, config_.oracle.depth);
    }
    d.tapped = std::make_unique<record::TappedDepthEstimator>(*d.estimator, depth_tap_, world_->cameraIntrinsics());
    d.depth = depth_pool_->wrap(*d.tapped);
    if (options_.depth == DepthSource::kShadow) {
      // On the mission thread, synchronously: the shadow's cost is the run's wall time only.
      d.shadow_estimator = std::make_unique<perception::PairDepthEstimator>(world_->cameraIntrinsics(), config_.perception.pair_depth);
      d.flight_depth = std::move(d.depth);
      d.depth = std::make_unique<perception::ShadowedDepth>(
          *d.flight_depth, *d.shadow_estimator, [this, k](const perception::DepthRequest& r) {
            auto shadowed = shadowRequest(k, r);
            if (shadowed) recordPairGeometryError(k, r, shadowed->reference.T_W_C_estimate, shadowed->other.T_W_C_estimate);
            return shadowed;
          },
          [this, k](const perception::DepthResult& r, const perception::DepthRequest& q) { insertShadowDepth(k, r, q); });
    }
    flown.push_back({d.link.get(), d.odometry.get(), d.depth.get(), d.own_map.get()});
    drones_.push_back(std::move(d));
  }
  mission::MissionSetup setup;
  setup.agent = config_.agent;
  // Only a drone flying on the VIO with loop closure on has closures (its inputs are kept for
  // them: 1.2 MB per depth image), and only a drone alone writes its map.
  if (options_.odometry != OdometrySource::kVio || !config_.perception.vio.loop_closure.enabled || options_.uavs > 1) {
    setup.agent.rebuild_map_on_loop_closure = false;
  }
  setup.fleet = options_.fleet;
  setup.base_node = config_.fleet;
  // The radio's losses vary with the mission's seed (racer.channel.seed picks another stream).
  setup.racer = config_.racer;
  setup.racer.channel.seed = deriveSeed(config_.sim.seed, "racer-channel-" + std::to_string(config_.racer.channel.seed));
  setup.max_time_s = options_.max_sim_time_s;
  mission_ = std::make_unique<mission::Mission>(clock_, *map_, world_->cameraIntrinsics(), std::move(flown), setup);
  const auto& start = world_->scene().starts.front();
  reference_free_ = sim::reachableFreeVoxels(world_->renderer(), map_->map().grid(), start.position);
  const Duration step = fromSeconds(1.0 / config_.sim.physics_rate_hz);
  executor_ = std::make_unique<mission::LockstepExecutor>(clock_, step);
  executor_->add(*world_, step);
  mission_->schedule(*executor_);
}

SimMission::~SimMission() = default;

std::optional<perception::DepthRequest> SimMission::shadowRequest(int uav, const perception::DepthRequest& request) const {
  const Drone& d = drones_[static_cast<std::size_t>(uav)];
  const perception::Odometry& odometry = d.shadow ? d.shadow->shadow() : *d.odometry;
  const auto reference = odometry.cameraPoseOfFrame(request.reference.frame.sequence);
  auto other = odometry.cameraPoseOfFrame(request.other.frame.sequence);
  if (!reference || !other) return std::nullopt;
  if (config_.evaluation.shadow_depth.pair_geometry == ShadowPoses::kTruth) {
    // The true relative pose, hung on the estimated reference view.
    const auto true_reference = world_->frameCameraPose(uav, request.reference.frame.sequence);
    const auto true_other = world_->frameCameraPose(uav, request.other.frame.sequence);
    if (!true_reference || !true_other) return std::nullopt;
    other = *reference * true_reference->inverse() * *true_other;
  }
  perception::DepthRequest shadowed = request;
  shadowed.reference.T_W_C_estimate = *reference;
  shadowed.other.T_W_C_estimate = *other;
  return shadowed;
}

void SimMission::recordPairGeometryError(int uav, const perception::DepthRequest& request, const Pose& T_W_ref,
                                         const Pose& T_W_other) {
  const auto true_ref = world_->frameCameraPose(uav, request.reference.frame.sequence);
  const auto true_other = world_->frameCameraPose(uav, request.other.frame.sequence);
  if (!true_ref || !true_other || request.reference.frame.sequence == request.other.frame.sequence) return;
  const Pose estimated = T_W_other.inverse() * T_W_ref, truth = true_other->inverse() * *true_ref;
  const double length = truth.translation().norm();
  if (length < 1e-6) return;
  const double direction = std::acos(std::clamp(estimated.translation().normalized().dot(truth.translation() / length), -1.0, 1.0));
  constexpr double kDeg = 180.0 / std::numbers::pi;
  pair_geometry_errors_.push_back({Eigen::AngleAxisd(estimated.linear() * truth.linear().transpose()).angle() * kDeg,
                                   direction * kDeg, 100.0 * (estimated.translation().norm() / length - 1.0)});
}

void SimMission::insertShadowDepth(int uav, const perception::DepthResult& result, const perception::DepthRequest& request) {
  Drone& d = drones_[static_cast<std::size_t>(uav)];
  if (!result.ok()) {
    ++d.shadow_depth_failures;
    return;
  }
  Pose T_W_C = result.T_W_C;
  if (config_.evaluation.shadow_depth.insertion == ShadowPoses::kTruth) {
    const auto truth = world_->frameCameraPose(uav, request.reference.frame.sequence);
    if (!truth) {
      ++d.shadow_depth_failures;
      return;
    }
    T_W_C = *truth;
  }
  shadow_integration_.push_back(shadow_map_->integrateDepth(result.depth, T_W_C, world_->cameraIntrinsics()));
  ++d.shadow_depth_images;
}

double SimMission::exploredFraction() const { return eval::exploredFraction(map_->map(), reference_free_); }

void SimMission::recordCurve(double t) {
  if (t < next_curve_s_) return;
  explored_curve_.push_back({{t, map_->map().knownVolume(), exploredFraction()}});
  next_curve_s_ += config_.evaluation.explored_curve_period_s;
}

bool SimMission::over() const { return mission_->over(); }

double SimMission::minSeparation() const {
  double best = std::numeric_limits<double>::infinity();
  for (int a = 0; a < uavs(); ++a) {
    for (int b = a + 1; b < uavs(); ++b) {
      const auto& ta = world_->groundTruth(a);
      const auto& tb = world_->groundTruth(b);
      for (std::size_t i = 0; i < std::min(ta.size(), tb.size()); ++i)  // sampled together
        best = std::min(best, (ta[i].T_W_B.translation() - tb[i].T_W_B.translation()).norm());
    }
  }
  return best;
}

bool SimMission::advance(double sim_seconds) {
  if (ran_) return false;
  const auto wall0 = std::chrono::steady_clock::now();
  const TimePoint limit = std::min(clock_.now() + fromSeconds(sim_seconds), timeFromSeconds(options_.max_sim_time_s));
  executor_->runUntil([&] {
    recordCurve(toSeconds(clock_.now()));
    if (recorder_) recorder_->record(toSeconds(clock_.now()));
    return mission_->allDone();
  }, limit);
  stepped_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (over()) finish();
  return !ran_;
}

void SimMission::finish() {
  explored_curve_.push_back({{toSeconds(clock_.now()), map_->map().knownVolume(), exploredFraction()}});
  if (recorder_) recorder_->recordFinal(toSeconds(clock_.now()));
  wall_time_s_ = stepped_wall_s_;
  ran_ = true;
  summary_ = nlohmann::json();
}

void SimMission::run(const std::function<void(const MissionProgress&)>& progress, const std::function<bool()>& stop) {
  while (!ran_) {
    if (progress) {
      progress({simTime(), mission::phaseName(mission_->agent(0).status().phase), map_->map().knownVolume(), exploredFraction(),
                map_->frontiers().active().size(), mission_->pairsCompleted()});
    }
    if (stop && stop()) {
      interrupt("stopped by a signal at t = " + std::to_string(simTime()) + " s");
      return;
    }
    advance(options_.progress_period_s);
  }
}

void SimMission::interrupt(const std::string& why) {
  if (ran_) return;
  interrupted_ = why;
  finish();
}

SimMission::Drone& SimMission::droneFor(int uav) {
  if (uav < 0 || uav >= uavs()) throw InputError("no drone " + std::to_string(uav) + " in this mission");
  return drones_[static_cast<std::size_t>(uav)];
}

void SimMission::setPaused(int uav, bool paused) { mission_->setPaused(uav, paused); }

void SimMission::setLinkOutage(int uav, bool outage) {
  droneFor(uav).link->setOutage(outage);
}

void SimMission::returnHome(int uav) { mission_->returnHome(uav); }

void SimMission::landNow(int uav) { mission_->landNow(uav); }

void SimMission::setRegion(int uav, const std::optional<planning::GroundRegion>& region) { mission_->setRegion(uav, region); }

std::shared_ptr<const mission::MissionSnapshot> SimMission::snapshot(bool with_map) const {
  std::shared_ptr<mission::MissionSnapshot> s = mission_->snapshot(with_map);
  // What the simulator knows beside the mission: the explored share of the reachable space,
  // the scene's box, and where the drones truly are.
  s->explored_fraction = exploredFraction();
  s->finished = ran_;
  s->box_min = world_->scene().box.min;
  s->box_max = world_->scene().box.max;
  for (mission::DroneSnapshot& d : s->drones) {
    const auto& truth = world_->groundTruth(d.id);
    if (truth.empty()) continue;
    d.T_W_B = truth.back().T_W_B;
    d.velocity_W = truth.back().velocity_W;
    d.track = mission::decimatedTrack(truth.size(), [&](std::size_t i) { return truth[i].T_W_B.translation(); });
  }
  return s;
}

FlownPairViews SimMission::renderFlownPair(const mission::FlownPair& p, int max_matches) const {
  FlownPairViews out;
  out.reference = world_->renderRgb(p.T_W_C_reference, p.request_id);
  out.other = world_->renderRgb(p.T_W_C_other, p.request_id + 1);
  if (!p.depth_ok || p.depth_preview.empty() || max_matches <= 0) return out;
  const geometry::PinholeCamera camera(world_->cameraIntrinsics());
  const Pose T_C2_C1 = p.T_W_C_other.inverse() * p.T_W_C_reference;
  // An even grid over the preview: enough lines to judge the geometry, few enough to see them.
  const int w = p.depth_preview.width(), h = p.depth_preview.height();
  const int step = std::max(1, static_cast<int>(std::sqrt(double(w) * h / max_matches)));
  for (int y = step / 2; y < h; y += step) {
    for (int x = step / 2; x < w; x += step) {
      const float d = p.depth_preview.at(x, y);
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      const double u = double(x * p.preview_stride), v = double(y * p.preview_stride);
      const auto px = camera.project(T_C2_C1 * camera.backProject(u, v, double(d)));
      if (!px || !camera.inImage(*px)) continue;
      out.matches.push_back({float(u), float(v), float(px->x()), float(px->y())});
    }
  }
  return out;
}

eval::TrajectoryError SimMission::odometryError(int k) const {
  return eval::trajectoryError(mission_->agent(k).record().estimated, stampedTruth(world_->groundTruth(k)));
}

nlohmann::json SimMission::droneSummary(int k, double half_fov) {
  const Drone& drone = drones_[static_cast<std::size_t>(k)];
  const mission::AgentRecord& r = mission_->agent(k).record();
  nlohmann::json out = record::droneRecordJson(*mission_, k, config_.exploration.alignment.enabled);
  // Against the truth: the flight direction out of view, and the odometry's error.
  std::vector<eval::MotionSample> motion;
  for (const auto& g : world_->groundTruth(k)) motion.push_back({toSeconds(g.stamp), g.velocity_W, yawOf(g.T_W_B.linear())});
  out["fov_violation_s"] = eval::fovViolationSeconds(motion, half_fov, config_.evaluation.fov_min_speed_mps);
  const std::vector<eval::StampedPose> truth = stampedTruth(world_->groundTruth(k));
  const eval::TrajectoryError odo = eval::trajectoryError(r.estimated, truth);
  out["odometry"] = {{"ate_m", odo.ate_rmse_m}, {"ate_unaligned_m", odo.ate_unaligned_rmse_m}, {"rpe_m", odo.rpe_rmse_m},
                     {"rpe_deg", odo.rpe_rot_rmse_deg}};
  if (const auto* shadow = drone.shadow) {
    std::vector<eval::StampedPose> track;
    for (const perception::OdometryEstimate& e : shadow->shadowTrack()) {
      track.push_back({toSeconds(e.stamp), poseFromXyzYaw(e.position_W, e.yaw_rad)});
    }
    const eval::TrajectoryError s = eval::trajectoryError(track, truth);
    out["odometry"]["shadow_vio"] = {{"ate_m", s.ate_rmse_m}, {"ate_unaligned_m", s.ate_unaligned_rmse_m},
                                     {"rpe_m", s.rpe_rmse_m}, {"rpe_deg", s.rpe_rot_rmse_deg}};
  }
  if (drone.vio) out["odometry"]["vio"] = record::vioJson(drone.vio->stats());
  if (drone.anchor) out["odometry"]["map_anchor"] = record::mapAnchorJson(*drone.anchor);
  return out;
}

const nlohmann::json& SimMission::summary() {
  if (!summary_.is_null()) return summary_;
  const double half_fov = 0.5 * geometry::PinholeCamera(world_->cameraIntrinsics()).horizontalFov();
  nlohmann::json uavs_json = nlohmann::json::array();
  for (int k = 0; k < uavs(); ++k) uavs_json.push_back(droneSummary(k, half_fov));
  // Map quality: occupied voxel centres against points on the scene's surfaces in the box.
  std::vector<eval::Triangle> triangles;
  for (const auto& mesh : world_->scene().meshes)
    for (const auto& t : mesh.triangles)
      triangles.push_back({mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(), mesh.vertices[t[2]].cast<double>()});
  const auto& box = world_->scene().box;
  const std::vector<Vec3> reference =
      eval::sampleSurface(triangles, box.min, box.max, config_.evaluation.surface_points_per_m2, deriveSeed(config_.sim.seed, "eval-surface"));
  const std::vector<Vec3> reconstruction = map_->map().occupiedCenters();
  const std::span<const double> taus = eval::kMapQualityTausM;
  const eval::MapQuality mq = eval::mapQuality(reconstruction, reference, taus);

  const nlohmann::json totals = record::fleetTotalsJson(uavs_json);
  nlohmann::json map_json = mapQualityJson(mq);
  // The same map carried into the ground truth's frame by the ATE's alignment: what is left is
  // the map's inconsistency (surfaces mapped at different drifts), not its overall offset.
  // One drone only: a fleet's map joins several estimate frames.
  std::optional<nlohmann::json> map_aligned;
  if (uavs() == 1 && options_.odometry == mission::OdometrySource::kVio) {  // the shadow mode flies on the oracle
    const Pose T_G_E = odometryError(0).alignment;
    std::vector<Vec3> aligned;
    aligned.reserve(reconstruction.size());
    for (const Vec3& p : reconstruction) aligned.push_back(T_G_E * p);
    map_aligned = mapQualityJson(eval::mapQuality(aligned, reference, taus));
    const double rotation_deg = Eigen::AngleAxisd(T_G_E.linear()).angle() * 180.0 / std::numbers::pi;
    (*map_aligned)["alignment"] = {{"translation_m", T_G_E.translation().norm()}, {"rotation_deg", rotation_deg}};
  }
  const auto& agent_params = config_.agent;
  summary_ = {
      {"scene", world_->scene().name},
      {"seed", config_.sim.seed},
      {"modes", {{"sampling", enumName<exploration::SamplingMode>(config_.exploration.pairs.mode, exploration::kSamplingModeNames)},
                 {"pair_evaluation",
                  enumName<exploration::PairEvaluation>(config_.exploration.pairs.evaluation, exploration::kPairEvaluationNames)},
                 {"trajectory", enumName<trajectory::TrajectoryMode>(agent_params.planner.trajectory.mode, trajectory::kTrajectoryModeNames)},
                 {"depth", drones_.front().depth->name()},
                 {"odometry", drones_.front().odometry->name()},
                 {"fleet", uavs() > 1 ? std::string(fleetName()) : "single"}}},
      {"completed", totals["completed"].get<bool>() && !interrupted()},
      {"end_reason", interrupted() ? std::string("interrupted") : totals["end_reason"].get<std::string>()},
      {"recording_error", recordingError()},
      {"end_detail", interrupted() ? interrupted_ : totals["end_detail"].get<std::string>()},
      {"sim_time_s", toSeconds(clock_.now())},
      {"wall_time_s", wall_time_s_},
      {"realtime_factor", wall_time_s_ > 0.0 ? toSeconds(clock_.now()) / wall_time_s_ : 0.0},
      {"exploration_time_s", totals["exploration_time_s"]},
      {"path_length_m", totals["path_length_m"]},
      {"avg_velocity_mps", totals["avg_velocity_mps"]},
      {"energy", totals["energy"]},
      {"explored_fraction", exploredFraction()},
      {"known_volume_m3", map_->map().knownVolume()},
      {"collisions", totals["collisions"]},
      {"fov_violation_s", totals["fov_violation_s"]},
      {"planning_ms", record::planningTimingJson(*mission_)},
      {"map", map_json},
      {"odometry", uavs_json[0]["odometry"]},
      {"uavs", uavs_json},
  };
  if (map_aligned) summary_["map_aligned"] = *map_aligned;
  if (shadow_map_) {
    nlohmann::json shadow = mapQualityJson(eval::mapQuality(shadow_map_->map().occupiedCenters(), reference, taus));
    const ShadowDepthParams& p = config_.evaluation.shadow_depth;
    shadow["pair_geometry"] = enumName<ShadowPoses>(p.pair_geometry, kShadowPosesNames);
    shadow["insertion"] = enumName<ShadowPoses>(p.insertion, kShadowPosesNames);
    shadow["odometry"] = drones_.front().shadow ? "shadow VIO" : std::string(drones_.front().odometry->name());
    int images = 0, failures = 0;
    for (const Drone& d : drones_) {
      images += d.shadow_depth_images;
      failures += d.shadow_depth_failures;
    }
    shadow["depth_images"] = images;
    shadow["failed_pairs"] = failures;
    shadow["known_volume_m3"] = shadow_map_->map().knownVolume();
    // How far the poses it was triangulated with were from the truth, pair by pair.
    std::vector<double> rotation, direction, length;
    for (const auto& e : pair_geometry_errors_) {
      rotation.push_back(e[0]);
      direction.push_back(e[1]);
      length.push_back(std::abs(e[2]));
    }
    shadow["pair_geometry_error"] = {{"pairs", pair_geometry_errors_.size()},
                                     {"rotation_deg", record::medianAndP95(rotation)},
                                     {"baseline_direction_deg", record::medianAndP95(direction)},
                                     {"baseline_length_percent", record::medianAndP95(length)}};
    if (config_.evaluation.shadow_depth.align_to_map) shadow["alignment"] = record::alignmentJson(shadow_integration_);
    summary_["map_shadow"] = shadow;
  }
  if (uavs() > 1) summary_["min_separation_m"] = minSeparation();
  record::addFleetCoordination(*mission_, summary_);
  return summary_;
}



void SimMission::writeOutputs(const std::filesystem::path& dir) {
  makeOutputDir(dir);
  const nlohmann::json& s = summary();
  std::vector<record::OdometryTraces> traces;
  for (const Drone& d : drones_) traces.push_back({d.vio, d.anchor});
  record::writeMissionRecords(*mission_, traces, dir);
  for (int k = 0; k < uavs(); ++k) {
    record::writeAtomically(dir / ("groundtruth" + record::droneSuffix(k) + ".tum"), [&](const auto& p) { writeGroundTruthTum(world_->groundTruth(k), p); });
  }
  const auto& grid = map_->map().grid();
  record::writeAtomically(dir / "unexplored.ply", [&](const auto& p) {
    map::writePointCloudPly(p, eval::unexploredCenters(map_->map(), reference_free_), "reachable free voxels the map does not know",
                            grid.origin().z(), grid.maxCorner().z());
  });
  if (shadow_map_) {
    record::writeAtomically(dir / "map_shadow.bt", [&](const auto& p) { shadow_map_->map().tree().saveBinary(p); });
    record::writeAtomically(dir / "map_shadow.ply", [&](const auto& p) { map::saveOccupiedPly(shadow_map_->map(), p); });
  }
  record::writeText(dir / "explored.csv", [&](std::ostream& f) {
    f << "sim_time_s,known_volume_m3,explored_fraction\n";
    for (const auto& c : explored_curve_) f << c[0] << ',' << c[1] << ',' << c[2] << '\n';
  });
  if (recorder_ && recorder_->log()) {
    // The final map travels with the log, so that an exported log has it (a log cut by a kill
    // has the occupied voxels of its last /map/occupied only).
    std::vector<std::pair<std::string, std::string>> files;
    for (const char* name : {"map.bt", "map.ply"}) {
      std::ifstream in(dir / name, std::ios::binary);
      std::string bytes{std::istreambuf_iterator<char>(in), {}};
      if (in.bad()) throw FileError((dir / name).string() + ": cannot read it back for the log");
      files.emplace_back(name, std::move(bytes));
    }
    recorder_->close(files, s.dump(2), simTime());
  }
  record::writeText(dir / "summary.json", [&](std::ostream& f) { f << s.dump(2) << '\n'; });
}

namespace {
std::string vectorText(const Vec3& v) {
  std::ostringstream out;
  out.precision(17);
  out << v.x() << ' ' << v.y() << ' ' << v.z();
  return out.str();
}
}  // namespace

void SimMission::recordTo(const std::filesystem::path& path) {
  const std::map<std::string, std::string> metadata = {
      {"scene", world_->scene().name},
      {"seed", std::to_string(config_.sim.seed)},
      {"uavs", std::to_string(uavs())},
      {"depth", std::string(drones_.front().depth->name())},
      {"odometry", std::string(drones_.front().odometry->name())},
      {"fleet", uavs() > 1 ? std::string(fleetName()) : std::string("single")},
      {"max_sim_time_s", std::to_string(options_.max_sim_time_s)},
      {"box_min", vectorText(world_->scene().box.min)},
      {"box_max", vectorText(world_->scene().box.max)},
      {"voxel_size_m", std::to_string(map_->map().grid().resolution())}};
  auto log = std::make_unique<record::MissionLog>(path, config_.recording, uavs(), metadata, writeParams(config_));
  record::RecordedTruth truth;
  truth.pose_count = [this](int uav) { return world_->groundTruth(uav).size(); };
  truth.pose = [this](int uav, std::size_t i) {
    const sim::GroundTruthSample& g = world_->groundTruth(uav)[i];
    return std::pair{toSeconds(g.stamp), g.T_W_B};
  };
  truth.extras = [this](record::MissionLog& log) {
    for (; logged_curve_ < explored_curve_.size(); ++logged_curve_) {
      const auto& c = explored_curve_[logged_curve_];
      log.explored(c[0], c[1], c[2]);
    }
  };
  recorder_ = std::make_unique<record::MissionRecorder>(
      std::move(log), *mission_, depth_tap_, [this](bool with_map) { return snapshot(with_map); }, std::move(truth));
}

}  // namespace parallax::app
