#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/trajectory/controller.h"

namespace parallax::trajectory {
namespace {

TEST(ControllerTest, OutputIsRoundedToTheReadingResolution) {
  TrajectoryController c(ControllerParams{});
  const TrackingReference ref{Vec3(0.337, -0.12, 1.0), Vec3(0.43, 0.21, -0.07), 0.3, 0.117};
  const VelocityCommand cmd = c.update(TimePoint{}, ref, Vec3(0.3, -0.1, 1.0), 0.25, Vec3::Zero(), 0.1);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(cmd.velocity_W_mps[i] * 10, std::round(cmd.velocity_W_mps[i] * 10), 1e-9);
  const double decideg = cmd.yaw_rate_radps * 1800 / std::numbers::pi;
  EXPECT_NEAR(decideg, std::round(decideg), 1e-6);
}

TEST(ControllerTest, PositionErrorPullsTowardsTheReference) {
  ControllerParams p;
  p.velocity_integral_gain = 0.0;
  TrajectoryController c(p);
  const VelocityCommand cmd = c.update(TimePoint{}, TrackingReference{Vec3(1, 0, 1), Vec3::Zero(), 0, 0}, Vec3(0.5, 0.2, 1),
                                       0.0, Vec3::Zero(), 0.1);
  EXPECT_NEAR(cmd.velocity_W_mps.x(), 0.5, 1e-9);
  EXPECT_NEAR(cmd.velocity_W_mps.y(), -0.2, 1e-9);
}

TEST(ControllerTest, FeedbackKeepsTheMotionInViewUnlessTheReferenceLeavesIt) {
  ControllerParams p;
  p.velocity_integral_gain = 0.0;
  const double yaw = 0.3;
  const Vec3 forward(std::cos(yaw), std::sin(yaw), 0.0), left(-std::sin(yaw), std::cos(yaw), 0.0);
  // `at`: where the drone is relative to the reference.
  auto command = [&](const ControllerParams& params, const Vec3& v_ref, const Vec3& at) {
    TrajectoryController c(params);
    return c.update(TimePoint{}, TrackingReference{Vec3(0, 0, 1), v_ref, yaw, 0}, Vec3(0, 0, 1) + at, yaw, Vec3::Zero(), 0.1)
        .velocity_W_mps;
  };
  // Hovering 0.5 m to the right of the reference: the correction is sideways, so it is slow.
  const Vec3 hover = command(p, Vec3::Zero(), -0.5 * left);
  EXPECT_LE(hover.head<2>().norm(), 0.12 + 0.071) << "the free speed, plus rounding to 0.1 m/s per axis";
  EXPECT_GT(hover.dot(left), 0.05) << "still pulled back";
  ControllerParams off = p;
  off.keep_motion_in_view = false;
  EXPECT_NEAR(command(off, Vec3::Zero(), -0.5 * left).dot(left), 0.5, 0.08);
  // Flying forward at 0.5 m/s with the same error: the sideways part is cut to the 30 deg cone.
  const Vec3 flying = command(p, 0.5 * forward, -0.5 * left);
  EXPECT_NEAR(flying.dot(forward), 0.5, 0.08);
  EXPECT_LE(std::abs(flying.dot(left)), std::tan(0.52) * 0.5 + 0.08);
  // Ahead of the reference: the correction is backwards, never faster than the free speed.
  EXPECT_LE(command(p, Vec3::Zero(), 0.6 * forward).head<2>().norm(), 0.12 + 0.071);
  // A relaxed plan flown sideways on purpose is followed as planned.
  EXPECT_NEAR(command(p, 0.4 * left, -0.2 * left).dot(left), 0.6, 0.08);
}

TEST(ControllerTest, FeedbackCompensatesADroneThatExecutesLessThanCommanded) {
  // The drone flies only 80 % of each command (a first-order lag at steady state).
  ControllerParams p;
  p.position_gain = 0.0;  // isolate the velocity feedback
  TrajectoryController c(p);
  const TrackingReference ref{Vec3::Zero(), Vec3(0.8, 0, 0), 0, 0};
  Vec3 executed = Vec3::Zero();
  for (int k = 0; k < 200; ++k) {
    const VelocityCommand cmd = c.update(TimePoint{} + fromSeconds(0.1 * k), ref, Vec3::Zero(), 0.0, executed, 0.1);
    executed = 0.8 * cmd.velocity_W_mps;
  }
  EXPECT_NEAR(executed.x(), 0.8, 0.081) << "within one command resolution step after feedback";
  EXPECT_GT(c.integral().x(), 0.1);
  // Without feedback the drone stays 20 % slow.
  ControllerParams open = p;
  open.velocity_integral_gain = 0.0;
  TrajectoryController o(open);
  const VelocityCommand cmd = o.update(TimePoint{}, ref, Vec3::Zero(), 0.0, Vec3(0.64, 0, 0), 0.1);
  EXPECT_NEAR(0.8 * cmd.velocity_W_mps.x(), 0.64, 1e-9);
}

TEST(ControllerTest, CommandsRespectTheLimits) {
  TrajectoryController c(ControllerParams{});
  const VelocityCommand cmd = c.update(TimePoint{}, TrackingReference{Vec3(10, 10, 5), Vec3(3, 3, 3), 3.0, 5.0}, Vec3::Zero(),
                                       0.0, Vec3::Zero(), 0.1);
  EXPECT_LE(cmd.velocity_W_mps.head<2>().norm(), 1.0 + 0.071);  // rounding of each axis
  EXPECT_LE(std::abs(cmd.velocity_W_mps.z()), 0.5 + 1e-9);
  EXPECT_LE(std::abs(cmd.yaw_rate_radps), 0.9 + 0.001);
}

TEST(ControllerTest, RateOutsideTheDjiRangeIsRejected) {
  ControllerParams p;
  p.rate_hz = 30;
  EXPECT_THROW(validateParams(p), ConfigError);
}

}  // namespace
}  // namespace parallax::trajectory
