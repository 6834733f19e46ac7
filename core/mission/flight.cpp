#include "core/mission/flight.h"

#include <cmath>

namespace parallax::mission {

Flight::Flight(VehicleLink& link, const trajectory::ControllerParams& params)
    : link_(link), controller_(params), rate_hz_(params.rate_hz) {}

void Flight::follow(const trajectory::Trajectory& t, std::optional<trajectory::TrajectoryCheckParams> held_to) {
  trajectory_ = t;
  following_ = true;
  held_to_ = std::move(held_to);
  hold_.reset();
  since_ = t.start();
  newPath();
}

void Flight::hover(const perception::OdometryEstimate& est) {
  hold_ = Hold{est.position_W, est.yaw_rad};
  following_ = false;
  since_ = est.stamp;
  controller_.reset();
  newPath();
}

void Flight::turnInPlace(const perception::OdometryEstimate& est, double yaw) {
  if (!hold_) hover(est);
  hold_->yaw = yaw;
}

void Flight::shift(const Vec3& d_W) {
  if (following_ && !trajectory_.empty()) {
    trajectory_ = trajectory_.translated(d_W);
    newPath();
  }
  if (hold_) hold_->position += d_W;
}

bool Flight::arrived(TimePoint now, const perception::OdometryEstimate& est, const ArrivalTolerance& tol) const {
  if (now < trajectory_.end()) return false;
  const trajectory::TrajectoryState goal = trajectory_.at(trajectory_.duration());
  const bool settled = (est.position_W - goal.position).norm() <= tol.position_m &&
                       std::abs(angleDiff(est.yaw_rad, goal.yaw_rad)) <= tol.yaw_rad && est.velocity_W.norm() <= tol.speed_mps;
  return settled || toSeconds(now - trajectory_.end()) >= tol.timeout_s;
}

trajectory::StartState Flight::startState(TimePoint now, const perception::OdometryEstimate& est) const {
  if (onTrajectory() && !trajectory_.empty()) {
    const trajectory::TrajectoryState s = trajectory_.at(now);
    return {s.position, s.velocity, s.yaw_rad, s.yaw_rate_radps};
  }
  return {est.position_W, Vec3::Zero(), est.yaw_rad, 0.0};
}

void Flight::control(TimePoint now, const perception::OdometryEstimate& est, bool paused, const Vec3& measured_velocity,
                     std::vector<eval::CommandSample>& commanded) {
  if (now < next_control_) return;
  const double dt = last_control_ == TimePoint{} ? 1.0 / rate_hz_ : toSeconds(now - last_control_);
  last_control_ = now;
  next_control_ = now + periodFromHz(rate_hz_);
  trajectory::TrackingReference ref;
  Vec3 jerk = Vec3::Zero();
  if (onTrajectory() && !paused) {
    const trajectory::TrajectoryState s = trajectory_.at(now);
    ref = trajectory::trackingReference(s);
    jerk = s.jerk;
  } else {
    if (!hold_) hold_ = Hold{est.position_W, est.yaw_rad};
    ref = {hold_->position, Vec3::Zero(), hold_->yaw, 0.0};
  }
  const VelocityCommand cmd = controller_.update(now, ref, est.position_W, est.yaw_rad, measured_velocity, dt);
  link_.send(cmd);
  commanded.push_back({toSeconds(now), ref.position, jerk});
}

}  // namespace parallax::mission
