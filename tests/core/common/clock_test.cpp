#include <gtest/gtest.h>

#include <thread>

#include "core/common/clock.h"
#include "core/common/latest_value.h"
#include "core/common/pose.h"
#include "core/common/random.h"

namespace parallax {
namespace {

TEST(SimClockTest, MovesOnlyWhenAdvanced) {
  SimClock clock;
  EXPECT_EQ(clock.now(), TimePoint{});
  clock.advance(fromSeconds(0.25));
  EXPECT_DOUBLE_EQ(toSeconds(clock.now()), 0.25);
  clock.advanceTo(timeFromSeconds(1.0));
  EXPECT_DOUBLE_EQ(toSeconds(clock.now()), 1.0);
}

TEST(SimClockTest, WaitUntilReturnsOnceTimeIsReached) {
  SimClock clock;
  std::atomic<bool> woke{false};
  std::jthread waiter([&](std::stop_token stop) { woke = clock.waitUntil(timeFromSeconds(1.0), stop); });
  clock.advance(fromSeconds(1.0));
  waiter.join();
  EXPECT_TRUE(woke);
}

TEST(SimClockTest, WaitUntilReturnsFalseWhenStopped) {
  SimClock clock;
  std::atomic<bool> result{true};
  std::jthread waiter([&](std::stop_token stop) { result = clock.waitUntil(timeFromSeconds(5.0), stop); });
  waiter.request_stop();
  waiter.join();
  EXPECT_FALSE(result);
}

TEST(WallClockTest, ChangingSpeedKeepsTimeContinuous) {
  WallClock clock(5.0);
  const TimePoint before = clock.now();
  clock.setSpeed(1.0);
  EXPECT_GE(clock.now(), before);
  EXPECT_DOUBLE_EQ(clock.speed(), 1.0);
}

TEST(LatestValueTest, KeepsOnlyTheNewestValue) {
  LatestValue<int> box;
  EXPECT_EQ(box.get(), nullptr);
  box.publish(1);
  box.publish(2);
  EXPECT_EQ(*box.get(), 2);
  EXPECT_EQ(box.version(), 2u);
}

TEST(PoseTest, WrapAngleStaysInHalfOpenInterval) {
  EXPECT_NEAR(wrapAngle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrapAngle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(angleDiff(0.1, 2 * std::numbers::pi - 0.1), 0.2, 1e-12);
}

TEST(PoseTest, CameraLooksAlongBodyXAndTiltsDownWithGimbalPitch) {
  const Pose level = cameraPoseFromBody(Vec3::Zero(), std::numbers::pi / 2, 0.0);
  EXPECT_TRUE((level.linear() * Vec3::UnitZ()).isApprox(Vec3::UnitY(), 1e-12));
  EXPECT_TRUE((level.linear() * Vec3::UnitY()).isApprox(-Vec3::UnitZ(), 1e-12));  // image down = world down
  const Pose tilted = cameraPoseFromBody(Vec3::Zero(), 0.0, std::numbers::pi / 4);
  const Vec3 view = tilted.linear() * Vec3::UnitZ();
  EXPECT_NEAR(view.z(), -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(view.x(), std::sqrt(0.5), 1e-12);
}

TEST(RandomTest, DerivedStreamsAreReproducibleAndDistinct) {
  EXPECT_EQ(deriveSeed(1, "camera", 3), deriveSeed(1, "camera", 3));
  EXPECT_NE(deriveSeed(1, "camera", 3), deriveSeed(1, "camera", 4));
  EXPECT_NE(deriveSeed(1, "camera", 3), deriveSeed(2, "camera", 3));
  double sum = 0, sq = 0;
  for (int i = 0; i < 20000; ++i) {
    const double g = hashToGaussian(mix64(i));
    sum += g;
    sq += g * g;
  }
  EXPECT_NEAR(sum / 20000, 0.0, 0.03);
  EXPECT_NEAR(sq / 20000, 1.0, 0.05);
}

}  // namespace
}  // namespace parallax
