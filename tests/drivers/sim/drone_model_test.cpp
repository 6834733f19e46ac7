#include <gtest/gtest.h>

#include <numbers>

#include "drivers/sim/drone_model.h"

namespace parallax::sim {
namespace {

constexpr double kDt = 0.005;

// Runs the model for `seconds`, sending `cmd` at `rate_hz` (0 = never).
void fly(DroneModel& m, TimePoint& t, double seconds, const VelocityCommand& cmd, double rate_hz) {
  const int steps = static_cast<int>(std::round(seconds / kDt));
  const int every = rate_hz > 0 ? static_cast<int>(std::round(1.0 / (rate_hz * kDt))) : 0;
  for (int i = 0; i < steps; ++i) {
    if (every > 0 && i % every == 0) m.command(cmd, t);
    t += fromSeconds(kDt);
    m.step(kDt, t);
  }
}

DroneParams noLatency() {
  DroneParams p;
  p.command_latency_s = 0.0;
  return p;
}

TEST(DroneModelTest, FirstOrderStepResponseReachesTheCommandedVelocity) {
  DroneParams p = noLatency();
  p.max_acceleration_mps2 = 100.0;  // isolate the first-order lag
  DroneModel m(p, Vec3(0, 0, 1), 0.0, FlightMode::kFlying);
  TimePoint t{};
  const VelocityCommand cmd{t, Vec3(1.0, 0, 0), 0.0};
  fly(m, t, p.velocity_time_constant_s, cmd, 20);
  EXPECT_NEAR(m.state().velocity_W.x(), 1.0 - std::exp(-1.0), 0.02);  // 63 % after one tau
  fly(m, t, 5 * p.velocity_time_constant_s, cmd, 20);
  EXPECT_NEAR(m.state().velocity_W.x(), 1.0, 0.01);
}

TEST(DroneModelTest, AccelerationIsLimited) {
  DroneParams p = noLatency();
  p.max_acceleration_mps2 = 1.0;
  DroneModel m(p, Vec3(0, 0, 1), 0.0, FlightMode::kFlying);
  TimePoint t{};
  fly(m, t, 0.5, VelocityCommand{t, Vec3(4.0, 0, 0), 0.0}, 20);
  EXPECT_LE(m.state().velocity_W.x(), 0.5 + 1e-9);
  EXPECT_NEAR(m.state().velocity_W.x(), 0.5, 0.01);
}

TEST(DroneModelTest, HorizontalVerticalAndYawRateLimitsHold) {
  DroneParams p = noLatency();
  DroneModel m(p, Vec3(0, 0, 1), 0.0, FlightMode::kFlying);
  TimePoint t{};
  fly(m, t, 6.0, VelocityCommand{t, Vec3(20, 20, 20), 10.0}, 20);
  // The first-order lag converges to the limits from below and never exceeds them.
  EXPECT_LE(m.state().velocity_W.head<2>().norm(), p.max_horizontal_speed_mps + 1e-9);
  EXPECT_NEAR(m.state().velocity_W.head<2>().norm(), p.max_horizontal_speed_mps, 1e-3);
  EXPECT_LE(m.state().velocity_W.z(), p.max_vertical_speed_mps + 1e-9);
  EXPECT_NEAR(m.state().velocity_W.z(), p.max_vertical_speed_mps, 1e-3);
  EXPECT_NEAR(m.state().yaw_rate_radps, p.max_yaw_rate_degps * std::numbers::pi / 180, 1e-3);
}

TEST(DroneModelTest, BrakesToAHoverWhenCommandsStop) {
  DroneModel m(noLatency(), Vec3(0, 0, 1), 0.0, FlightMode::kFlying);
  TimePoint t{};
  fly(m, t, 3.0, VelocityCommand{t, Vec3(1, 0, 0), 0.5}, 20);
  ASSERT_GT(m.state().velocity_W.x(), 0.9);
  fly(m, t, 0.45, {}, 0);  // still inside the 0.5 s timeout: keeps flying
  EXPECT_GT(m.state().velocity_W.x(), 0.9);
  fly(m, t, 3.0, {}, 0);
  EXPECT_NEAR(m.state().velocity_W.norm(), 0.0, 1e-3);
  EXPECT_NEAR(m.state().yaw_rate_radps, 0.0, 1e-3);
}

TEST(DroneModelTest, CommandsFasterThanTheAcceptedRateAreDropped) {
  DroneModel m(noLatency(), Vec3(0, 0, 1), 0.0, FlightMode::kFlying);
  const TimePoint t0{};
  EXPECT_TRUE(m.command(VelocityCommand{t0, Vec3(1, 0, 0), 0}, t0));
  EXPECT_FALSE(m.command(VelocityCommand{t0, Vec3(1, 0, 0), 0}, t0 + fromSeconds(0.01)));
  EXPECT_TRUE(m.command(VelocityCommand{t0, Vec3(1, 0, 0), 0}, t0 + fromSeconds(0.04)));
}

TEST(DroneModelTest, CommandLatencyDelaysTheResponse) {
  DroneParams p;
  p.command_latency_s = 0.1;
  DroneModel m(p, Vec3(0, 0, 1), 0.0, FlightMode::kFlying);
  TimePoint t{};
  m.command(VelocityCommand{t, Vec3(1, 0, 0), 0}, t);
  fly(m, t, 0.095, {}, 0);
  EXPECT_DOUBLE_EQ(m.state().velocity_W.x(), 0.0);
  fly(m, t, 0.05, {}, 0);
  EXPECT_GT(m.state().velocity_W.x(), 0.0);
}

TEST(DroneModelTest, TakesOffToTheTargetHeightAndLands) {
  DroneModel m(noLatency(), Vec3(0, 0, 0.25), 0.0, FlightMode::kLanded);
  TimePoint t{};
  EXPECT_FALSE(m.command(VelocityCommand{t, Vec3(1, 0, 0), 0}, t)) << "landed drones ignore sticks";
  m.action(VehicleAction::kTakeOff, t, 1.2, 0.25);
  fly(m, t, 3.0, {}, 0);
  EXPECT_EQ(m.state().mode, FlightMode::kFlying);
  EXPECT_NEAR(m.state().position_W.z(), 1.2, 0.01);
  m.action(VehicleAction::kLand, t, 1.2, 0.25);
  fly(m, t, 4.0, {}, 0);
  EXPECT_EQ(m.state().mode, FlightMode::kLanded);
  EXPECT_NEAR(m.state().position_W.z(), 0.25, 1e-9);
}

TEST(DroneModelTest, CrashedDroneStaysStill) {
  DroneModel m(noLatency(), Vec3(0, 0, 1), 0.0, FlightMode::kFlying);
  TimePoint t{};
  fly(m, t, 1.0, VelocityCommand{t, Vec3(1, 0, 0), 0}, 20);
  m.crash();
  const Vec3 p = m.state().position_W;
  fly(m, t, 1.0, VelocityCommand{t, Vec3(1, 0, 0), 0}, 20);
  EXPECT_EQ(m.state().position_W, p);
  EXPECT_EQ(m.state().mode, FlightMode::kCrashed);
}

TEST(DroneModelTest, AcceleratingForwardPitchesTheNoseDown) {
  DroneModel m(noLatency(), Vec3(0, 0, 1), 0.0, FlightMode::kFlying);
  TimePoint t{};
  fly(m, t, 0.2, VelocityCommand{t, Vec3(2, 0, 0), 0}, 20);
  EXPECT_LT(m.state().pitch_rad, -0.01);
  EXPECT_NEAR(m.state().roll_rad, 0.0, 1e-9);
}

}  // namespace
}  // namespace parallax::sim
