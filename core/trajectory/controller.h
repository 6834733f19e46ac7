#pragma once
// Trajectory tracking by velocity commands, as a DJI drone accepts them (virtual stick, ground
// frame, yaw rate). Paper: "The controller includes the feedback loop to account for the
// difference between sent and executed velocity commands, and its output is rounded to the
// resolution of the velocity readings."
//
//   v_des = v_ref + K_p (p_ref - p_est)                      position feedback (odometry)
//   v_cmd = v_des + K_i * integral(v_des - v_meas) dt        sent vs executed (telemetry)
//   yaw_rate_cmd = yaw_rate_ref + K_yaw wrap(yaw_ref - yaw_est)
// then clamped to the limits and rounded to 0.1 m/s and 0.1 deg/s.
//
// Thread contract: thread-compatible (one per drone).

#include "core/common/messages.h"
#include "core/common/params.h"
#include "core/common/pose.h"

namespace parallax::trajectory {

struct ControllerParams {
  double rate_hz = 10.0;                 // DJI virtual stick accepts 5-25 Hz
  double position_gain = 1.0;            // K_p, 1/s
  double velocity_integral_gain = 1.0;   // K_i, 1/s
  double integral_limit_mps = 0.3;       // anti-windup on the integral term
  double yaw_gain = 1.5;                 // K_yaw, 1/s
  double max_horizontal_speed_mps = 1.0;
  double max_vertical_speed_mps = 0.5;
  double max_yaw_rate_radps = 0.9;
  double velocity_resolution_mps = 0.1;  // DJI readings: 0.1 m/s
  double yaw_rate_resolution_degps = 0.1;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// The reference at the current time.
struct TrackingReference {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
};

class TrajectoryController {
 public:
  explicit TrajectoryController(const ControllerParams& params);
  /// One control step `dt` seconds after the previous one.
  VelocityCommand update(TimePoint now, const TrackingReference& ref, const Vec3& position_estimate,
                         double yaw_estimate, const Vec3& measured_velocity, double dt);
  /// Clears the integral (after a hover, a new trajectory, or a pause).
  void reset();
  const Vec3& integral() const { return integral_; }
  const ControllerParams& params() const { return params_; }

 private:
  ControllerParams params_;
  Vec3 integral_ = Vec3::Zero();
};

}  // namespace parallax::trajectory
