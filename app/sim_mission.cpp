#include "app/sim_mission.h"

#include <algorithm>
#include <chrono>
#include <fstream>

#include "app/app_context.h"
#include "app/trajectory_io.h"
#include "core/common/errors.h"
#include "core/eval/metrics.h"
#include "core/mission/lockstep_executor.h"
#include "core/perception/pair_depth_estimator.h"
#include "drivers/sim/ground_truth.h"

namespace parallax::app {

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v.back();
}

}  // namespace

SimMission::SimMission(const AppConfig& config, const MissionOptions& options)
    : SimMission(config, sim::loadScene(sim::resolveScenePath(options.scene, resourceDir())), options) {}

SimMission::SimMission(const AppConfig& config, sim::Scene scene, const MissionOptions& options)
    : config_(config), options_(options) {
  config_.validate();
  if (options_.uavs != 1) {
    throw InputError("--uavs " + std::to_string(options_.uavs) +
                     ": this build explores with one drone; fleet exploration (core/fleet) is not built yet");
  }
  if (!(options_.max_sim_time_s > 0.0)) throw InputError("--max-sim-time must be positive");
  config_.sim.sensors.stream_images = false;  // the oracle needs no pixels
  const Vec3 box_min = scene.box.min, box_max = scene.box.max;
  world_ = std::make_unique<sim::SimWorld>(std::move(scene), config_.sim, options_.uavs);
  link_ = std::make_unique<sim::SimLink>(*world_, 0);
  odometry_ = std::make_unique<sim::OracleOdometry>(*world_, 0, config_.oracle.odometry);
  if (options_.depth == "oracle") {
    depth_ = std::make_unique<sim::OracleDepthEstimator>(*world_, config_.oracle.depth);
  } else if (options_.depth == "pairs") {
    estimator_ = std::make_unique<perception::PairDepthEstimator>(world_->cameraIntrinsics(), config_.perception.pair_depth);
    depth_ = std::make_unique<sim::SimFrameImages>(*world_, *estimator_);
  } else {
    throw InputError("--depth " + options_.depth + ": expected 'oracle' or 'pairs'");
  }
  map_ = std::make_unique<exploration::ExplorationMap>(box_min, box_max, world_->cameraIntrinsics(),
                                                       world_->gimbalPitchDownRad(), config_.exploration);
  agent_ = std::make_unique<mission::ExplorationAgent>(*link_, *odometry_, *depth_, *map_, world_->cameraIntrinsics(),
                                                       config_.agent);
  const auto& start = world_->scene().starts.front();
  reference_free_ = sim::reachableFreeVoxels(world_->renderer(), map_->map().grid(), start.position);
  const Duration step = fromSeconds(1.0 / config_.sim.physics_rate_hz);
  executor_ = std::make_unique<mission::LockstepExecutor>(clock_, step);
  executor_->add(*world_, step);
  executor_->add(*agent_, fromSeconds(0.05));
}

SimMission::~SimMission() = default;

double SimMission::exploredFraction() const { return eval::exploredFraction(map_->map(), reference_free_); }

void SimMission::recordCurve(double t) {
  if (t < next_curve_s_) return;
  explored_curve_.push_back({{t, map_->map().knownVolume(), exploredFraction()}});
  next_curve_s_ += config_.evaluation.explored_curve_period_s;
}

bool SimMission::over() const { return agent_->done() || clock_.now() >= timeFromSeconds(options_.max_sim_time_s); }

bool SimMission::advance(double sim_seconds) {
  if (ran_) return false;
  const auto wall0 = std::chrono::steady_clock::now();
  const TimePoint limit = std::min(clock_.now() + fromSeconds(sim_seconds), timeFromSeconds(options_.max_sim_time_s));
  executor_->runUntil([&] {
    recordCurve(toSeconds(clock_.now()));
    return agent_->done();
  }, limit);
  stepped_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (over()) finish();
  return !ran_;
}

void SimMission::finish() {
  explored_curve_.push_back({{toSeconds(clock_.now()), map_->map().knownVolume(), exploredFraction()}});
  wall_time_s_ = stepped_wall_s_;
  ran_ = true;
  summary_ = nlohmann::json();
}

void SimMission::run(const std::function<void(const MissionProgress&)>& progress) {
  while (!ran_) {
    if (progress) {
      progress({simTime(), mission::phaseName(agent_->phase()), map_->map().knownVolume(), exploredFraction(),
                map_->frontiers().active().size(), agent_->record().pairs_completed});
    }
    advance(options_.progress_period_s);
  }
}

mission::ExplorationAgent& SimMission::agentFor(int uav) {
  if (uav != 0) throw InputError("no drone " + std::to_string(uav) + " in this mission");
  return *agent_;
}

void SimMission::setPaused(int uav, bool paused) {
  if (paused) {
    agentFor(uav).pause(clock_.now());
  } else {
    agentFor(uav).resume(clock_.now());
  }
}

void SimMission::returnHome(int uav) { agentFor(uav).returnHome(clock_.now()); }

void SimMission::landNow(int uav) { agentFor(uav).landNow(clock_.now()); }

