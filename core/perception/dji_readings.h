#pragma once
// The drone's readings as the visual-inertial odometry integrates them: DJI's ground-frame
// velocity, yaw and barometric height at 10 Hz (perception-and-metrics.md §2), kept from a
// second before what the window and the latest frame may still integrate over.
//
// The velocity is piecewise linear through the readings (held before the first and after the
// last), so the trapezoid rule integrates it exactly; the yaw is interpolated between readings
// and extrapolated at the last rate past the newest.
//
// Thread contract: a value type; the odometry owns it.

#include <deque>
#include <optional>

#include "core/common/messages.h"
#include "core/common/pose.h"
#include "core/common/time.h"

namespace parallax::perception {

/// The σ model of the readings (VioParams declares and documents each).
struct ReadingsNoise {
  double velocity_random_walk_m_per_sqrt_s = 0.0;
  double velocity_bias_mps = 0.0;
  double displacement_sigma_floor_m = 0.0;
  double yaw_sigma_rad = 0.0;
};

class DjiReadings {
 public:
  explicit DjiReadings(const ReadingsNoise& noise) : noise_(noise) {}

  /// Appends a reading, unless it is not newer than the last (then false); readings more than
  /// a second older than `keep_from` go (two always stay).
  bool add(const Telemetry& reading, TimePoint keep_from);
  bool empty() const { return readings_.empty(); }
  const Telemetry& oldest() const { return readings_.front(); }
  const Telemetry& newest() const { return readings_.back(); }

  /// The integrated velocity from `from` to `to` (zero when to <= from).
  Vec3 displacement(TimePoint from, TimePoint to) const;
  /// σ of the displacement integrated over `dt_s`: random walk and bias, plus a floor.
  double displacementSigma(double dt_s) const;
  /// The reading nearest to `t` (nullopt when there is none).
  std::optional<Telemetry> nearest(TimePoint t) const;
  /// The barometric height above the take-off point nearest to `t` (0 without readings).
  double heightAt(TimePoint t) const;
  double yawAt(TimePoint t) const;
  /// σ of the yaw at t: the readings' σ, widened past the last reading (extrapolated).
  double yawSigmaAt(TimePoint t) const;
  /// From the last two readings.
  double yawRate() const;

 private:
  std::deque<Telemetry>::const_iterator firstAfter(TimePoint t) const;

  ReadingsNoise noise_;
  std::deque<Telemetry> readings_;
};

}  // namespace parallax::perception
