#pragma once
// The built-in simulator: a scene, an Embree renderer and several drones in lockstep.
//
// As a Component it integrates the drone dynamics up to the tick time in physics sub-steps,
// checks every drone's body sphere against the scene and the other drones, and produces the
// telemetry samples and camera frames each drone reports. SimLink exposes one drone as a
// VehicleLink. The ground-truth accessors exist for evaluation and for the oracle estimators;
// nothing on the link side sees them.
//
// Thread contract: thread-compatible (the executor's simulator thread owns it), except the
// frame queries for the depth workers (frameCameraPose, frameImage, renderDepth, renderRgb),
// which are thread-safe.

#include <deque>
#include <mutex>
#include <memory>
#include <optional>
#include <vector>

#include "core/common/component.h"
#include "core/common/random.h"
#include "core/common/vehicle_link.h"
#include "core/geometry/camera_model.h"
#include "drivers/sim/drone_model.h"
#include "drivers/sim/renderer.h"
#include "drivers/sim/scene.h"
#include "drivers/sim/sensor_model.h"

namespace parallax::sim {

struct SimParams {
  std::uint64_t seed = 1;
  double physics_rate_hz = 200.0;
  double groundtruth_rate_hz = 50.0;
  bool start_airborne = false;  // false: drones start landed below their start pose
  DroneParams drone;
  SensorParams sensors;
  geometry::CameraParams camera;
  RenderParams render;

  void visit(ParamVisitor& v);
  void validate() const;
};

struct GroundTruthSample {
  TimePoint stamp;
  Pose T_W_B = Pose::Identity();
  Vec3 velocity_W = Vec3::Zero();
};

class SimWorld final : public Component {
 public:
  /// Places `num_drones` drones at the scene's first start poses. Throws ConfigError when the
  /// scene has fewer start poses or a start is inside an obstacle.
  SimWorld(Scene scene, const SimParams& params, int num_drones);
  ~SimWorld() override;

  std::string_view name() const override { return "simulator"; }
  void tick(TimePoint now) override;

  int droneCount() const { return static_cast<int>(drones_.size()); }
  TimePoint now() const { return now_; }
  const Scene& scene() const { return scene_; }
  const SimParams& params() const { return params_; }
  const EmbreeRenderer& renderer() const { return *renderer_; }
  const geometry::CameraIntrinsics& cameraIntrinsics() const { return intrinsics_; }
  /// The streamed frames' camera (sensors.stream_scale of the full resolution).
  geometry::CameraIntrinsics streamIntrinsics() const { return intrinsics_.scaled(params_.sensors.stream_scale); }
  double gimbalPitchDownRad() const;

  // ---- ground truth: evaluation and oracles only ----
  const DroneState& droneState(UavId uav) const;
  Pose cameraPose(UavId uav) const;
  const std::vector<GroundTruthSample>& groundTruth(UavId uav) const;
  /// The true camera pose of a recent frame (the last `kFramePoseHistory` frames).
  std::optional<Pose> frameCameraPose(UavId uav, std::uint64_t sequence) const;
  /// The image of a recent frame, exactly as the link streams it (same pose, same noise).
  std::optional<RgbImage> frameImage(UavId uav, std::uint64_t sequence) const;
  DepthImage renderDepth(const Pose& T_W_C) const;
  RgbImage renderRgb(const Pose& T_W_C, std::uint64_t noise_seed) const;
  RgbImage renderRgb(const Pose& T_W_C, std::uint64_t noise_seed, const geometry::CameraIntrinsics& camera) const;

  // ---- link side (SimLink) ----
  bool command(UavId uav, const VelocityCommand& cmd);
  void action(UavId uav, VehicleAction action);
  /// Moves the telemetry, frames and events produced since the last call into `inbox`;
  /// frames get an image only when `render_images` is true.
  void takeOutputs(UavId uav, LinkInbox& inbox, bool render_images);
  /// What a dead radio loses: telemetry and frames. Events (collisions) stay queued: the drone
  /// records them and they arrive with the link, so no collision goes uncounted.
  void dropStreams(UavId uav);

 private:
  static constexpr std::size_t kFramePoseHistory = 1024;  // ~68 s of frames: a pair's two views
  struct FrameCapture {
    TimePoint stamp;
    std::uint64_t sequence;
    Pose T_W_C;
  };
  struct Drone {
    std::unique_ptr<DroneModel> model;
    Rng rng;
    double takeoff_z = 0.0;
    double ground_z = 0.0;
    double flight_z = 0.0;
    TimePoint next_telemetry;
    TimePoint next_frame;
    TimePoint next_groundtruth;
    std::uint64_t frame_sequence = 0;
    std::vector<Telemetry> telemetry;
    std::vector<FrameCapture> frames;
    std::deque<FrameCapture> recent_frames;  // for frameCameraPose
    std::vector<VehicleEvent> events;
    std::vector<GroundTruthSample> groundtruth;
    FlightMode last_mode = FlightMode::kLanded;
  };
  std::uint64_t frameNoiseSeed(UavId uav, std::uint64_t sequence) const;
  void physicsStep(double dt);
  void checkCollisions();
  void sample(Drone& d, UavId id);
  const Drone& drone(UavId uav) const;
  Drone& drone(UavId uav);

  Scene scene_;
  SimParams params_;
  std::unique_ptr<EmbreeRenderer> renderer_;
  geometry::CameraIntrinsics intrinsics_;
  std::vector<Drone> drones_;
  TimePoint now_{};
  mutable std::mutex frames_mutex_;  // recent_frames: appended by tick(), read by depth workers
};

/// One simulated drone as a VehicleLink.
class SimLink final : public VehicleLink {
 public:
  SimLink(SimWorld& world, UavId uav) : world_(world), uav_(uav) {}
  UavId uavId() const override { return uav_; }
  LinkState linkState() const override { return state_; }
  void poll(LinkInbox& inbox) override;
  void send(const VelocityCommand& command) override;
  void send(VehicleAction action) override;
  /// Rendered at once from the frame's pose and noise (SimWorld::frameImage), at the camera's
  /// full resolution; lost in an outage.
  void requestStill(std::uint64_t sequence) override;
  void takeStills(std::vector<CameraFrame>& stills) override;
  /// A radio outage (tests, experiments): nothing arrives, every command is dropped, the state
  /// is kLost; the drone brakes to a hover after its command timeout, as a DJI drone does.
  void setOutage(bool outage);
  bool outage() const { return outage_; }

 private:
  SimWorld& world_;
  UavId uav_;
  bool outage_ = false;
  LinkState state_{LinkStatus::kConnected, TimePoint{}, 0, 0};
  std::vector<CameraFrame> stills_;  // answered, not yet taken
};

}  // namespace parallax::sim
