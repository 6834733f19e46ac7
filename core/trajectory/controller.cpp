#include "core/trajectory/controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace parallax::trajectory {

void ControllerParams::visit(ParamVisitor& v) {
  v.value("rate_hz", rate_hz, ParamRange::between(10.0, 20.0));
  v.value("position_gain", position_gain, ParamRange::nonNegative());
  v.value("velocity_integral_gain", velocity_integral_gain, ParamRange::nonNegative());
  v.value("integral_limit_mps", integral_limit_mps, ParamRange::nonNegative());
  v.value("response_time_s", response_time_s, ParamRange::between(0.01, 5.0));
  v.value("response_delay_s", response_delay_s, ParamRange::between(0.0, 2.0));
  v.value("yaw_gain", yaw_gain, ParamRange::nonNegative());
  v.value("max_horizontal_speed_mps", max_horizontal_speed_mps, ParamRange::positive());
  v.value("max_vertical_speed_mps", max_vertical_speed_mps, ParamRange::positive());
  v.value("max_yaw_rate_radps", max_yaw_rate_radps, ParamRange::positive());
  v.value("velocity_resolution_mps", velocity_resolution_mps, ParamRange::nonNegative());
  v.value("yaw_rate_resolution_degps", yaw_rate_resolution_degps, ParamRange::nonNegative());
  v.value("keep_motion_in_view", keep_motion_in_view);
  v.value("in_view_half_angle_rad", in_view_half_angle_rad, ParamRange::between(0.01, 1.57));
  v.value("in_view_free_speed_mps", in_view_free_speed_mps, ParamRange::nonNegative());
}

void ControllerParams::validate() const {}

namespace {
double roundTo(double value, double resolution) {
  return resolution > 0.0 ? std::round(value / resolution) * resolution : value;
}
}  // namespace

Eigen::Vector2d TrajectoryController::keepInView(const Eigen::Vector2d& v, const Eigen::Vector2d& v_ref,
                                                 const Eigen::Vector2d& v_meas, double yaw) const {
  const double free_speed = params_.in_view_free_speed_mps;
  const Eigen::Vector2d forward(std::cos(yaw), std::sin(yaw)), left(-forward.y(), forward.x());
  const double tan_half = std::tan(params_.in_view_half_angle_rad);
  auto inView = [&](const Eigen::Vector2d& u) {
    return u.norm() <= free_speed || std::abs(u.dot(left)) <= tan_half * u.dot(forward);
  };
  // A reference that leaves the view on purpose (a relaxed plan flown sideways) is followed.
  if (!inView(v_ref) || inView(v)) return v;
  const double f = v.dot(forward), l = v.dot(left);
  if (f > 0.0) {
    // The widest lateral part the cone allows at this forward speed, or the free speed.
    const double allowed = std::max(tan_half * f, std::sqrt(std::max(0.0, free_speed * free_speed - f * f)));
    return f * forward + std::clamp(l, -allowed, allowed) * left;
  }
  // Backwards: a brake while the drone still flies forward (it keeps moving in view until it
  // stops), then only as fast as the free speed. Clamping the brake too let a hop overshoot its
  // end by twice as much.
  const double allowed = free_speed + std::max(0.0, v_meas.dot(forward));
  return v.norm() <= allowed ? v : Eigen::Vector2d(v * (allowed / v.norm()));
}

TrajectoryController::TrajectoryController(const ControllerParams& params) : params_(params) { validateParams(params_); }

void TrajectoryController::reset() {
  integral_.setZero();
  nominal_.reset();
  sent_.clear();
}

Vec3 TrajectoryController::nominalResponse(TimePoint now, const Vec3& v_meas, double dt) {
  if (!nominal_) nominal_ = v_meas;  // at the start and after a reset: from what the drone does
  // The command in effect at the drone is the newest one sent at least L ago.
  const TimePoint effective = now - fromSeconds(params_.response_delay_s);
  while (sent_.size() > 1 && sent_[1].first <= effective) sent_.pop_front();
  if (!sent_.empty() && sent_.front().first <= effective) {
    *nominal_ += (1.0 - std::exp(-dt / params_.response_time_s)) * (sent_.front().second - *nominal_);
  }
  return *nominal_;
}

VelocityCommand TrajectoryController::update(TimePoint now, const TrackingReference& ref, const Vec3& p_est,
                                             double yaw_est, const Vec3& v_meas, double dt) {
  const Vec3 v_ff = ref.velocity + (params_.response_time_s + params_.response_delay_s) * ref.acceleration;
  const Vec3 v_des = v_ff + params_.position_gain * (ref.position - p_est);
  // Sent vs executed: what the readings show against what a nominal drone would fly by now.
  integral_ += params_.velocity_integral_gain * (nominalResponse(now, v_meas, dt) - v_meas) * dt;
  integral_ = integral_.cwiseMax(-params_.integral_limit_mps).cwiseMin(params_.integral_limit_mps);
  Vec3 v = v_des + integral_;
  const double h = v.head<2>().norm();
  if (h > params_.max_horizontal_speed_mps) v.head<2>() *= params_.max_horizontal_speed_mps / h;
  v.z() = std::clamp(v.z(), -params_.max_vertical_speed_mps, params_.max_vertical_speed_mps);
  if (params_.keep_motion_in_view) v.head<2>() = keepInView(v.head<2>(), ref.velocity.head<2>(), v_meas.head<2>(), yaw_est);
  double rate = ref.yaw_rate_radps + params_.yaw_gain * angleDiff(ref.yaw_rad, yaw_est);
  rate = std::clamp(rate, -params_.max_yaw_rate_radps, params_.max_yaw_rate_radps);

  VelocityCommand cmd;
  cmd.stamp = now;
  for (int i = 0; i < 3; ++i) cmd.velocity_W_mps[i] = roundTo(v[i], params_.velocity_resolution_mps);
  // What a nominal drone is asked to fly: the command without the compensation for this one.
  sent_.emplace_back(now, cmd.velocity_W_mps - integral_);
  constexpr double kDeg = std::numbers::pi / 180.0;
  cmd.yaw_rate_radps = roundTo(rate / kDeg, params_.yaw_rate_resolution_degps) * kDeg;
  return cmd;
}

}  // namespace parallax::trajectory
