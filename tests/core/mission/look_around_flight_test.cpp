// A look-around scan flown (core/mission/look_around_flight.h) in the room seen from its middle:
// a drone that goes exactly where it is told, a camera that answers every capture.
#include <gtest/gtest.h>

#include <memory>
#include <utility>
#include <vector>

#include "core/mission/look_around_flight.h"
#include "tests/support/room_planner_suite.h"
#include "tests/support/null_link.h"

namespace parallax::mission {
namespace {

TimePoint at(double s) { return TimePoint{} + fromSeconds(s); }

class LookAroundFlightTest : public test::RoomPlannerSuite {
 protected:

  // Where the drone is: on its trajectory, or at its hold at the hold's yaw.
  perception::OdometryEstimate where(double t) {
    if (flight_.onTrajectory()) {
      const trajectory::TrajectoryState s = flight_.trajectory().at(at(t));
      est_.position_W = s.position;
      est_.yaw_rad = s.yaw_rad;
    } else if (flight_.holdYaw()) {
      est_.yaw_rad = *flight_.holdYaw();
    }
    est_.stamp = at(t);
    return est_;
  }
  // Steps the scan at 10 Hz until it ends (or 300 s pass).
  bool fly(double from_s) {
    for (double t = from_s; t < from_s + 300.0; t += 0.1) {
      const perception::OdometryEstimate est = where(t);
      if (capture_.wants(at(t))) {
        perception::PairView v;
        v.frame.stamp = at(t);
        v.frame.sequence = ++frames_;
        v.T_W_C_estimate = cameraPoseFromBody(est.position_W, est.yaw_rad, test::kRoomPitch);
        capture_.offer(v);
      }
      if (scans_.step(at(t), est, false, flight_, capture_, *planner_, {}).done) return true;
    }
    return false;
  }

  test::NullLink link_;
  Flight flight_{link_, trajectory::ControllerParams{}};
  ViewCapture capture_;
  perception::OdometryEstimate est_{at(0.0), test::kRoomMiddle, Vec3::Zero(), 0.0, perception::OdometryQuality::kGood};
  std::uint64_t frames_ = 0;
  std::vector<std::pair<perception::PairView, perception::PairView>> pairs_;
  std::vector<std::string> notes_;
  LookAroundParams params_;
  LookAroundFlight scans_{params_, ArrivalTolerance{}, [this](TimePoint, const std::string& text) { notes_.push_back(text); },
                          [this](TimePoint, const perception::PairView& a, const perception::PairView& b) { pairs_.emplace_back(a, b); }};
};

TEST_F(LookAroundFlightTest, EveryHeadingGetsAVerticalPairAndTheScanEndsWhereItBegan) {
  ASSERT_TRUE(scans_.start(at(0.0), est_, false, 0.0, "in a test", flight_));
  EXPECT_TRUE(scans_.active());
  EXPECT_TRUE(flight_.holding());
  ASSERT_TRUE(fly(0.0)) << (notes_.empty() ? "" : notes_.back());
  EXPECT_FALSE(scans_.active());
  EXPECT_EQ(scans_.scans(), 1);
  EXPECT_EQ(scans_.pairs(), static_cast<int>(pairs_.size()));
  EXPECT_GE(pairs_.size(), static_cast<std::size_t>(params_.headings - 1)) << "at most one heading refused in the open room";
  for (const auto& [first, second] : pairs_) {
    const Vec3 baseline = second.T_W_C_estimate.translation() - first.T_W_C_estimate.translation();
    EXPECT_NEAR(std::abs(baseline.z()), params_.vertical_baseline_m, 0.05);
    EXPECT_LT(baseline.head<2>().norm(), 0.05) << "a vertical baseline";
    EXPECT_TRUE(first.T_W_C_estimate.rotation().isApprox(second.T_W_C_estimate.rotation(), 0.05)) << "the yaw held";
  }
  EXPECT_NEAR(where(400.0).position_W.z(), test::kRoomMiddle.z(), 0.05) << "back at the scan's height";
}

TEST_F(LookAroundFlightTest, NoSecondScanAtAPlaceScanned) {
  ASSERT_TRUE(scans_.start(at(0.0), est_, false, 0.0, "first", flight_));
  scans_.cancel();
  EXPECT_FALSE(scans_.active());
  perception::OdometryEstimate near = est_;
  near.position_W += Vec3(0.5 * params_.place_radius_m, 0.0, 0.0);
  EXPECT_FALSE(scans_.start(at(1.0), near, false, 0.0, "again", flight_));
  near.position_W += Vec3(params_.place_radius_m, 0.0, 0.0);
  EXPECT_TRUE(scans_.start(at(2.0), near, false, 0.0, "elsewhere", flight_));
  EXPECT_EQ(scans_.scans(), 2);
}

TEST_F(LookAroundFlightTest, AStoppedHopGivesItsHeadingUp) {
  ASSERT_TRUE(scans_.start(at(0.0), est_, false, 0.0, "in a test", flight_));
  // Step until the first hop is flying, then report a safety stop.
  double t = 0.0;
  for (; t < 30.0 && !flight_.onTrajectory(); t += 0.1) {
    const perception::OdometryEstimate est = where(t);
    if (capture_.wants(at(t))) capture_.offer(perception::PairView{CameraFrame{at(t), ++frames_, nullptr}, Pose::Identity()});
    scans_.step(at(t), est, false, flight_, capture_, *planner_, {});
  }
  ASSERT_TRUE(flight_.onTrajectory());
  const LookAroundFlight::Step stopped = scans_.step(at(t), where(t), true, flight_, capture_, *planner_, {});
  EXPECT_TRUE(stopped.stop_handled);
  EXPECT_FALSE(stopped.done);
  EXPECT_TRUE(flight_.holding()) << "it hovers where the monitor stopped it";
  ASSERT_TRUE(fly(t + 0.1));
  EXPECT_EQ(pairs_.size(), static_cast<std::size_t>(params_.headings - 1)) << "the stopped heading brought no pair";
}

}  // namespace
}  // namespace parallax::mission
