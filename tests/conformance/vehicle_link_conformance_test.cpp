// The VehicleLink contract (core/common/vehicle_link.h), held by every implementation (today
// the simulator's SimLink; the DJI relay's link joins this list):
//   - its drone's id stays what it was built with;
//   - once connected, readings arrive at about 10 Hz and frames in order, each stamped no
//     earlier than the one before, and nothing arrives twice;
//   - every command sent is counted; those the drone did not take are counted as dropped too;
//   - a take-off makes the drone fly, a landing brings it down;
//   - a still asked for a recent frame comes once, with that frame's number, at the camera's
//     full resolution; one for a frame never streamed comes without an image, or not at all.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/sim_world.h"
#include "tests/support/test_scenes.h"

namespace parallax {
namespace {

struct SimSubject {
  sim::SimWorld world{test::roomScene(), params(), 2};
  sim::SimLink link{world, 1};
  static sim::SimParams params() {
    sim::SimParams p;
    p.sensors.stream_images = false;
    return p;
  }
  VehicleLink& get() { return link; }
  geometry::CameraIntrinsics camera() const { return world.cameraIntrinsics(); }
  // Runs the drone's side for `seconds`.
  void advance(double seconds) {
    const int steps = static_cast<int>(std::round(seconds / 0.005));
    for (int i = 0; i < steps; ++i) world.tick(world.now() + fromSeconds(0.005));
  }
};

template <class Subject>
class VehicleLinkConformance : public ::testing::Test {
 protected:
  LinkInbox pollFor(double seconds) {
    LinkInbox all;
    for (int k = 0; k < static_cast<int>(std::round(seconds / 0.1)); ++k) {
      subject_.advance(0.1);
      LinkInbox inbox;
      subject_.get().poll(inbox);
      all.telemetry.insert(all.telemetry.end(), inbox.telemetry.begin(), inbox.telemetry.end());
      all.frames.insert(all.frames.end(), inbox.frames.begin(), inbox.frames.end());
      all.events.insert(all.events.end(), inbox.events.begin(), inbox.events.end());
    }
    return all;
  }
  Subject subject_;
};

using Implementations = ::testing::Types<SimSubject>;
TYPED_TEST_SUITE(VehicleLinkConformance, Implementations);

TYPED_TEST(VehicleLinkConformance, ReadingsAndFramesArriveInOrderAndOnce) {
  EXPECT_EQ(this->subject_.get().uavId(), 1);
  const LinkInbox in = this->pollFor(2.0);
  EXPECT_EQ(this->subject_.get().linkState().status, LinkStatus::kConnected);
  EXPECT_GE(in.telemetry.size(), 15u);
  EXPECT_LE(in.telemetry.size(), 25u);
  for (std::size_t i = 1; i < in.telemetry.size(); ++i) EXPECT_GT(in.telemetry[i].stamp, in.telemetry[i - 1].stamp);
  ASSERT_FALSE(in.frames.empty());
  for (std::size_t i = 1; i < in.frames.size(); ++i) {
    EXPECT_GT(in.frames[i].sequence, in.frames[i - 1].sequence);
    EXPECT_GE(in.frames[i].stamp, in.frames[i - 1].stamp);
  }
  LinkInbox again;
  this->subject_.get().poll(again);
  EXPECT_TRUE(again.telemetry.empty() && again.frames.empty()) << "nothing arrives twice";
  EXPECT_EQ(this->subject_.get().uavId(), 1);
}

TYPED_TEST(VehicleLinkConformance, EveryCommandIsCounted) {
  this->pollFor(0.5);
  const LinkState before = this->subject_.get().linkState();
  for (int k = 0; k < 20; ++k) {
    this->subject_.get().send(VelocityCommand{this->subject_.world.now(), Vec3::Zero(), 0.0});
    this->subject_.advance(0.05);
  }
  const LinkState after = this->subject_.get().linkState();
  EXPECT_EQ(after.commands_sent - before.commands_sent, 20u);
  EXPECT_LE(after.commands_dropped - before.commands_dropped, after.commands_sent - before.commands_sent)
      << "the dropped are among the sent";
}

TYPED_TEST(VehicleLinkConformance, ATakeOffMakesTheDroneFlyAndALandingBringsItDown) {
  this->pollFor(0.5);
  this->subject_.get().send(VehicleAction::kTakeOff);
  LinkInbox in = this->pollFor(8.0);
  ASSERT_FALSE(in.telemetry.empty());
  EXPECT_EQ(in.telemetry.back().mode, FlightMode::kFlying);
  EXPECT_GT(in.telemetry.back().height_m, 0.3);
  this->subject_.get().send(VehicleAction::kLand);
  in = this->pollFor(15.0);
  ASSERT_FALSE(in.telemetry.empty());
  EXPECT_EQ(in.telemetry.back().mode, FlightMode::kLanded);
  EXPECT_LT(in.telemetry.back().height_m, 0.1);
}

TYPED_TEST(VehicleLinkConformance, AStillComesOnceWithItsFrameAtFullResolution) {
  const LinkInbox in = this->pollFor(1.0);
  ASSERT_FALSE(in.frames.empty());
  const std::uint64_t frame = in.frames.back().sequence;
  VehicleLink& link = this->subject_.get();
  link.requestStill(frame);
  link.requestStill(frame + 1000000);  // never streamed
  std::vector<CameraFrame> stills;
  for (int k = 0; k < 20 && stills.size() < 2; ++k) {
    this->pollFor(0.1);
    link.takeStills(stills);
  }
  ASSERT_GE(stills.size(), 1u);
  EXPECT_EQ(stills[0].sequence, frame);
  ASSERT_NE(stills[0].rgb, nullptr);
  EXPECT_EQ(stills[0].rgb->width(), this->subject_.camera().width);
  EXPECT_EQ(stills[0].rgb->height(), this->subject_.camera().height);
  for (std::size_t i = 1; i < stills.size(); ++i) {
    EXPECT_EQ(stills[i].sequence, frame + 1000000);
    EXPECT_EQ(stills[i].rgb, nullptr) << "a frame it does not have";
  }
  std::vector<CameraFrame> again;
  this->pollFor(0.5);
  link.takeStills(again);
  EXPECT_TRUE(again.empty()) << "answered once";
}

}  // namespace
}  // namespace parallax
