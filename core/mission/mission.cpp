#include "core/mission/mission.h"

#include <algorithm>

#include "core/common/errors.h"
#include "core/mission/fleet_log_line.h"

namespace parallax::mission {

namespace {
// The planned trajectory is drawn from samples this far apart in time.
constexpr double kPlannedSampleS = 0.1;
}  // namespace

Mission::Mission(const Clock& clock, exploration::ExplorationMap& map, const geometry::CameraIntrinsics& camera,
                 std::vector<MissionDrone> drones, const MissionSetup& setup)
    : clock_(clock), map_(map), setup_(setup), drones_(std::move(drones)) {
  if (drones_.empty()) throw InputError("a mission needs at least one drone");
  const bool distributed = drones_.size() > 1 && setup_.fleet == FleetScheme::kRacer;
  for (std::size_t k = 0; k < drones_.size(); ++k) {
    const MissionDrone& d = drones_[k];
    if (!d.link || !d.odometry || !d.depth) {
      throw InputError("drone " + std::to_string(k) + " of the mission lacks its link, odometry or depth");
    }
    if (distributed && !d.own_map) throw InputError("drone " + std::to_string(k) + ": RACER's scheme needs each drone's own map");
    // The drones share the search's free-space table: it depends on the parameters only.
    auto tables = agents_.empty() ? nullptr : agents_.front()->planningTables();
    agents_.push_back(std::make_unique<ExplorationAgent>(*d.link, *d.odometry, *d.depth, distributed ? *d.own_map : map_, camera,
                                                         setup_.agent, std::move(tables)));
  }
  if (distributed) {
    std::vector<fleet::DistributedMember> members;
    for (std::size_t k = 0; k < agents_.size(); ++k) members.push_back({agents_[k]->fleetMember(), *drones_[k].own_map});
    racer_ = std::make_unique<fleet::DistributedFleet>(
        std::move(members), camera, setup_.racer,
        [this, camera](const perception::DepthResult& r) { map_.integrateDepth(r.depth, r.T_W_C, camera); });
  } else if (drones_.size() > 1) {
    std::vector<fleet::BaseNode::MemberRef> members;
    for (auto& a : agents_) members.emplace_back(a->fleetMember());
    base_ = std::make_unique<fleet::BaseNode>(map_, std::move(members), setup_.base_node);
  }
}

void Mission::schedule(LockstepExecutor& executor) {
  if (racer_) executor.add(*racer_, setup_.control_period);
  if (base_) executor.add(*base_, setup_.control_period);
  for (auto& a : agents_) executor.add(*a, setup_.control_period);
}

void Mission::schedule(ThreadedExecutor& executor) {
  // One thread: the agents and the coordination share the map.
  constexpr const char* kThread = "mission";
  if (racer_) executor.add(*racer_, setup_.control_period, kThread);
  if (base_) executor.add(*base_, setup_.control_period, kThread);
  for (auto& a : agents_) executor.add(*a, setup_.control_period, kThread);
}

bool Mission::allDone() const {
  return std::all_of(agents_.begin(), agents_.end(), [](const auto& a) { return a->status().done(); });
}

bool Mission::over() const { return allDone() || clock_.now() >= timeFromSeconds(setup_.max_time_s); }

ExplorationAgent& Mission::agentFor(int uav) {
  if (uav < 0 || uav >= uavs()) throw InputError("no drone " + std::to_string(uav) + " in this mission");
  return *agents_[static_cast<std::size_t>(uav)];
}

void Mission::took(int uav, OperatorCommand command, const std::optional<planning::GroundRegion>& region) {
  operator_actions_.push_back({toSeconds(clock_.now()), uav, command, region});
}

void Mission::setPaused(int uav, bool paused) {
  agentFor(uav).setPaused(clock_.now(), paused);
  took(uav, paused ? OperatorCommand::kPause : OperatorCommand::kResume);
}

void Mission::returnHome(int uav) {
  agentFor(uav).returnHome(clock_.now());
  took(uav, OperatorCommand::kReturnHome);
}

void Mission::landNow(int uav) {
  agentFor(uav).landNow(clock_.now());
  took(uav, OperatorCommand::kLand);
}

void Mission::setRegion(int uav, const std::optional<planning::GroundRegion>& region) {
  agentFor(uav).setRegion(clock_.now(), region);
  took(uav, region ? OperatorCommand::kSetRegion : OperatorCommand::kClearRegion, region);
}

int Mission::pairsCompleted() const {
  int pairs = 0;
  for (const auto& a : agents_) pairs += a->record().pairs_completed;
  return pairs;
}

std::vector<std::string> Mission::mergedLog() const {
  if (uavs() == 1) return agents_.front()->record().log;
  std::vector<std::string> lines;
  for (int k = 0; k < uavs(); ++k) {
    for (const std::string& line : agents_[static_cast<std::size_t>(k)]->record().log) lines.push_back(fleetLogLine(line, k));
  }
  if (base_) {
    for (const std::string& line : base_->log()) lines.push_back(fleetLogLine(line, -1));
  }
  // A stable sort on the stamp keeps each source's order within one time.
  std::stable_sort(lines.begin(), lines.end(), [](const std::string& x, const std::string& y) {
    return x.compare(0, kLogStampChars, y, 0, kLogStampChars) < 0;
  });
  return lines;
}

DroneSnapshot Mission::droneSnapshot(int k) const {
  const MissionDrone& drone = drones_[static_cast<std::size_t>(k)];
  const ExplorationAgent& agent = *agents_[static_cast<std::size_t>(k)];
  DroneSnapshot d;
  d.id = k;
  d.phase = agent.status().phase;
  d.task = std::string(describeStatus(agent.status()));
  d.link = drone.link->linkState().status;
  d.odometry = std::string(drone.odometry->name());
  if (const auto est = drone.odometry->latest()) {
    d.odometry += std::string(": ") + perception::qualityName(est->quality);
    d.T_W_B = poseFromXyzYaw(est->position_W, est->yaw_rad);
    d.velocity_W = est->velocity_W;
  }
  const auto& estimated = agent.record().estimated;
  d.track = decimatedTrack(estimated.size(), [&](std::size_t i) { return estimated[i].T_W_B.translation(); });
  d.paused = agent.status().paused;
  if (const auto& t = agent.telemetry()) {
    d.height_m = t->height_m;
    d.battery_percent = t->battery_percent;
  }
  d.target_frontier = agent.fleetMember().targetFrontier();
  if (d.target_frontier >= 0) d.target_position = agent.currentPlan().entry().position;
  if (const auto& r = agent.fleetMember().region()) {
    d.has_region = true;
    d.region_min = r->min;
    d.region_max = r->max;
  }
  d.pairs_completed = agent.record().pairs_completed;
  d.explored_m3 = agent.record().explored_m3;
  const trajectory::Trajectory& traj = agent.trajectory();
  if (!traj.empty() && clock_.now() < traj.end()) {
    const int n = std::max(2, static_cast<int>(traj.duration() / kPlannedSampleS));
    for (int i = 0; i <= n; ++i) d.planned.push_back(traj.at(traj.duration() * i / n).position);
  }
  return d;
}

std::shared_ptr<MissionSnapshot> Mission::snapshot(bool with_map) const {
  auto s = std::make_shared<MissionSnapshot>();
  s->sim_time_s = toSeconds(clock_.now());
  s->explored_fraction = -1.0;
  s->known_volume_m3 = map_.map().knownVolume();
  s->finished = over();
  s->box_min = map_.map().grid().origin();
  s->box_max = map_.map().grid().maxCorner();
  s->voxel_size_m = map_.map().grid().resolution();
  if (with_map) {
    // Copied once per change of the map, not at every publish.
    if (!occupied_ || occupied_revision_ != map_.map().occupiedRevision()) {
      occupied_ = std::make_shared<const std::vector<Vec3>>(map_.map().occupiedCenters());
      occupied_revision_ = map_.map().occupiedRevision();
    }
    s->occupied = occupied_;
  }
  const std::vector<int>* owners = base_ ? &base_->cellOwner() : racer_ ? &racer_->cellOwner() : nullptr;
  for (const int id : map_.hgrid().relevantCells()) {
    const map::HGridCell& c = map_.hgrid().cell(id);
    const int owner = owners && id < static_cast<int>(owners->size()) ? (*owners)[id] : -1;
    s->hgrid_cells.push_back({c.min_W, c.max_W, owner});  // -1: no drone assigned (one drone: automatic)
  }
  for (const exploration::Frontier* f : map_.frontiers().active()) {
    FrontierSnapshot fs{f->id, f->dormant, {}};
    if (with_map) {
      for (const std::int64_t a : f->cells) fs.cells.push_back(map_.map().grid().center(map_.map().grid().fromAddress(a)));
    }
    s->frontiers.push_back(std::move(fs));
    if (!f->pairs.empty()) s->pairs.push_back({f->id, f->pairs.front()});
  }
  for (int k = 0; k < uavs(); ++k) s->drones.push_back(droneSnapshot(k));
  for (const auto& a : agents_) {
    const auto& flown = a->record().flown_pairs;
    s->flown_pairs.insert(s->flown_pairs.end(), flown.begin(), flown.end());
  }
  std::stable_sort(s->flown_pairs.begin(), s->flown_pairs.end(), [](const auto& a, const auto& b) { return a->time_s < b->time_s; });
  if (with_map) s->log = mergedLog();
  return s;
}

}  // namespace parallax::mission
