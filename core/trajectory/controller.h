#pragma once
// Trajectory tracking by velocity commands, as a DJI drone accepts them (virtual stick, ground
// frame, yaw rate). Paper: "The controller includes the feedback loop to account for the
// difference between sent and executed velocity commands, and its output is rounded to the
// resolution of the velocity readings."
//
//   v_ff  = v_ref + (tau + L) a_ref                         feedforward through the drone's lag
//   v_des = v_ff + K_p (p_ref - p_est)                       position feedback (odometry)
//   v_nom = a nominal drone's response to v_cmd - integral: delayed by L, first-order lag tau
//   v_cmd = v_des + K_i * integral(v_nom - v_meas) dt        sent vs executed (telemetry)
//   yaw_rate_cmd = yaw_rate_ref + K_yaw wrap(yaw_ref - yaw_est)
// then clamped to the limits, kept in the camera's view (below), and rounded to 0.1 m/s and
// 0.1 deg/s.
//
// Keeping the motion in view: when the reference itself moves within the field of view (or
// barely moves), the feedback terms must not push the drone sideways or backwards faster than
// `in_view_free_speed_mps`: the part of v_cmd outside the cone of half-angle
// `in_view_half_angle_rad` around the yaw is cut to what keeps it in the cone, or the whole
// horizontal command to the free speed; a brake backwards may add the drone's own forward
// speed (it stops in view). This is the paper's rule for the planner carried into the tracking
// loop: at low speed the position feedback was 30 s of a 70 s FoV violation time.
//
// Thread contract: thread-compatible (one per drone).

#include <deque>
#include <optional>
#include <utility>

#include "core/common/messages.h"
#include "core/common/params.h"
#include "core/common/pose.h"

namespace parallax::trajectory {

struct ControllerParams {
  double rate_hz = 10.0;                 // DJI virtual stick accepts 5-25 Hz
  double position_gain = 1.0;            // K_p, 1/s
  double velocity_integral_gain = 1.0;   // K_i, 1/s
  double integral_limit_mps = 0.3;       // anti-windup on the integral term
  // The drone's nominal velocity response (a DJI in virtual stick: a first-order lag after a
  // delay). The feedforward leads the reference by it, and the integral compares the readings
  // with it, so that it learns how the drone differs from nominal (under-run, wind) and not the
  // nominal lag itself: integrating the lag wound the integral up while the drone accelerated,
  // and a 1.2 m hop then overshot its end by 0.34 m (the pair hop that collided in warehouse 2).
  double response_time_s = 0.35;         // tau, the velocity time constant
  double response_delay_s = 0.1;         // L: command latency 0.05 s + the readings' age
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
  Vec3 acceleration = Vec3::Zero();  // the feedforward's lead through the drone's lag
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
  // v_nom at `now`: the nominal drone's response to the commands sent so far.
  Vec3 nominalResponse(TimePoint now, const Vec3& v_meas, double dt);
  // The horizontal command with its out-of-view part cut (see the header comment).
  Eigen::Vector2d keepInView(const Eigen::Vector2d& v, const Eigen::Vector2d& v_ref, const Eigen::Vector2d& v_meas,
                             double yaw) const;
  ControllerParams params_;
  Vec3 integral_ = Vec3::Zero();
  std::optional<Vec3> nominal_;                         // v_nom; none before the first step
  std::deque<std::pair<TimePoint, Vec3>> sent_;         // commands less the integral, within L
};

}  // namespace parallax::trajectory
