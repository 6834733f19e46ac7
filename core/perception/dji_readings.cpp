#include "core/perception/dji_readings.h"

#include <algorithm>
#include <cmath>

namespace parallax::perception {

bool DjiReadings::add(const Telemetry& reading, TimePoint keep_from) {
  if (!readings_.empty() && reading.stamp <= readings_.back().stamp) return false;
  readings_.push_back(reading);
  while (readings_.size() > 2 && readings_[1].stamp < keep_from - fromSeconds(1.0)) readings_.pop_front();
  return true;
}

std::deque<Telemetry>::const_iterator DjiReadings::firstAfter(TimePoint t) const {
  return std::upper_bound(readings_.begin(), readings_.end(), t, [](TimePoint a, const Telemetry& r) { return a < r.stamp; });
}

Vec3 DjiReadings::displacement(TimePoint from, TimePoint to) const {
  if (readings_.empty() || to <= from) return Vec3::Zero();
  auto velocityAt = [&](TimePoint t) -> Vec3 {
    if (t <= readings_.front().stamp) return readings_.front().velocity_W_mps;
    if (t >= readings_.back().stamp) return readings_.back().velocity_W_mps;
    const auto it = firstAfter(t);
    const Telemetry& b = *it;
    const Telemetry& a = *std::prev(it);
    const double w = toSeconds(t - a.stamp) / toSeconds(b.stamp - a.stamp);
    return (1.0 - w) * a.velocity_W_mps + w * b.velocity_W_mps;
  };
  Vec3 sum = Vec3::Zero();
  TimePoint t = from;
  Vec3 v = velocityAt(from);
  for (auto it = firstAfter(from); it != readings_.end() && it->stamp < to; ++it) {
    sum += 0.5 * (v + it->velocity_W_mps) * toSeconds(it->stamp - t);
    t = it->stamp;
    v = it->velocity_W_mps;
  }
  sum += 0.5 * (v + velocityAt(to)) * toSeconds(to - t);
  return sum;
}

double DjiReadings::displacementSigma(double dt_s) const {
  const double dt = std::max(0.0, dt_s);
  const double random_walk = noise_.velocity_random_walk_m_per_sqrt_s * std::sqrt(dt);
  const double bias = noise_.velocity_bias_mps * dt;
  return std::hypot(random_walk, bias) + noise_.displacement_sigma_floor_m;
}

std::optional<Telemetry> DjiReadings::nearest(TimePoint t) const {
  if (readings_.empty()) return std::nullopt;
  const auto it = std::lower_bound(readings_.begin(), readings_.end(), t, [](const Telemetry& r, TimePoint a) { return r.stamp < a; });
  if (it == readings_.end()) return readings_.back();
  if (it == readings_.begin()) return *it;
  const auto prev = std::prev(it);
  return (t - prev->stamp) < (it->stamp - t) ? *prev : *it;
}

double DjiReadings::heightAt(TimePoint t) const {
  const auto r = nearest(t);
  return r ? r->height_m : 0.0;
}

double DjiReadings::yawRate() const {
  if (readings_.size() < 2) return 0.0;
  const Telemetry& a = readings_[readings_.size() - 2];
  const Telemetry& b = readings_.back();
  return angleDiff(b.yaw_rad, a.yaw_rad) / toSeconds(b.stamp - a.stamp);
}

double DjiReadings::yawAt(TimePoint t) const {
  if (readings_.empty()) return 0.0;
  if (t <= readings_.front().stamp) return readings_.front().yaw_rad;
  // A frame newer than the last reading (10 Hz readings, 15 Hz frames): at 1 rad/s holding the
  // last yaw would be 0.1 rad off, and the tight prior would push the error into the position.
  if (t >= readings_.back().stamp) return wrapAngle(readings_.back().yaw_rad + yawRate() * toSeconds(t - readings_.back().stamp));
  const auto it = firstAfter(t);
  const Telemetry& a = *std::prev(it);
  const double w = toSeconds(t - a.stamp) / toSeconds(it->stamp - a.stamp);
  return wrapAngle(a.yaw_rad + w * angleDiff(it->yaw_rad, a.yaw_rad));
}

double DjiReadings::yawSigmaAt(TimePoint t) const {
  const double sigma = noise_.yaw_sigma_rad;
  if (readings_.empty() || t <= readings_.back().stamp) return sigma;
  // The rate may change within the gap: half its extrapolated change as the extra σ.
  return sigma + 0.5 * std::abs(yawRate()) * toSeconds(t - readings_.back().stamp);
}

}  // namespace parallax::perception
