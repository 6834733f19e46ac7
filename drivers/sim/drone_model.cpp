#include "drivers/sim/drone_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace parallax::sim {

namespace {
constexpr double kGravity = 9.81;
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

void DroneParams::visit(ParamVisitor& v) {
  v.value("velocity_time_constant_s", velocity_time_constant_s, ParamRange::positive());
  v.value("max_acceleration_mps2", max_acceleration_mps2, ParamRange::positive());
  v.value("max_horizontal_speed_mps", max_horizontal_speed_mps, ParamRange::between(0.1, 23.0));
  v.value("max_vertical_speed_mps", max_vertical_speed_mps, ParamRange::between(0.1, 6.0));
  v.value("max_yaw_rate_degps", max_yaw_rate_degps, ParamRange::between(1.0, 100.0));
  v.value("yaw_rate_time_constant_s", yaw_rate_time_constant_s, ParamRange::positive());
  v.value("command_timeout_s", command_timeout_s, ParamRange::positive());
  v.value("max_command_rate_hz", max_command_rate_hz, ParamRange::between(5.0, 100.0));
  v.value("command_latency_s", command_latency_s, ParamRange::between(0.0, 1.0));
  v.value("body_radius_m", body_radius_m, ParamRange::between(0.05, 2.0));
  v.value("takeoff_speed_mps", takeoff_speed_mps, ParamRange::positive());
  v.value("landing_speed_mps", landing_speed_mps, ParamRange::positive());
  v.value("drag_tilt_rad_per_mps", drag_tilt_rad_per_mps, ParamRange::nonNegative());
  v.value("flight_time_min", flight_time_min, ParamRange::positive());
}

void DroneParams::validate() const {}

Pose DroneState::bodyPose() const {
  Pose T = Pose::Identity();
  // Aerospace roll/pitch to the FLU body: nose-up pitch is a negative rotation about +y (left),
  // right-side-down roll is a positive rotation about +x (forward).
  T.linear() = rotationFromRpy(roll_rad, -pitch_rad, yaw_rad);
  T.translation() = position_W;
  return T;
}

DroneModel::DroneModel(const DroneParams& params, const Vec3& position, double yaw, FlightMode mode)
    : params_(params) {
  validateParams(params_);
  state_.position_W = position;
  state_.yaw_rad = wrapAngle(yaw);
  state_.mode = mode;
  target_z_ = position.z();
}

bool DroneModel::command(const VelocityCommand& cmd, TimePoint now) {
  if (state_.mode != FlightMode::kFlying) return false;
  // Commands closer together than the accepted rate are dropped, as the DJI SDK does. A small
  // tolerance keeps a controller running exactly at the limit from losing every other command.
  const Duration min_interval = fromSeconds(0.95 / params_.max_command_rate_hz);
  if (last_accepted_ != TimePoint::min() && now - last_accepted_ < min_interval) return false;
  if (!cmd.velocity_W_mps.allFinite() || !std::isfinite(cmd.yaw_rate_radps)) return false;
  last_accepted_ = now;
  pending_.emplace_back(now + fromSeconds(params_.command_latency_s), cmd);
  return true;
}

void DroneModel::action(VehicleAction action, TimePoint now, double target_height_z, double ground_z) {
  if (state_.mode == FlightMode::kCrashed) return;
  pending_.clear();
  active_ = VelocityCommand{};
  active_since_ = TimePoint::min();
  switch (action) {
    case VehicleAction::kTakeOff:
      if (state_.mode == FlightMode::kLanded) {
        state_.mode = FlightMode::kTakingOff;
        target_z_ = target_height_z;
      }
      break;
    case VehicleAction::kLand:
      if (state_.mode == FlightMode::kFlying || state_.mode == FlightMode::kTakingOff) {
        state_.mode = FlightMode::kLanding;
        ground_z_ = ground_z;
      }
      break;
    case VehicleAction::kHover:
      active_since_ = now;  // zero velocity from now on
      break;
  }
}

void DroneModel::crash() {
  state_.mode = FlightMode::kCrashed;
  state_.velocity_W.setZero();
  state_.acceleration_W.setZero();
  state_.yaw_rate_radps = 0.0;
  pending_.clear();
}

Vec3 DroneModel::targetVelocity(TimePoint now) const {
  switch (state_.mode) {
    case FlightMode::kTakingOff: return Vec3(0, 0, params_.takeoff_speed_mps);
    case FlightMode::kLanding: return Vec3(0, 0, -params_.landing_speed_mps);
    case FlightMode::kFlying: break;
    default: return Vec3::Zero();
  }
  if (active_since_ == TimePoint::min() ||
      now - active_since_ > fromSeconds(params_.command_timeout_s)) {
    return Vec3::Zero();  // no recent command: brake to a hover
  }
  Vec3 v = active_.velocity_W_mps;
  const double h = v.head<2>().norm();
  if (h > params_.max_horizontal_speed_mps) v.head<2>() *= params_.max_horizontal_speed_mps / h;
  v.z() = std::clamp(v.z(), -params_.max_vertical_speed_mps, params_.max_vertical_speed_mps);
  return v;
}

void DroneModel::step(double dt, TimePoint now) {
  if (dt <= 0.0) return;
  // Commands whose latency has passed become active, in order.
  auto ready = std::stable_partition(pending_.begin(), pending_.end(),
                                     [&](const auto& p) { return p.first <= now; });
  for (auto it = pending_.begin(); it != ready; ++it) {
    active_ = it->second;
    active_since_ = it->first;
  }
  pending_.erase(pending_.begin(), ready);

  if (state_.mode == FlightMode::kLanded || state_.mode == FlightMode::kCrashed) {
    state_.velocity_W.setZero();
    state_.acceleration_W.setZero();
    state_.yaw_rate_radps = 0.0;
    updateAttitude();
    return;
  }

  const Vec3 v_target = targetVelocity(now);
  Vec3 accel = (v_target - state_.velocity_W) / params_.velocity_time_constant_s;
  // Never overshoot the target within one step, then cap the acceleration.
  if (accel.norm() * dt > (v_target - state_.velocity_W).norm()) accel = (v_target - state_.velocity_W) / dt;
  if (accel.norm() > params_.max_acceleration_mps2) accel *= params_.max_acceleration_mps2 / accel.norm();
  state_.acceleration_W = accel;
  state_.velocity_W += accel * dt;
  state_.position_W += state_.velocity_W * dt;

  const double max_rate = params_.max_yaw_rate_degps * kDegToRad;
  const bool commanded = state_.mode == FlightMode::kFlying && active_since_ != TimePoint::min() &&
                         now - active_since_ <= fromSeconds(params_.command_timeout_s);
  const double rate_target = commanded ? std::clamp(active_.yaw_rate_radps, -max_rate, max_rate) : 0.0;
  const double alpha = std::min(1.0, dt / params_.yaw_rate_time_constant_s);
  state_.yaw_rate_radps += alpha * (rate_target - state_.yaw_rate_radps);
  state_.yaw_rad = wrapAngle(state_.yaw_rad + state_.yaw_rate_radps * dt);

  if (state_.mode == FlightMode::kTakingOff && state_.position_W.z() >= target_z_) {
    state_.position_W.z() = target_z_;
    state_.velocity_W.z() = 0.0;
    state_.mode = FlightMode::kFlying;
    active_since_ = TimePoint::min();
  }
  if (state_.mode == FlightMode::kLanding && state_.position_W.z() <= ground_z_) {
    state_.position_W.z() = ground_z_;
    state_.velocity_W.setZero();
    state_.mode = FlightMode::kLanded;
  }
  state_.battery_percent =
      std::max(0.0, state_.battery_percent - 100.0 * dt / (params_.flight_time_min * 60.0));
  updateAttitude();
}

void DroneModel::updateAttitude() {
  // Thrust tilts towards the acceleration plus a drag-compensating tilt along the velocity.
  const Mat3 R_yaw = rotationFromYaw(state_.yaw_rad);
  const Vec3 a_B = R_yaw.transpose() * state_.acceleration_W;
  const Vec3 v_B = R_yaw.transpose() * state_.velocity_W;
  const double tilt_fwd = std::atan2(a_B.x(), kGravity) + params_.drag_tilt_rad_per_mps * v_B.x();
  const double tilt_left = std::atan2(a_B.y(), kGravity) + params_.drag_tilt_rad_per_mps * v_B.y();
  state_.pitch_rad = -tilt_fwd;  // accelerating forward pitches the nose down
  state_.roll_rad = -tilt_left;  // accelerating left rolls the left side down
}

}  // namespace parallax::sim
