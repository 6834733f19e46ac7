#include <gtest/gtest.h>

#include <cmath>

#include "core/common/errors.h"
#include "drivers/sim/sim_world.h"
#include "tests/support/test_scenes.h"

namespace parallax::sim {
namespace {

constexpr double kPhysicsDt = 0.005;

SimParams airborne() {
  SimParams p;
  p.start_airborne = true;
  p.sensors.stream_images = false;
  return p;
}

// Steps the world and sends `cmd` to every drone at 10 Hz.
void run(SimWorld& world, double seconds, const VelocityCommand& cmd) {
  const int steps = static_cast<int>(std::round(seconds / kPhysicsDt));
  for (int i = 0; i < steps; ++i) {
    if (i % 20 == 0) {
      for (int d = 0; d < world.droneCount(); ++d) world.command(d, cmd);
    }
    world.tick(world.now() + fromSeconds(kPhysicsDt));
  }
}

TEST(SimWorldTest, FlyingIntoAWallIsDetectedReportedAndStopsTheDrone) {
  SimWorld world(test::wallScene(3.0), airborne(), 1);
  SimLink link(world, 0);
  run(world, 8.0, VelocityCommand{{}, Vec3(1.0, 0, 0), 0});
  const DroneState& s = world.droneState(0);
  EXPECT_EQ(s.mode, FlightMode::kCrashed);
  EXPECT_NEAR(s.position_W.x(), 3.0 - world.params().drone.body_radius_m, 0.02);
  LinkInbox inbox;
  link.poll(inbox);
  int collisions = 0;
  for (const auto& e : inbox.events) collisions += e.kind == VehicleEvent::Kind::kCollision;
  EXPECT_EQ(collisions, 1);
  EXPECT_EQ(inbox.telemetry.back().mode, FlightMode::kCrashed);
}

TEST(SimWorldTest, DronesCollidingWithEachOtherAreBothStopped) {
  SimWorld world(test::boxScene(Vec3(8, 8, 0), Vec3(9, 9, 1)), airborne(), 2);  // starts 2 m apart in y
  for (int i = 0; i < 400; ++i) {
    if (i % 20 == 0) {
      world.command(0, VelocityCommand{{}, Vec3(0, 1.0, 0), 0});
      world.command(1, VelocityCommand{{}, Vec3(0, -1.0, 0), 0});
    }
    world.tick(world.now() + fromSeconds(kPhysicsDt));
  }
  EXPECT_EQ(world.droneState(0).mode, FlightMode::kCrashed);
  EXPECT_EQ(world.droneState(1).mode, FlightMode::kCrashed);
  EXPECT_NEAR((world.droneState(0).position_W - world.droneState(1).position_W).norm(),
              2 * world.params().drone.body_radius_m, 0.02);
}

TEST(SimWorldTest, TelemetryIsQuantisedToTheDjiResolutionAtTenHertz) {
  SimWorld world(test::boxScene(Vec3(8, 8, 0), Vec3(9, 9, 1)), airborne(), 1);
  SimLink link(world, 0);
  run(world, 5.0, VelocityCommand{{}, Vec3(0.37, -0.21, 0.05), 0.3});
  LinkInbox inbox;
  link.poll(inbox);
  EXPECT_NEAR(double(inbox.telemetry.size()), 5.0 * 10 + 1, 1.0);
  for (const Telemetry& t : inbox.telemetry) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(t.velocity_W_mps[i] * 10, std::round(t.velocity_W_mps[i] * 10), 1e-9);
    }
    const double yaw_decideg = t.yaw_rad * 1800 / std::numbers::pi;
    EXPECT_NEAR(yaw_decideg, std::round(yaw_decideg), 1e-6);
    EXPECT_NEAR(t.height_m * 10, std::round(t.height_m * 10), 1e-9);
  }
  // After the transient the reading is within one resolution step plus noise of the truth.
  EXPECT_NEAR(inbox.telemetry.back().velocity_W_mps.x(), 0.37, 0.1);
  EXPECT_NEAR(inbox.telemetry.back().velocity_W_mps.y(), -0.21, 0.1);
}

