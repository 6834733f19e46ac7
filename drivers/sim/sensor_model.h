#pragma once
// What the drone reports, as a DJI Mini 3 Pro does: telemetry at 10 Hz with ground-frame
// velocity, attitude and height at 0.1 m/s, 0.1 deg and 0.1 m resolution plus noise, and
// camera frames at the camera rate. No IMU stream, no depth, no position.

#include "core/common/messages.h"
#include "core/common/params.h"
#include "core/common/random.h"
#include "drivers/sim/drone_model.h"

namespace parallax::sim {

struct SensorParams {
  double telemetry_rate_hz = 10.0;        // DJI state callbacks: every 100 ms
  double velocity_resolution_mps = 0.1;   // DJI OSD: int16 x 10
  double attitude_resolution_deg = 0.1;
  double height_resolution_m = 0.1;
  double velocity_noise_std_mps = 0.03;
  // A constant error of the drone's own velocity estimate (world x and y), before rounding:
  // the drift a VIO's loop closure takes out (tests). 0: none.
  double velocity_bias_x_mps = 0.0;
  double velocity_bias_y_mps = 0.0;
  double attitude_noise_std_deg = 0.05;
  double height_noise_std_m = 0.03;
  double camera_rate_hz = 15.0;
  bool stream_images = true;  // render the frames; off when nothing consumes images
  // The video stream's resolution as a share of the camera's. DJI's live stream is lower
  // resolution than its stills: VIO tracks the stream, depth pairs use full-size captures.
  double stream_scale = 0.5;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// Rounds to the nearest multiple of `resolution`.
double quantize(double value, double resolution);

/// Builds the telemetry sample the drone would report for its true state.
Telemetry measureTelemetry(const DroneState& truth, TimePoint stamp, double takeoff_z,
                           double gimbal_pitch_down_rad, const SensorParams& params, Rng& rng);

}  // namespace parallax::sim
