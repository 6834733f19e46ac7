// What a drone flies now (core/mission/flight.h): a trajectory or a hold, the commands the
// control loop sends for each, arrival, and where a plan made in flight starts.
#include <gtest/gtest.h>

#include <vector>

#include "core/mission/flight.h"
#include "tests/support/test_maps.h"

namespace parallax::mission {
namespace {

TimePoint at(double s) { return TimePoint{} + fromSeconds(s); }

// The commands a drone got.
class RecordingLink final : public VehicleLink {
 public:
  UavId uavId() const override { return 0; }
  LinkState linkState() const override { return {LinkStatus::kConnected, {}, 0, 0}; }
  void poll(LinkInbox&) override {}
  void send(const VelocityCommand& command) override { commands.push_back(command); }
  void send(VehicleAction) override {}
  void requestStill(std::uint64_t) override {}
  void takeStills(std::vector<CameraFrame>&) override {}
  std::vector<VelocityCommand> commands;
};

perception::OdometryEstimate estimate(double t, const Vec3& p, double yaw = 0.0) {
  perception::OdometryEstimate e;
  e.stamp = at(t);
  e.position_W = p;
  e.yaw_rad = yaw;
  return e;
}

class FlightTest : public ::testing::Test {
 protected:
  // A straight 2 m flight along +x, from rest to rest.
  trajectory::Trajectory straight() const {
    const trajectory::TrajectoryOptimizer opt(room_.map, *room_.esdf, trajectory::TrajectoryOptimizerParams{});
    return trajectory::Trajectory(at(0.0), opt.initialise({Vec3(1, 1, 1), Vec3::Zero(), 0.0, 0.0}, {{Vec3(1, 1, 1), 0.0}, {Vec3(3, 1, 1), 0.0}}));
  }

