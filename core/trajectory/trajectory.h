#pragma once
// A planned flight: a 4-D uniform cubic B-spline (x, y, z, yaw) that starts at a time point.
// Yaw is stored unwrapped so that the spline is continuous; states report it wrapped.

#include "core/common/time.h"
#include "core/trajectory/bspline.h"
#include "core/trajectory/controller.h"

namespace parallax::trajectory {

struct TrajectoryState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
  Vec3 jerk = Vec3::Zero();
  double yaw_rad = 0.0;  // wrapped to (-pi, pi]
  double yaw_rate_radps = 0.0;
};

/// What the controller tracks of a state.
TrackingReference trackingReference(const TrajectoryState& s);

/// How a trajectory spends its time: what an operator asks of a slow plan.
struct TrajectoryStats {
  double duration_s = 0.0;
  double length_m = 0.0;        // path length of the position
  double yaw_travel_rad = 0.0;  // total rotation, |dyaw| summed (a spin counts 2 pi)
};

class Trajectory {
 public:
  Trajectory() = default;
  /// `spline` must be 4-dimensional.
  Trajectory(TimePoint start, UniformBspline spline);

  bool empty() const { return spline_.size() == 0; }
  TimePoint start() const { return start_; }
  TimePoint end() const { return start_ + fromSeconds(duration()); }
  double duration() const { return empty() ? 0.0 : spline_.duration(); }
  const UniformBspline& spline() const { return spline_; }

  /// The state `t` seconds after the start, clamped to [0, duration()].
  TrajectoryState at(double t) const;
  TrajectoryState at(TimePoint t) const { return at(toSeconds(t - start_)); }
  TrackingReference reference(TimePoint t) const;
  /// Length and rotation sampled every `sample_s` seconds.
  TrajectoryStats stats(double sample_s = 0.05) const;
  /// The same motion moved by `d_W` (the frame it was planned in was corrected).
  Trajectory translated(const Vec3& d_W) const;

 private:
  TimePoint start_{};
  UniformBspline spline_;
};

}  // namespace parallax::trajectory
