// The stops and steps of a drone flown too far without good tracking
// (core/mission/tracking_recovery.h), in the room seen from its middle.
#include <gtest/gtest.h>

#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/exploration/exploration_map.h"
#include "core/mission/tracking_recovery.h"
#include "tests/support/test_maps.h"
#include "tests/support/room_planner_suite.h"
#include "tests/support/null_link.h"

namespace parallax::mission {
namespace {

const Vec3 kBody = test::kRoomMiddle;
TimePoint at(double s) { return TimePoint{} + fromSeconds(s); }

perception::OdometryEstimate estimate(double t, perception::OdometryQuality quality, const Vec3& p = kBody) {
  perception::OdometryEstimate e;
  e.stamp = at(t);
  e.position_W = p;
  e.quality = quality;
  return e;
}

class TrackingRecoveryTest : public test::RoomPlannerSuite {
 protected:

  TrackingRecovery::Outcome step(double t, double blind_m, perception::OdometryQuality q = perception::OdometryQuality::kLost) {
    return recovery_.step(at(t), estimate(t, q), blind_m, flight_, *planner_, {}, room_->map(), 0.0);
  }

  TrackingRecoveryParams params_{.max_blind_m = 3.0, .turn_after_s = 2.0, .max_wait_s = 12.0};
  std::vector<std::string> notes_;
  TrackingRecovery recovery_{params_, [this](TimePoint, const std::string& text) { notes_.push_back(text); }};
  test::NullLink link_;
  Flight flight_{link_, trajectory::ControllerParams{}};
};

using Outcome = TrackingRecovery::Outcome;

TEST_F(TrackingRecoveryTest, StopsAfterMaxBlindAndGoesOnWhenTrackingIsBack) {
  EXPECT_EQ(step(0.0, 2.9), Outcome::kFlying);
  EXPECT_EQ(step(0.1, 3.0), Outcome::kStopped);
  EXPECT_TRUE(flight_.holding());
  EXPECT_EQ(recovery_.stops(), 1);
  EXPECT_EQ(step(1.0, 3.0), Outcome::kWaiting);
  EXPECT_EQ(step(1.6, 3.0, perception::OdometryQuality::kGood), Outcome::kResumed);
  EXPECT_NEAR(recovery_.hoverS(), 1.5, 1e-9);
  EXPECT_EQ(step(1.7, 3.1), Outcome::kStopped) << "still blind past max_blind_m: a new stop";
  EXPECT_EQ(recovery_.stops(), 2);
}

TEST_F(TrackingRecoveryTest, TurnsToTheSurfacesThenHopsThenFliesBackToWhereTrackingWasGood) {
  const Vec3 good(2.0, 2.0, 1.2);
  recovery_.observe(estimate(0.0, perception::OdometryQuality::kGood, good));
  recovery_.observe(estimate(0.05, perception::OdometryQuality::kLost, Vec3(2.4, 2.0, 1.2)));  // not kept: tracking was lost
  ASSERT_EQ(step(0.1, 3.5), Outcome::kStopped);
  const double yaw_before = *flight_.holdYaw();
  EXPECT_EQ(step(2.2, 3.5), Outcome::kWaiting);
  ASSERT_TRUE(flight_.holdYaw());
  EXPECT_DOUBLE_EQ(*flight_.holdYaw(), bearingOfMostSurfaces(room_->map(), kBody, 4.0));
  EXPECT_NE(*flight_.holdYaw(), yaw_before);
  EXPECT_EQ(step(4.2, 3.5), Outcome::kWaiting);
  ASSERT_TRUE(flight_.following()) << "a vertical hop: " << (notes_.empty() ? "" : notes_.back());
  EXPECT_NEAR(std::abs(flight_.trajectory().at(flight_.trajectory().duration()).position.z() - kBody.z()), 0.45, 0.05);
  const double hop_end = toSeconds(flight_.trajectory().end() - at(0.0));
  const double back_at = std::max(6.2, hop_end + 0.01);
  EXPECT_EQ(step(back_at, 3.5), Outcome::kWaiting);
  ASSERT_TRUE(flight_.following()) << (notes_.empty() ? "" : notes_.back());
  EXPECT_TRUE(flight_.trajectory().at(flight_.trajectory().duration()).position.isApprox(good, 0.05));
  EXPECT_EQ(notes_.size(), 4u);
}

TEST_F(TrackingRecoveryTest, GoesOnBlindAfterTheLongestWaitAndStopsAgainOneMaxBlindLater) {
  ASSERT_EQ(step(0.0, 3.0), Outcome::kStopped);
  Outcome last = Outcome::kWaiting;
  double t = 0.0;
  for (; t < 40.0 && last == Outcome::kWaiting; t += 0.5) last = step(t + 0.5, 3.0);
  EXPECT_EQ(last, Outcome::kResumed);
  EXPECT_GE(t, params_.max_wait_s);
  EXPECT_EQ(step(t + 1.0, 5.9), Outcome::kFlying) << "the next stop comes after another max_blind_m";
  EXPECT_EQ(step(t + 1.5, 6.0), Outcome::kStopped);
}

TEST(BearingOfMostSurfacesTest, FacesTheWall) {
  test::KnownRoom room(true);  // a wall at x = 5.05
  // The wall spans y in [0, 4.5]: from either side the drone turns to face it.
  EXPECT_LT(std::abs(angleDiff(bearingOfMostSurfaces(room.map, Vec3(4.0, 2.25, 1.5), 4.0), 0.0)), std::numbers::pi / 4.0);
  EXPECT_LT(std::abs(angleDiff(bearingOfMostSurfaces(room.map, Vec3(6.0, 2.25, 1.5), 4.0), std::numbers::pi)), std::numbers::pi / 4.0);
}

}  // namespace
}  // namespace parallax::mission