  test::KnownRoom room_{false};
  RecordingLink link_;
  Flight flight_{link_, trajectory::ControllerParams{}};
  std::vector<eval::CommandSample> commanded_;
  int new_paths_ = 0;
};

TEST_F(FlightTest, FollowsATrajectoryAndHoldsWhereItHovers) {
  flight_.setNewPathCallback([this] { ++new_paths_; });
  const trajectory::Trajectory t = straight();
  flight_.follow(t);
  EXPECT_TRUE(flight_.onTrajectory());
  EXPECT_EQ(flight_.since(), t.start());
  EXPECT_EQ(new_paths_, 1);
  flight_.control(at(1.0), estimate(1.0, t.at(at(1.0)).position), false, Vec3::Zero(), commanded_);
  ASSERT_EQ(commanded_.size(), 1u);
  EXPECT_TRUE(commanded_.back().position.isApprox(t.at(at(1.0)).position)) << "the reference is the trajectory's";
  EXPECT_GT(link_.commands.back().velocity_W_mps.x(), 0.0);
  flight_.hover(estimate(1.5, Vec3(2, 1, 1)));
  EXPECT_FALSE(flight_.onTrajectory());
  EXPECT_EQ(flight_.since(), at(1.5));
  EXPECT_EQ(new_paths_, 2);
  flight_.control(at(2.0), estimate(2.0, Vec3(2, 1, 1)), false, Vec3::Zero(), commanded_);
  EXPECT_TRUE(commanded_.back().position.isApprox(Vec3(2, 1, 1))) << "the reference is the hold";
}

TEST_F(FlightTest, ControlsAtItsRate) {
  const double period = 1.0 / trajectory::ControllerParams{}.rate_hz;
  flight_.hover(estimate(0.0, Vec3(2, 1, 1)));
  flight_.control(at(0.0), estimate(0.0, Vec3(2, 1, 1)), false, Vec3::Zero(), commanded_);
  flight_.control(at(0.4 * period), estimate(0.0, Vec3(2, 1, 1)), false, Vec3::Zero(), commanded_);
  EXPECT_EQ(link_.commands.size(), 1u);
  flight_.control(at(period), estimate(0.0, Vec3(2, 1, 1)), false, Vec3::Zero(), commanded_);
  EXPECT_EQ(link_.commands.size(), 2u);
}

TEST_F(FlightTest, APausedDroneHoldsWhereItIsInsteadOfFlyingOn) {
  const trajectory::Trajectory t = straight();
  flight_.follow(t);
  flight_.control(at(1.0), estimate(1.0, Vec3(1.4, 1, 1)), true, Vec3::Zero(), commanded_);
  EXPECT_TRUE(commanded_.back().position.isApprox(Vec3(1.4, 1, 1)));
}

TEST_F(FlightTest, ArrivesSettledAtTheEndOrAfterTheTimeout) {
  const trajectory::Trajectory t = straight();
  flight_.follow(t);
  const ArrivalTolerance tol;
  const Vec3 end = t.at(t.duration()).position;
  const double t_end = toSeconds(t.end() - at(0.0));
  EXPECT_FALSE(flight_.arrived(at(t_end - 0.1), estimate(t_end - 0.1, end), tol)) << "before the trajectory's end";
  EXPECT_TRUE(flight_.arrived(at(t_end), estimate(t_end, end), tol));
  EXPECT_FALSE(flight_.arrived(at(t_end), estimate(t_end, end + Vec3(0.3, 0, 0)), tol)) << "not settled at the goal";
  EXPECT_FALSE(flight_.arrived(at(t_end), estimate(t_end, end, 0.5), tol)) << "not at the goal's yaw";
  EXPECT_TRUE(flight_.arrived(at(t_end + tol.timeout_s), estimate(t_end + tol.timeout_s, end + Vec3(0.3, 0, 0)), tol));
}

TEST_F(FlightTest, APlanInFlightStartsOnTheTrajectoryAndAtRestOtherwise) {
  const trajectory::Trajectory t = straight();
  flight_.follow(t);
  const trajectory::StartState in_flight = flight_.startState(at(2.0), estimate(2.0, Vec3(0, 0, 0)));
  EXPECT_TRUE(in_flight.position.isApprox(t.at(at(2.0)).position));
  EXPECT_GT(in_flight.velocity.norm(), 0.1);
  flight_.hover(estimate(2.0, Vec3(2, 1, 1)));
  const trajectory::StartState at_rest = flight_.startState(at(2.0), estimate(2.0, Vec3(2.1, 1, 1)));
  EXPECT_TRUE(at_rest.position.isApprox(Vec3(2.1, 1, 1)));
  EXPECT_TRUE(at_rest.velocity.isZero());
}

TEST_F(FlightTest, MovesWithALoopClosureAndKeepsTheCheckItWasAcceptedWith) {
  flight_.setNewPathCallback([this] { ++new_paths_; });
  const trajectory::Trajectory t = straight();
  trajectory::TrajectoryCheckParams narrow;
  narrow.min_clearance_m = 0.32;
  flight_.follow(t, narrow);
  ASSERT_TRUE(flight_.heldTo());
  EXPECT_DOUBLE_EQ(flight_.heldTo()->min_clearance_m, 0.32);
  flight_.shift(Vec3(0, 0.5, 0));
  EXPECT_TRUE(flight_.trajectory().at(at(1.0)).position.isApprox(t.at(at(1.0)).position + Vec3(0, 0.5, 0)));
  EXPECT_EQ(new_paths_, 2);
  flight_.follow(t);
  EXPECT_FALSE(flight_.heldTo()) << "a new trajectory is held to the planner's check again";
  flight_.turnInPlace(estimate(1.0, Vec3(2, 1, 1)), 1.2);
  ASSERT_TRUE(flight_.holdYaw());
  EXPECT_DOUBLE_EQ(*flight_.holdYaw(), 1.2);
  flight_.shift(Vec3(0, 0.5, 0));
  flight_.control(at(1.0), estimate(1.0, Vec3(2, 1.5, 1)), false, Vec3::Zero(), commanded_);
  EXPECT_TRUE(commanded_.back().position.isApprox(Vec3(2, 1.5, 1))) << "the hold moved with the estimate";
}

}  // namespace
}  // namespace parallax::mission
