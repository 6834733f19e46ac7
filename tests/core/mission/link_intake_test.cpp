// What comes in from a drone's link (core/mission/link_intake.h): readings and frames into the
// odometry, a failed step dropped and counted, collisions counted, a crash reported.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/mission/link_intake.h"
#include "tests/support/agent_parts.h"

namespace parallax::mission {
namespace {

using test::at;

class LinkIntakeTest : public test::AgentPartsTest {
 protected:
  std::vector<std::uint64_t> poll(double t, bool* crashed = nullptr) {
    std::vector<std::uint64_t> seen;
    const bool c = intake_.poll(at(t), [&](const CameraFrame& f) { seen.push_back(f.sequence); });
    if (crashed) *crashed = c;
    return seen;
  }
  LinkIntake intake_{link_, odometry_, ws_};
};

TEST_F(LinkIntakeTest, ReadingsAndFramesGoToTheOdometryInTheOrderTheyCame) {
  Telemetry first, second;
  first.stamp = at(0.1);
  second.stamp = at(0.2);
  second.height_m = 1.5;
  link_.next.telemetry = {first, second};
  link_.next.frames = {{at(0.15), 1, nullptr}, {at(0.25), 2, nullptr}};
  EXPECT_EQ(poll(0.3), (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(odometry_.readings.size(), 2u);
  EXPECT_EQ(odometry_.frames, (std::vector<std::uint64_t>{1, 2}));
  ASSERT_TRUE(intake_.telemetry());
  EXPECT_DOUBLE_EQ(intake_.telemetry()->height_m, 1.5) << "the latest reading";
  EXPECT_TRUE(poll(0.4).empty()) << "nothing new";
}

TEST_F(LinkIntakeTest, AFrameTheOdometryFailsOnIsDroppedAndCountedNotTheMission) {
  odometry_.fail_on_frame = 2;
  link_.next.frames = {{at(0.1), 1, nullptr}, {at(0.2), 2, nullptr}, {at(0.3), 3, nullptr}};
  EXPECT_EQ(poll(0.3), (std::vector<std::uint64_t>{1, 3}));
  EXPECT_EQ(ws_.record.odometry_errors, 1);
  ASSERT_FALSE(ws_.record.log.empty());
  EXPECT_NE(ws_.record.log.back().find("odometry failed on frame 2: no features"), std::string::npos) << ws_.record.log.back();
}

TEST_F(LinkIntakeTest, CollisionsAreCountedAndACrashIsReported) {
  link_.next.events = {{at(0.1), VehicleEvent::Kind::kCollision, "rotor guard touched a wall"},
                       {at(0.1), VehicleEvent::Kind::kLowBattery, "30 %"}};
  Telemetry flying;
  flying.mode = FlightMode::kFlying;
  link_.next.telemetry = {flying};
  bool crashed = true;
  poll(0.2, &crashed);
  EXPECT_FALSE(crashed);
  EXPECT_EQ(ws_.record.collisions, 1);
  Telemetry down;
  down.mode = FlightMode::kCrashed;
  link_.next.telemetry = {down};
  poll(0.3, &crashed);
  EXPECT_TRUE(crashed);
}

}  // namespace
}  // namespace parallax::mission