TEST(SimWorldTest, CameraFramesArriveAtTheCameraRateWithImagesWhenStreamed) {
  SimParams p = airborne();
  p.sensors.stream_images = true;
  p.camera.width_px = 64;
  p.camera.height_px = 48;
  SimWorld world(test::wallScene(4.0), p, 1);
  SimLink link(world, 0);
  run(world, 2.0, VelocityCommand{});
  LinkInbox inbox;
  link.poll(inbox);
  EXPECT_NEAR(double(inbox.frames.size()), 2.0 * 15 + 1, 1.0);
  for (std::size_t i = 0; i < inbox.frames.size(); ++i) {
    EXPECT_EQ(inbox.frames[i].sequence, i);
    ASSERT_TRUE(inbox.frames[i].rgb);
    // The live stream at sensors.stream_scale (0.5) of the camera; stills stay full size.
    EXPECT_EQ(inbox.frames[i].rgb->width(), 32);
    EXPECT_EQ(inbox.frames[i].rgb->height(), 24);
  }
  const auto still = world.frameImage(0, inbox.frames.back().sequence);
  ASSERT_TRUE(still);
  EXPECT_EQ(still->width(), 64);
  EXPECT_EQ(still->height(), 48);
}

TEST(SimWorldTest, TwoRunsWithTheSameSeedAreIdentical) {
  auto record = [](std::uint64_t seed) {
    SimParams p = airborne();
    p.seed = seed;
    p.sensors.stream_images = true;
    p.camera.width_px = 80;
    p.camera.height_px = 60;
    SimWorld world(test::wallScene(6.0), p, 1);
    SimLink link(world, 0);
    LinkInbox all;
    for (int k = 0; k < 20; ++k) {
      run(world, 0.1, VelocityCommand{{}, Vec3(0.5, 0.1, 0), 0.2});
      link.poll(all);
    }
    return all;
  };
  const LinkInbox a = record(7), b = record(7), c = record(8);
  ASSERT_EQ(a.telemetry.size(), b.telemetry.size());
  for (std::size_t i = 0; i < a.telemetry.size(); ++i) {
    EXPECT_EQ(a.telemetry[i].velocity_W_mps, b.telemetry[i].velocity_W_mps);
    EXPECT_EQ(a.telemetry[i].yaw_rad, b.telemetry[i].yaw_rad);
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) EXPECT_EQ(*a.frames[i].rgb, *b.frames[i].rgb);
  bool any_difference = false;
  for (std::size_t i = 0; i < std::min(a.telemetry.size(), c.telemetry.size()); ++i) {
    any_difference |= a.telemetry[i].velocity_W_mps != c.telemetry[i].velocity_W_mps;
  }
  EXPECT_TRUE(any_difference) << "a different seed must give different noise";
}

TEST(SimWorldTest, LandedDroneTakesOffThroughTheLink) {
  SimParams p = airborne();
  p.start_airborne = false;
  SimWorld world(test::wallScene(5.0), p, 1);
  SimLink link(world, 0);
  EXPECT_EQ(world.droneState(0).mode, FlightMode::kLanded);
  EXPECT_NEAR(world.droneState(0).position_W.z(), p.drone.body_radius_m + 0.05, 1e-6);
  link.send(VehicleAction::kTakeOff);
  run(world, 3.0, VelocityCommand{});
  EXPECT_EQ(world.droneState(0).mode, FlightMode::kFlying);
  EXPECT_NEAR(world.droneState(0).position_W.z(), 1.0, 0.01);
}

TEST(SimWorldTest, TooManyDronesOrAStartInsideAnObstacleIsAnError) {
  EXPECT_THROW(SimWorld(test::wallScene(5.0), airborne(), 4), ConfigError);
  Scene blocked = test::boxScene(Vec3(-1, -1, 0), Vec3(1, 1, 2));  // covers the first start
  EXPECT_THROW(SimWorld(blocked, airborne(), 1), ConfigError);
  // The same with the drone starting landed, and a box standing on the ground (coplanar faces).
  SimParams landed = airborne();
  landed.start_airborne = false;
  EXPECT_THROW(SimWorld(blocked, landed, 1), ConfigError);
  Scene industrial = loadScene(resolveScenePath("industrial", PARALLAX_TEST_RESOURCE_DIR));
  industrial.starts[0].position = Vec3(6.0, 12.5, 0.9);  // inside the shipping container
  EXPECT_THROW(SimWorld(industrial, landed, 1), ConfigError);
}

TEST(SimWorldTest, GroundTruthIsSampledAtItsRate) {
  SimWorld world(test::wallScene(5.0), airborne(), 1);
  run(world, 2.0, VelocityCommand{{}, Vec3(0.5, 0, 0), 0});
  const auto& gt = world.groundTruth(0);
  EXPECT_NEAR(double(gt.size()), 2.0 * 50 + 1, 1.0);
  EXPECT_NEAR(gt.back().T_W_B.translation().x(), world.droneState(0).position_W.x(), 0.02);
}

}  // namespace
}  // namespace parallax::sim
