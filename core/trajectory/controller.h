#pragma once
// Trajectory tracking by velocity commands, as a DJI drone accepts them (virtual stick, ground
// frame, yaw rate). Paper: "The controller includes the feedback loop to account for the
// difference between sent and executed velocity commands, and its output is rounded to the
// resolution of the velocity readings."
//
//   v_des = v_ref + K_p (p_ref - p_est)                      position feedback (odometry)
//   v_cmd = v_des + K_i * integral(v_des - v_meas) dt        sent vs executed (telemetry)
//   yaw_rate_cmd = yaw_rate_ref + K_yaw wrap(yaw_ref - yaw_est)
// then clamped to the limits, kept in the camera's view (below), and rounded to 0.1 m/s and
// 0.1 deg/s.
//
// Keeping the motion in view: when the reference itself moves within the field of view (or
// barely moves), the feedback terms must not push the drone sideways or backwards faster than
// `in_view_free_speed_mps`: the part of v_cmd outside the cone of half-angle
// `in_view_half_angle_rad` around the yaw is cut to what keeps it in the cone, or the whole
// horizontal command to the free speed. This is the paper's rule for the planner carried into
// the tracking loop: at low speed the position feedback was 30 s of a 70 s FoV violation time.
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
  bool keep_motion_in_view = true;
  double in_view_half_angle_rad = 0.52;  // 30 deg: inside the camera's 34.9 deg with margin
  double in_view_free_speed_mps = 0.12;  // slower motion is not a FoV violation (0.15 in the metric)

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
  // The horizontal command with its out-of-view part cut (see the header comment).
  Eigen::Vector2d keepInView(const Eigen::Vector2d& v, const Eigen::Vector2d& v_ref, double yaw) const;
  ControllerParams params_;
  Vec3 integral_ = Vec3::Zero();
};

}  // namespace parallax::trajectory