void SimMission::setRegion(int uav, const std::optional<planning::GroundRegion>& region) {
  agentFor(uav).setRegion(clock_.now(), region);
}

std::shared_ptr<const mission::MissionSnapshot> SimMission::snapshot() const {
  auto s = std::make_shared<mission::MissionSnapshot>();
  s->sim_time_s = simTime();
  s->explored_fraction = exploredFraction();
  s->known_volume_m3 = map_->map().knownVolume();
  s->finished = ran_;
  s->box_min = world_->scene().box.min;
  s->box_max = world_->scene().box.max;
  s->voxel_size_m = map_->map().grid().resolution();
  s->occupied = map_->map().occupiedCenters();
  for (const int id : map_->hgrid().relevantCells()) {
    const map::HGridCell& c = map_->hgrid().cell(id);
    s->hgrid_cells.push_back({c.min_W, c.max_W, -1});  // -1: no drone assigned (one drone: automatic)
  }
  for (const exploration::Frontier* f : map_->frontiers().active()) {
    mission::FrontierSnapshot fs{f->id, f->dormant, {}};
    for (const std::int64_t a : f->cells) fs.cells.push_back(map_->map().grid().center(map_->map().grid().fromAddress(a)));
    s->frontiers.push_back(std::move(fs));
    if (!f->pairs.empty()) s->pairs.push_back({f->id, f->pairs.front()});
  }
  mission::DroneSnapshot d;
  d.id = 0;
  d.phase = std::string(mission::phaseName(agent_->phase()));
  d.task = std::string(agent_->taskName());
  d.link = link_->linkState().status == LinkStatus::kConnected ? "connected" : "not connected";
  d.paused = agent_->paused();
  const auto& truth = world_->groundTruth(0);
  if (!truth.empty()) {
    d.T_W_B = truth.back().T_W_B;
    d.velocity_W = truth.back().velocity_W;
    const std::size_t stride = std::max<std::size_t>(1, truth.size() / 2000);
    for (std::size_t i = 0; i < truth.size(); i += stride) d.track.push_back(truth[i].T_W_B.translation());
    d.track.push_back(truth.back().T_W_B.translation());
  }
  if (const auto& t = agent_->telemetry()) {
    d.height_m = t->height_m;
    d.battery_percent = t->battery_percent;
  }
  d.target_frontier = agent_->targetFrontier();
  if (d.target_frontier >= 0) d.target_position = agent_->currentPlan().entry().position;
  if (const auto& r = agent_->region()) {
    d.has_region = true;
    d.region_min = r->min;
    d.region_max = r->max;
  }
  d.pairs_completed = agent_->record().pairs_completed;
  const trajectory::Trajectory& traj = agent_->trajectory();
  if (!traj.empty() && clock_.now() < traj.end()) {
    const int n = std::max(2, static_cast<int>(traj.duration() / 0.1));
    for (int k = 0; k <= n; ++k) d.planned.push_back(traj.at(traj.duration() * k / n).position);
  }
  s->drones.push_back(std::move(d));
  s->log = agent_->record().log;
  return s;
}

