#include "core/trajectory/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace parallax::trajectory {

Trajectory::Trajectory(TimePoint start, UniformBspline spline) : start_(start), spline_(std::move(spline)) {
  if (spline_.dimension() != 4) throw std::invalid_argument("a trajectory is a 4-D (x, y, z, yaw) B-spline");
}

Trajectory Trajectory::translated(const Vec3& d_W) const {
  if (empty()) return *this;
  Eigen::MatrixXd points = spline_.controlPoints();
  points.leftCols<3>().rowwise() += d_W.transpose();  // a B-spline moves with its control points
  return Trajectory(start_, UniformBspline(std::move(points), spline_.knotSpan()));
}

TrajectoryState Trajectory::at(double t) const {
  TrajectoryState s;
  if (empty()) return s;
  const Eigen::VectorXd p = spline_.evaluate(t, 0), v = spline_.evaluate(t, 1);
  const Eigen::VectorXd a = spline_.evaluate(t, 2), j = spline_.evaluate(t, 3);
  s.position = p.head<3>();
  s.velocity = v.head<3>();
  s.acceleration = a.head<3>();
  s.jerk = j.head<3>();
  s.yaw_rad = wrapAngle(p(3));
  s.yaw_rate_radps = v(3);
  if (t >= duration()) {  // holding the end: at rest
    s.velocity.setZero();
    s.acceleration.setZero();
    s.jerk.setZero();
    s.yaw_rate_radps = 0.0;
  }
  return s;
}

TrajectoryStats Trajectory::stats(double sample_s) const {
  TrajectoryStats out;
  if (empty()) return out;
  out.duration_s = duration();
  const int n = std::max(1, static_cast<int>(std::ceil(out.duration_s / sample_s)));
  Eigen::VectorXd prev = spline_.evaluate(0.0, 0);
  for (int k = 1; k <= n; ++k) {
    const Eigen::VectorXd p = spline_.evaluate(out.duration_s * k / n, 0);
    out.length_m += (p.head<3>() - prev.head<3>()).norm();
    out.yaw_travel_rad += std::abs(p(3) - prev(3));  // the spline's yaw is unwrapped
    prev = p;
  }
  return out;
}

TrackingReference trackingReference(const TrajectoryState& s) {
  return TrackingReference{s.position, s.velocity, s.yaw_rad, s.yaw_rate_radps, s.acceleration};
}

TrackingReference Trajectory::reference(TimePoint t) const {
  return trackingReference(at(t));
}

}  // namespace parallax::trajectory
