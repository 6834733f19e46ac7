// The controller against the simulator's drone model: does the drone stop where the plan does?
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/trajectory/controller.h"
#include "core/trajectory/trajectory.h"
#include "drivers/sim/drone_model.h"

namespace parallax::trajectory {
namespace {

// A straight hop from rest to rest: a clamped uniform cubic B-spline, `length_m` along x.
Trajectory straightHop(double length_m, double knot_span_s) {
  const int inner = 6;
  Eigen::MatrixXd q(inner + 5, 4);
  for (int i = 0; i < q.rows(); ++i) {
    const double s = std::clamp(double(i - 2) / inner, 0.0, 1.0);
    q.row(i) << s * length_m, 0.0, 1.0, 0.0;
  }
  return Trajectory(TimePoint{}, UniformBspline(q, knot_span_s));
}

struct TrackingResult {
  double overshoot_m = 0.0;       // furthest beyond the end along the hop
  double max_lag_m = 0.0;         // largest distance to the reference while it moves
  double final_error_m = 0.0;     // 2 s after the end
};

TrackingResult fly(const Trajectory& hop, const ControllerParams& cp, const sim::DroneParams& dp) {
  sim::DroneModel drone(dp, Vec3(0, 0, 1), 0.0, FlightMode::kFlying);
  TrajectoryController controller(cp);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.03);
  const double physics_dt = 0.005, control_dt = 1.0 / cp.rate_hz, telemetry_dt = 0.1;
  Vec3 reading = Vec3::Zero();
  TrackingResult r;
  const double end_x = hop.at(hop.duration()).position.x();
  int k = 0;
  double next_control = 0.0, next_telemetry = 0.0;
  for (double t = 0.0; t < hop.duration() + 2.0; t = (++k) * physics_dt) {
    const TimePoint now = fromSeconds(t) + TimePoint{};
    if (t >= next_telemetry - 1e-9) {
      for (int i = 0; i < 3; ++i) reading[i] = std::round((drone.state().velocity_W[i] + noise(rng)) / 0.1) * 0.1;
      next_telemetry += telemetry_dt;
    }
    if (t >= next_control - 1e-9) {
      const TrackingReference ref = hop.reference(now);
      drone.command(controller.update(now, ref, drone.state().position_W, drone.state().yaw_rad, reading, control_dt), now);
      if (t <= hop.duration()) r.max_lag_m = std::max(r.max_lag_m, (ref.position - drone.state().position_W).norm());
      next_control += control_dt;
    }
    drone.step(physics_dt, now + fromSeconds(physics_dt));
    r.overshoot_m = std::max(r.overshoot_m, drone.state().position_W.x() - end_x);
  }
  r.final_error_m = (drone.state().position_W - hop.at(hop.duration()).position).norm();
  return r;
}

// A pair's hop, 1.2 m from hover to hover in 2.2-3.2 s (peak 0.5-0.75 m/s), as the planner
// makes them. The drone is the simulator's (0.35 s lag, 0.05 s latency, readings at 10 Hz with
// 0.1 m/s resolution). Viewpoints are planned 0.4 m from surfaces and the drone's body is 0.2 m:
// an overshoot of 0.24 m (the previous controller, which integrated the drone's nominal lag)
// put a drone into a crate in warehouse 2.
TEST(ClosedLoopTrackingTest, AHopEndsWhereThePlanDoes) {
  for (double span : {0.27, 0.3, 0.35, 0.4}) {
    const TrackingResult r = fly(straightHop(1.2, span), ControllerParams{}, sim::DroneParams{});
    EXPECT_LT(r.overshoot_m, 0.07) << "knot span " << span;
    EXPECT_LT(r.max_lag_m, 0.1) << "knot span " << span;
    EXPECT_LT(r.final_error_m, 0.06) << "knot span " << span;
  }
}

TEST(ClosedLoopTrackingTest, WithoutTheLeadAndTheNominalResponseTheHopOvershoots) {
  // The same loop with the drone's response taken as instantaneous: the feedforward has no
  // lead and the integral learns the lag. This is what the test above guards against.
  ControllerParams instant;
  instant.response_time_s = 0.01;
  instant.response_delay_s = 0.0;
  const TrackingResult r = fly(straightHop(1.2, 0.27), instant, sim::DroneParams{});
  EXPECT_GT(r.overshoot_m, 0.15);
}

}  // namespace
}  // namespace parallax::trajectory
