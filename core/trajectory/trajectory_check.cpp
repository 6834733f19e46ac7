#include "core/trajectory/trajectory_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/trajectory/clearance.h"

namespace parallax::trajectory {

void TrajectoryCheckParams::visit(ParamVisitor& v) {
  v.value("min_clearance_m", min_clearance_m, ParamRange::nonNegative());
  v.value("start_relief_m", start_relief_m, ParamRange::nonNegative());
  v.value("start_relief_tolerance_m", start_relief_tolerance_m, ParamRange::nonNegative());
  v.value("start_relief_floor_m", start_relief_floor_m);
  v.value("unknown_clearance_m", unknown_clearance_m, ParamRange::nonNegative());
  v.value("relaxed_unknown_clearance_m", relaxed_unknown_clearance_m, ParamRange::nonNegative());
  v.value("sample_period_s", sample_period_s, ParamRange::between(1e-3, 1.0));
  v.value("limit_tolerance", limit_tolerance, ParamRange::between(1.0, 2.0));
  v.value("fov_min_speed_mps", fov_min_speed_mps, ParamRange::nonNegative());
  v.value("half_fov_rad", half_fov_rad, ParamRange::between(0.05, 3.2));
  v.value("min_separation_m", min_separation_m, ParamRange::nonNegative());
}

void TrajectoryCheckParams::validate() const {
  checkRange("start_relief_floor_m", start_relief_floor_m, 0.0, min_clearance_m);
}

namespace {
// The place is part of the message: a rejection names where, so that it can be found in the map.
std::string describe(const char* what, double value, double t, const Eigen::Vector3d& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %.2f at t = %.2f s (%.2f, %.2f, %.2f)", what, value, t, p.x(), p.y(), p.z());
  return buf;
}

std::string describe(const char* what, double t, const Eigen::Vector3d& p) {
  char buf[144];
  std::snprintf(buf, sizeof buf, "%s at t = %.2f s (%.2f, %.2f, %.2f)", what, t, p.x(), p.y(), p.z());
  return buf;
}
}  // namespace

TrajectoryCheck checkTrajectory(const Trajectory& trajectory, const map::OccupancyMap& map, const map::Esdf& esdf,
                                const DynamicLimits& limits, const TrajectoryCheckParams& params, const CheckScope& scope) {
  TrajectoryCheck out;
  if (trajectory.empty()) {
    out.failure = CheckFailure::kEmpty;
    out.reason = "empty trajectory";
    out.first_failure_s = 0.0;
    return out;
  }
  auto fail = [&](CheckFailure failure, std::string reason, double t) {
    if (!out.ok()) return;
    out.failure = failure;
    out.reason = std::move(reason);
    out.first_failure_s = t;
  };
  const double t0 = std::max(0.0, scope.from_s);
  const double t1 = std::min(trajectory.duration(), scope.to_s);
  const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / params.sample_period_s)));
  const double dt = (t1 - t0) / n;
  const double tol = params.limit_tolerance;
  // The relief is measured from the trajectory's start even when checking its rest (monitor).
  const Eigen::Vector3d start = trajectory.at(0.0).position;
  const double relief_clearance = startReliefClearance(clearanceAt(start, map, esdf, scope.margin), params.start_relief_tolerance_m,
                                                      params.start_relief_floor_m, params.min_clearance_m);
  // Two drones already closer than min_separation_m (one stopped beside another's path) may
  // fly anything that does not bring them closer: without this relief each rejected every
  // trajectory, itself included, and both hovered until the mission ended.
  std::vector<double> required_separation;
  if (scope.neighbours) {
    for (const PredictedPath& other : *scope.neighbours) {
      const double at_start = (start - other.positionAt(trajectory.start())).norm();
      required_separation.push_back(std::min(params.min_separation_m, at_start - params.start_relief_tolerance_m));
    }
  }
  double travelled = 0.0;  // path length from the start to the sample, bounded below by the chord
  Eigen::Vector3d previous = start;
  if (t0 > 0.0) travelled = (trajectory.at(t0).position - start).norm();
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k * dt;
    const TrajectoryState s = trajectory.at(t);
    if (k > 0) travelled += (s.position - previous).norm();
    previous = s.position;
    if (!map.grid().containsPoint(s.position)) {
      fail(CheckFailure::kOutsideMap, describe("outside the map box", t, s.position), t);
      continue;
    }
    const map::VoxelState state = map.stateAt(s.position);
    if (state != map::VoxelState::kFree) {
      const bool unknown = state == map::VoxelState::kUnknown;
      fail(unknown ? CheckFailure::kUnknownSpace : CheckFailure::kOccupiedSpace,
           describe(unknown ? "unknown space" : "occupied space", t, s.position), t);
    }
    const double unknown_margin = scope.heading_relaxed ? params.relaxed_unknown_clearance_m : params.unknown_clearance_m;
    if (scope.unknown_margin && state == map::VoxelState::kFree && map.unknownWithin(s.position, unknown_margin)) {
      fail(CheckFailure::kNearUnknown, describe("unknown space within (m)", unknown_margin, t, s.position), t);
    }
    const double d = clearanceAt(s.position, map, esdf, scope.margin);
    out.min_clearance_m = std::min(out.min_clearance_m, d);
    const double required = travelled <= params.start_relief_m ? relief_clearance : params.min_clearance_m;
    if (d < required) fail(CheckFailure::kClearance, describe("clearance (m)", d, t, s.position), t);
    const double speed = s.velocity.head<2>().norm();
    out.max_speed_mps = std::max(out.max_speed_mps, speed);
    out.max_yaw_rate_radps = std::max(out.max_yaw_rate_radps, std::abs(s.yaw_rate_radps));
    if (scope.limits) {
      if (speed > tol * limits.max_velocity_mps) fail(CheckFailure::kSpeed, describe("horizontal speed (m/s)", speed, t, s.position), t);
      if (std::abs(s.velocity.z()) > tol * limits.max_vertical_velocity_mps) fail(CheckFailure::kVerticalSpeed, describe("vertical speed (m/s)", s.velocity.z(), t, s.position), t);
      if (s.acceleration.norm() > tol * limits.max_acceleration_mps2) fail(CheckFailure::kAcceleration, describe("acceleration (m/s^2)", s.acceleration.norm(), t, s.position), t);
      if (std::abs(s.yaw_rate_radps) > tol * limits.max_yaw_rate_radps) fail(CheckFailure::kYawRate, describe("yaw rate (rad/s)", s.yaw_rate_radps, t, s.position), t);
    }
    if (scope.neighbours) {
      const TimePoint at = trajectory.start() + fromSeconds(t);
      for (std::size_t i = 0; i < scope.neighbours->size(); ++i) {
        const PredictedPath& other = (*scope.neighbours)[i];
        const double sep = (s.position - other.positionAt(at)).norm();
        out.min_separation_m = std::min(out.min_separation_m, sep);
        if (sep < required_separation[i]) {
          if (out.ok()) out.conflict_uav = other.uav;
          char what[64];
          std::snprintf(what, sizeof what, "separation from drone %d (m)", other.uav);
          fail(CheckFailure::kSeparation, describe(what, sep, t, s.position), t);
        }
      }
    }
    if (speed >= params.fov_min_speed_mps) {
      const double off = std::abs(angleDiff(std::atan2(s.velocity.y(), s.velocity.x()), s.yaw_rad));
      if (off > params.half_fov_rad) {
        out.fov_violation_s += (k == 0 || k == n) ? 0.5 * dt : dt;
        if (scope.field_of_view) fail(CheckFailure::kFieldOfView, describe("flight direction outside the field of view (rad)", off, t, s.position), t);
      }
    }
  }
  return out;
}

}  // namespace parallax::trajectory