const nlohmann::json& SimMission::summary() {
  if (!summary_.is_null()) return summary_;
  const mission::AgentRecord& r = agent_->record();
  const eval::Efficiency eff = eval::efficiency(r.commanded);
  std::vector<eval::MotionSample> motion;
  std::vector<eval::StampedPose> truth;
  for (const auto& g : world_->groundTruth(0)) {
    motion.push_back({toSeconds(g.stamp), g.velocity_W, yawOf(g.T_W_B.linear())});
    truth.push_back({toSeconds(g.stamp), g.T_W_B});
  }
  const double half_fov = 0.5 * geometry::PinholeCamera(world_->cameraIntrinsics()).horizontalFov();
  const double fov_violation = eval::fovViolationSeconds(motion, half_fov, config_.evaluation.fov_min_speed_mps);
  const eval::TrajectoryError odo = eval::trajectoryError(r.estimated, truth);
  // Map quality: occupied voxel centres against points on the scene's surfaces in the box.
  std::vector<eval::Triangle> triangles;
  for (const auto& mesh : world_->scene().meshes)
    for (const auto& t : mesh.triangles)
      triangles.push_back({mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(), mesh.vertices[t[2]].cast<double>()});
  const auto& box = world_->scene().box;
  const std::vector<Vec3> reference =
      eval::sampleSurface(triangles, box.min, box.max, config_.evaluation.surface_points_per_m2, deriveSeed(config_.sim.seed, "eval-surface"));
  const std::vector<Vec3> reconstruction = map_->map().occupiedCenters();
  const std::vector<double> taus{0.05, 0.1, 0.2};
  const eval::MapQuality mq = eval::mapQuality(reconstruction, reference, taus);

  std::vector<double> planning, tour, refine, search, optimise, check, frontier_update;
  for (const auto& p : r.planning) {
    planning.push_back(p.total_ms);
    tour.push_back(p.tour_ms);
    refine.push_back(p.refine_ms);
    search.push_back(p.search_ms);
    optimise.push_back(p.optimise_ms);
    check.push_back(p.check_ms);
  }
  for (const auto& t : r.integration) frontier_update.push_back(t.frontier_ms);
  auto stats = [](const std::vector<double>& v) { return nlohmann::json{{"median", percentile(v, 0.5)}, {"p95", percentile(v, 0.95)}}; };
  const int collisions = r.collisions;
  const bool completed = r.exploration_finished && r.landed && !r.crashed && agent_->done();
  nlohmann::json uav = {
      {"id", 0},
      {"completed", completed},
      {"exploration_time_s", r.exploration_time_s},
      {"flight_time_s", eff.flight_time_s},
      {"path_length_m", eff.path_length_m},
      {"avg_velocity_mps", eff.avg_velocity_mps},
      {"energy", eff.energy},
      {"collisions", collisions},
      {"fov_violation_s", fov_violation},
      {"pairs", r.pairs_completed},
      {"depth_images", r.depth_images},
      {"plans", r.planning.size()},
      {"plan_failures", r.plan_failures},
      {"safety_stops", r.safety_stops},
      {"relaxed_hops", r.relaxed_hops},
      {"returned_home", r.returned_home},
      {"odometry", {{"ate_m", odo.ate_rmse_m}, {"ate_unaligned_m", odo.ate_unaligned_rmse_m}, {"rpe_m", odo.rpe_rmse_m},
                    {"rpe_deg", odo.rpe_rot_rmse_deg}}},
  };
  nlohmann::json map_json = {{"ahd_m", mq.ahd_m}, {"mean_map_to_mesh_m", mq.mean_r_to_g_m}, {"mean_mesh_to_map_m", mq.mean_g_to_r_m},
                             {"occupied_voxels", mq.reconstruction_points}, {"mesh_points", mq.reference_points}};
  for (const auto& at : mq.at) {
    if (std::abs(at.tau_m - 0.1) < 1e-9) {
      map_json["acc"] = at.acc;
      map_json["cov"] = at.cov;
    }
    char key[16];
    std::snprintf(key, sizeof key, "tau_%.2f", at.tau_m);
    map_json["at"][key] = {{"acc", at.acc}, {"cov", at.cov}};
  }
  const auto& agent_params = config_.agent;
  summary_ = {
      {"scene", world_->scene().name},
      {"seed", config_.sim.seed},
      {"modes", {{"sampling", enumName<exploration::SamplingMode>(config_.exploration.pairs.mode, exploration::kSamplingModeNames)},
                 {"pair_evaluation",
                  enumName<exploration::PairEvaluation>(config_.exploration.pairs.evaluation, exploration::kPairEvaluationNames)},
                 {"trajectory", enumName<trajectory::TrajectoryMode>(agent_params.planner.trajectory.mode, trajectory::kTrajectoryModeNames)},
                 {"depth", depth_->name()},
                 {"odometry", odometry_->name()}}},
      {"completed", completed},
      {"sim_time_s", toSeconds(clock_.now())},
      {"wall_time_s", wall_time_s_},
      {"realtime_factor", wall_time_s_ > 0.0 ? toSeconds(clock_.now()) / wall_time_s_ : 0.0},
      {"exploration_time_s", r.exploration_time_s},
      {"path_length_m", eff.path_length_m},
      {"avg_velocity_mps", eff.avg_velocity_mps},
      {"energy", eff.energy},
      {"explored_fraction", exploredFraction()},
      {"known_volume_m3", map_->map().knownVolume()},
      {"collisions", collisions},
      {"fov_violation_s", fov_violation},
      {"planning_ms", {{"median", percentile(planning, 0.5)}, {"p95", percentile(planning, 0.95)}, {"max", percentile(planning, 1.0)},
                       {"count", planning.size()},
                       {"stages", {{"frontier_update_per_depth_image", stats(frontier_update)}, {"tour", stats(tour)},
                                   {"refinement", stats(refine)}, {"astar", stats(search)}, {"optimisation", stats(optimise)},
                                   {"check", stats(check)}}}}},
      {"map", map_json},
      {"odometry", uav["odometry"]},
      {"uavs", nlohmann::json::array({uav})},
  };
  return summary_;
}

void SimMission::writeOutputs(const std::filesystem::path& dir) {
  makeOutputDir(dir);
  const nlohmann::json& s = summary();
  {
    std::ofstream f(dir / "summary.json");
    if (!f) throw FileError((dir / "summary.json").string() + ": cannot write file");
    f << s.dump(2) << '\n';
  }
  writeGroundTruthTum(world_->groundTruth(0), dir / "groundtruth.tum");
  writeEstimateTum(agent_->record().estimated, dir / "estimate.tum");
  map_->map().saveBinary(dir / "map.bt");
  map_->map().saveOccupiedPly(dir / "map.ply");
  std::ofstream curve(dir / "explored.csv");
  curve << "sim_time_s,known_volume_m3,explored_fraction\n";
  for (const auto& c : explored_curve_) curve << c[0] << ',' << c[1] << ',' << c[2] << '\n';
  std::ofstream log(dir / "log.txt");
  for (const auto& line : agent_->record().log) log << line << '\n';
}

}  // namespace parallax::app
