#include "drivers/sim/sim_world.h"

#include <cmath>
#include <numbers>
#include <string>

#include "core/common/check.h"
#include "core/common/errors.h"

namespace parallax::sim {

void SimParams::visit(ParamVisitor& v) {
  v.value("seed", seed);
  v.value("physics_rate_hz", physics_rate_hz, ParamRange::between(50.0, 2000.0));
  v.value("groundtruth_rate_hz", groundtruth_rate_hz);
  v.value("start_airborne", start_airborne);
  visitGroup(v, "drone", drone);
  visitGroup(v, "sensors", sensors);
  visitGroup(v, "camera", camera);
  visitGroup(v, "render", render);
}

void SimParams::validate() const {
  checkRange("groundtruth_rate_hz", groundtruth_rate_hz, 1.0, physics_rate_hz);
  validateGroup("drone", drone);
  validateGroup("sensors", sensors);
  validateGroup("camera", camera);
  validateGroup("render", render);
}

SimWorld::SimWorld(Scene scene, const SimParams& params, int num_drones)
    : scene_(std::move(scene)), params_(params) {
  validateParams(params_);
  renderer_ = std::make_unique<EmbreeRenderer>(scene_, params_.render);
  intrinsics_ = params_.camera.intrinsics();
  if (num_drones < 1 || num_drones > static_cast<int>(scene_.starts.size())) {
    throw ConfigError("scene '" + scene_.name + "' has " + std::to_string(scene_.starts.size()) +
                      " start pose(s); cannot place " + std::to_string(num_drones) + " drone(s)");
  }
  const double radius = params_.drone.body_radius_m;
  for (int i = 0; i < num_drones; ++i) {
    const StartPose& start = scene_.starts[i];
    if (renderer_->distanceToSurface(start.position, radius) < radius ||
        renderer_->insideGeometry(start.position)) {
      throw ConfigError("scene '" + scene_.name + "': start " + std::to_string(i) +
                        " is inside an obstacle");
    }
    Drone d;
    d.rng.seed(deriveSeed(params_.seed, "telemetry", i));
    const auto below = renderer_->castRay(start.position, -Vec3::UnitZ(), 100.0);
    const double surface_z = below ? start.position.z() - *below : scene_.box.min.z();
    // Resting on the ground: the body sphere just clear of the surface.
    d.ground_z = surface_z + radius + 0.05;
    d.flight_z = start.position.z();
    Vec3 p = start.position;
    if (!params_.start_airborne) p.z() = d.ground_z;
    d.takeoff_z = p.z();
    d.model = std::make_unique<DroneModel>(params_.drone, p, start.yaw_rad,
                                           params_.start_airborne ? FlightMode::kFlying : FlightMode::kLanded);
    d.last_mode = d.model->state().mode;
    drones_.push_back(std::move(d));
  }
  for (std::size_t i = 0; i < drones_.size(); ++i) sample(drones_[i], static_cast<UavId>(i));
}

SimWorld::~SimWorld() = default;

double SimWorld::gimbalPitchDownRad() const {
  return params_.camera.gimbal_pitch_down_deg * std::numbers::pi / 180.0;
}

const SimWorld::Drone& SimWorld::drone(UavId uav) const {
  PARALLAX_CHECK(uav >= 0 && uav < droneCount());
  return drones_[static_cast<std::size_t>(uav)];
}
SimWorld::Drone& SimWorld::drone(UavId uav) {
  PARALLAX_CHECK(uav >= 0 && uav < droneCount());
  return drones_[static_cast<std::size_t>(uav)];
}

void SimWorld::tick(TimePoint now) {
  const double max_dt = 1.0 / params_.physics_rate_hz;
  while (now_ < now) {
    const double dt = std::min(max_dt, toSeconds(now - now_));
    now_ = std::min(now, now_ + fromSeconds(dt));
    physicsStep(dt);
  }
}

void SimWorld::physicsStep(double dt) {
  for (Drone& d : drones_) d.model->step(dt, now_);
  checkCollisions();
  for (std::size_t i = 0; i < drones_.size(); ++i) sample(drones_[i], static_cast<UavId>(i));
}

void SimWorld::checkCollisions() {
  const double radius = params_.drone.body_radius_m;
  auto airborne = [](const Drone& d) {
    const FlightMode m = d.model->state().mode;
    return m != FlightMode::kLanded && m != FlightMode::kCrashed;
  };
  for (std::size_t i = 0; i < drones_.size(); ++i) {
    Drone& d = drones_[i];
    if (!airborne(d)) continue;
    const Vec3 p = d.model->state().position_W;
    const double clearance = renderer_->distanceToSurface(p, radius);
    if (clearance < radius) {
      d.model->crash();
      char detail[160];
      std::snprintf(detail, sizeof detail, "collision with the scene at (%.2f, %.2f, %.2f)",
                    p.x(), p.y(), p.z());
      d.events.push_back(VehicleEvent{now_, VehicleEvent::Kind::kCollision, detail});
    }
  }
  for (std::size_t i = 0; i < drones_.size(); ++i) {
    for (std::size_t j = i + 1; j < drones_.size(); ++j) {
      Drone& a = drones_[i];
      Drone& b = drones_[j];
      if (!airborne(a) && !airborne(b)) continue;
      if ((a.model->state().position_W - b.model->state().position_W).norm() >= 2.0 * radius) continue;
      for (auto [self, other] : {std::pair{&a, j}, std::pair{&b, i}}) {
        self->model->crash();
        self->events.push_back(VehicleEvent{now_, VehicleEvent::Kind::kCollision,
                                            "collision with drone " + std::to_string(other)});
      }
    }
  }
}

void SimWorld::sample(Drone& d, UavId id) {
  const DroneState& s = d.model->state();
  if (s.mode != d.last_mode) {
    static constexpr const char* kNames[] = {"landed", "taking off", "flying", "landing", "crashed"};
    d.events.push_back(VehicleEvent{now_, VehicleEvent::Kind::kModeChanged,
                                    std::string("mode: ") + kNames[static_cast<int>(s.mode)]});
    d.last_mode = s.mode;
  }
  if (now_ >= d.next_telemetry) {
    d.telemetry.push_back(
        measureTelemetry(s, now_, d.takeoff_z, gimbalPitchDownRad(), params_.sensors, d.rng));
    d.next_telemetry += periodFromHz(params_.sensors.telemetry_rate_hz);
  }
  if (now_ >= d.next_frame) {
    d.frames.push_back(FrameCapture{now_, d.frame_sequence++, cameraPose(id)});
    {
      std::lock_guard lock(frames_mutex_);  // depth workers read the history (frameCameraPose)
      d.recent_frames.push_back(d.frames.back());
      if (d.recent_frames.size() > kFramePoseHistory) d.recent_frames.pop_front();
    }
    d.next_frame += periodFromHz(params_.sensors.camera_rate_hz);
  }
  if (now_ >= d.next_groundtruth) {
    d.groundtruth.push_back(GroundTruthSample{now_, s.bodyPose(), s.velocity_W});
    d.next_groundtruth += periodFromHz(params_.groundtruth_rate_hz);
  }
}

const DroneState& SimWorld::droneState(UavId uav) const { return drone(uav).model->state(); }

Pose SimWorld::cameraPose(UavId uav) const {
  const DroneState& s = droneState(uav);
  return cameraPoseFromBody(s.position_W, s.yaw_rad, gimbalPitchDownRad());
}

const std::vector<GroundTruthSample>& SimWorld::groundTruth(UavId uav) const {
  return drone(uav).groundtruth;
}

std::optional<Pose> SimWorld::frameCameraPose(UavId uav, std::uint64_t sequence) const {
  std::lock_guard lock(frames_mutex_);
  for (const FrameCapture& f : drone(uav).recent_frames) {
    if (f.sequence == sequence) return f.T_W_C;
  }
  return std::nullopt;
}

std::uint64_t SimWorld::frameNoiseSeed(UavId uav, std::uint64_t sequence) const {
  return deriveSeed(params_.seed, "camera", (static_cast<std::uint64_t>(uav) << 40) | sequence);
}

std::optional<RgbImage> SimWorld::frameImage(UavId uav, std::uint64_t sequence) const {
  const auto pose = frameCameraPose(uav, sequence);
  if (!pose) return std::nullopt;
  return renderRgb(*pose, frameNoiseSeed(uav, sequence));
}

DepthImage SimWorld::renderDepth(const Pose& T_W_C) const {
  DepthImage depth;
  renderer_->render(T_W_C, intrinsics_, nullptr, &depth, 0);
  return depth;
}

RgbImage SimWorld::renderRgb(const Pose& T_W_C, std::uint64_t noise_seed) const {
  return renderRgb(T_W_C, noise_seed, intrinsics_);
}

RgbImage SimWorld::renderRgb(const Pose& T_W_C, std::uint64_t noise_seed, const geometry::CameraIntrinsics& camera) const {
  RgbImage rgb;
  renderer_->render(T_W_C, camera, &rgb, nullptr, noise_seed);
  return rgb;
}

bool SimWorld::command(UavId uav, const VelocityCommand& cmd) {
  Drone& d = drone(uav);
  return d.model->command(cmd, now_);
}

void SimWorld::action(UavId uav, VehicleAction action) {
  Drone& d = drone(uav);
  d.model->action(action, now_, d.flight_z, d.ground_z);
}

void SimWorld::takeOutputs(UavId uav, LinkInbox& inbox, bool render_images) {
  Drone& d = drone(uav);
  inbox.telemetry.insert(inbox.telemetry.end(), d.telemetry.begin(), d.telemetry.end());
  inbox.events.insert(inbox.events.end(), d.events.begin(), d.events.end());
  for (const FrameCapture& f : d.frames) {
    CameraFrame frame{f.stamp, f.sequence, nullptr};
    if (render_images) {
      frame.rgb = std::make_shared<const RgbImage>(renderRgb(f.T_W_C, frameNoiseSeed(uav, f.sequence), streamIntrinsics()));
    }
    inbox.frames.push_back(std::move(frame));
  }
  d.telemetry.clear();
  d.events.clear();
  d.frames.clear();
}

void SimWorld::dropStreams(UavId uav) {
  Drone& d = drone(uav);
  d.telemetry.clear();
  d.frames.clear();
}

void SimLink::poll(LinkInbox& inbox) {
  if (outage_) {
    world_.dropStreams(uav_);
    return;
  }
  world_.takeOutputs(uav_, inbox, world_.params().sensors.stream_images);
  state_.last_message = world_.now();
}

void SimLink::send(const VelocityCommand& command) {
  ++state_.commands_sent;
  if (outage_ || !world_.command(uav_, command)) ++state_.commands_dropped;
}

void SimLink::send(VehicleAction action) {
  if (!outage_) world_.action(uav_, action);
}

void SimLink::requestStill(std::uint64_t sequence) {
  if (outage_) return;
  CameraFrame still{world_.now(), sequence, nullptr};
  if (auto image = world_.frameImage(uav_, sequence)) still.rgb = std::make_shared<const RgbImage>(std::move(*image));
  stills_.push_back(std::move(still));
}

void SimLink::takeStills(std::vector<CameraFrame>& stills) {
  stills.insert(stills.end(), std::make_move_iterator(stills_.begin()), std::make_move_iterator(stills_.end()));
  stills_.clear();
}

void SimLink::setOutage(bool outage) {
  outage_ = outage;
  state_.status = outage ? LinkStatus::kLost : LinkStatus::kConnected;
}

}  // namespace parallax::sim
