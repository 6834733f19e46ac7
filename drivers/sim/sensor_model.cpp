#include "drivers/sim/sensor_model.h"

#include <cmath>
#include <numbers>

namespace parallax::sim {

void SensorParams::visit(ParamVisitor& v) {
  v.value("telemetry_rate_hz", telemetry_rate_hz, ParamRange::between(1.0, 200.0));
  v.value("velocity_resolution_mps", velocity_resolution_mps, ParamRange::nonNegative());
  v.value("attitude_resolution_deg", attitude_resolution_deg, ParamRange::nonNegative());
  v.value("height_resolution_m", height_resolution_m, ParamRange::nonNegative());
  v.value("stream_scale", stream_scale, ParamRange::between(0.1, 1.0));
  v.value("velocity_noise_std_mps", velocity_noise_std_mps, ParamRange::nonNegative());
  v.value("velocity_bias_x_mps", velocity_bias_x_mps, ParamRange::between(-1.0, 1.0));
  v.value("velocity_bias_y_mps", velocity_bias_y_mps, ParamRange::between(-1.0, 1.0));
  v.value("attitude_noise_std_deg", attitude_noise_std_deg, ParamRange::nonNegative());
  v.value("height_noise_std_m", height_noise_std_m, ParamRange::nonNegative());
  v.value("camera_rate_hz", camera_rate_hz, ParamRange::between(0.5, 60.0));
  v.value("stream_images", stream_images);
}

void SensorParams::validate() const {}

double quantize(double value, double resolution) {
  if (resolution <= 0.0) return value;
  return std::round(value / resolution) * resolution;
}

Telemetry measureTelemetry(const DroneState& truth, TimePoint stamp, double takeoff_z,
                           double gimbal_pitch_down_rad, const SensorParams& p, Rng& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  constexpr double kDeg = std::numbers::pi / 180.0;
  Telemetry t;
  t.stamp = stamp;
  const Vec3 bias(p.velocity_bias_x_mps, p.velocity_bias_y_mps, 0.0);
  for (int i = 0; i < 3; ++i) {
    t.velocity_W_mps[i] =
        quantize(truth.velocity_W[i] + bias[i] + p.velocity_noise_std_mps * n01(rng), p.velocity_resolution_mps);
  }
  auto angle = [&](double a) {
    return quantize((a / kDeg) + p.attitude_noise_std_deg * n01(rng), p.attitude_resolution_deg) * kDeg;
  };
  t.roll_rad = angle(truth.roll_rad);
  t.pitch_rad = angle(truth.pitch_rad);
  t.yaw_rad = wrapAngle(angle(truth.yaw_rad));
  t.height_m = quantize(truth.position_W.z() - takeoff_z + p.height_noise_std_m * n01(rng),
                        p.height_resolution_m);
  t.battery_percent = std::floor(truth.battery_percent);
  t.gimbal_pitch_down_rad = gimbal_pitch_down_rad;
  t.mode = truth.mode;
  return t;
}

}  // namespace parallax::sim
