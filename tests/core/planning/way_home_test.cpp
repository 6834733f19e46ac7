// The way back to the take-off spot (core/planning/way_home.h), in the room seen from its middle.
#include <gtest/gtest.h>

#include <memory>

#include "core/planning/way_home.h"
#include "tests/support/room_planner_suite.h"

namespace parallax::planning {
namespace {

TimePoint at(double s) { return TimePoint{} + fromSeconds(s); }

class WayHomeTest : public test::RoomPlannerSuite {
 protected:

  const Vec3 home_{2.5, 2.0, 0.0};
  const trajectory::StartState start_{Vec3(3.1, 2.3, 1.5), Vec3::Zero(), 1.0, 0.0};
};

TEST_F(WayHomeTest, TheGoalsAreTheSpotAtFlightHeightThenTwoRingsAroundIt) {
  const std::vector<Vec3> goals = homeGoals(home_, 1.2, 0.6);
  ASSERT_EQ(goals.size(), 17u);
  EXPECT_TRUE(goals.front().isApprox(Vec3(2.5, 2.0, 1.2)));
  for (std::size_t k = 1; k < goals.size(); ++k) {
    EXPECT_DOUBLE_EQ(goals[k].z(), 1.2);
    EXPECT_NEAR((goals[k] - goals.front()).norm(), k <= 8 ? 0.3 : 0.6, 1e-9);
  }
}

TEST_F(WayHomeTest, FliesToTheTakeOffSpotWhenAWayReachesIt) {
  const std::vector<Vec3> goals = homeGoals(home_, 1.2, 0.6);
  const WayHome way = planWayHome(at(0.0), start_, goals, 0.0, *planner_, nullptr, nullptr);
  ASSERT_TRUE(way.way.ok()) << way.way.detail;
  EXPECT_EQ(way.goal, 0u);
  EXPECT_FALSE(way.narrow);
  const trajectory::Trajectory& t = way.way.plan.trajectory;
  EXPECT_LT((t.at(t.duration()).position - goals.front()).norm(), 0.05);
}

TEST_F(WayHomeTest, ADroneInTheWayIsWaitedForNotFlownAroundNarrowly) {
  const std::vector<Vec3> goals = homeGoals(home_, 1.2, 0.6);
  trajectory::PredictedPath parked;  // hovering right over the take-off spot
  parked.uav = 1;
  parked.rest_position = goals.front();
  const trajectory::PredictedPaths neighbours{parked};
  const WayHome way = planWayHome(at(0.0), start_, goals, 0.0, *planner_, planner_.get(), &neighbours);
  EXPECT_FALSE(way.way.ok());
  EXPECT_TRUE(way.blockedByDrone()) << way.way.detail;
  EXPECT_EQ(way.way.check.conflict_uav, 1);
  EXPECT_FALSE(way.narrow);
  EXPECT_FALSE(way.home_detail.empty());
}

TEST_F(WayHomeTest, AHomeNoWayReachesSaysWhy) {
  const Vec3 outside(9.0, 2.0, 0.0);  // beyond the room's east wall, in unknown space
  const std::vector<Vec3> goals = homeGoals(outside, 1.2, 0.6);
  const WayHome way = planWayHome(at(0.0), start_, goals, 0.0, *planner_, planner_.get(), nullptr);
  EXPECT_FALSE(way.way.ok());
  EXPECT_FALSE(way.blockedByDrone());
  EXPECT_FALSE(way.home_detail.empty());
}

}  // namespace
}  // namespace parallax::planning
