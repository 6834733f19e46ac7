#pragma once
// Flight dynamics of a DJI-class drone under virtual-stick control: ground-frame velocity
// (vx, vy, vz) plus yaw rate. The drone tracks the commanded velocity with a first-order lag
// and an acceleration limit, respects horizontal, vertical and yaw-rate limits, accepts
// commands at up to 25 Hz and brakes to a hover when no command arrives for 0.5 s.
//
// Thread contract: thread-compatible.

#include "core/common/messages.h"
#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/common/time.h"

namespace parallax::sim {

struct DroneParams {
  double velocity_time_constant_s = 0.35;  // first-order velocity tracking
  double max_acceleration_mps2 = 2.5;
  double max_horizontal_speed_mps = 5.0;
  double max_vertical_speed_mps = 3.0;
  double max_yaw_rate_degps = 100.0;       // DJI VirtualStickRange: +-100 deg/s
  double yaw_rate_time_constant_s = 0.1;
  double command_timeout_s = 0.5;          // then brake to a hover
  double max_command_rate_hz = 25.0;       // DJI accepts 5-25 Hz; faster commands are dropped
  double command_latency_s = 0.05;         // link and flight-controller delay
  double body_radius_m = 0.2;              // Mini 3 Pro with propellers: ~0.36 m across
  double takeoff_speed_mps = 0.8;
  double landing_speed_mps = 0.6;
  double drag_tilt_rad_per_mps = 0.04;     // tilt needed to hold a speed against drag
  double flight_time_min = 34.0;           // battery: 100 % to 0 % in this many minutes

  void visit(ParamVisitor& v);
  void validate() const;
};

struct DroneState {
  Vec3 position_W = Vec3::Zero();
  Vec3 velocity_W = Vec3::Zero();
  Vec3 acceleration_W = Vec3::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
  FlightMode mode = FlightMode::kLanded;
  double battery_percent = 100.0;
  double roll_rad = 0.0;   // aerospace convention: positive = right side down
  double pitch_rad = 0.0;  // positive = nose up
  Pose bodyPose() const;   // T_W_B including roll and pitch
};

class DroneModel {
 public:
  DroneModel(const DroneParams& params, const Vec3& position, double yaw, FlightMode mode);

  /// Queues a velocity command sent at `now`; it takes effect after the command latency.
  /// Returns false (and ignores it) when the drone is not flying or commands come too fast.
  bool command(const VelocityCommand& cmd, TimePoint now);
  /// Take off to `target_height_z` (world z), land to `ground_z`, or hover in place.
  void action(VehicleAction action, TimePoint now, double target_height_z, double ground_z);
  /// Integrates the dynamics by dt ending at `now`.
  void step(double dt, TimePoint now);
  /// A collision stops the drone for good.
  void crash();

  const DroneState& state() const { return state_; }
  const DroneParams& params() const { return params_; }

 private:
  Vec3 targetVelocity(TimePoint now) const;
  void updateAttitude();

  DroneParams params_;
  DroneState state_;
  VelocityCommand active_{};          // the command in effect
  TimePoint active_since_{TimePoint::min()};
  std::vector<std::pair<TimePoint, VelocityCommand>> pending_;  // waiting out the latency
  TimePoint last_accepted_{TimePoint::min()};
  double target_z_ = 0.0;
  double ground_z_ = 0.0;
};

}  // namespace parallax::sim
