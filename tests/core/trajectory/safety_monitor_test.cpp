// The in-flight check (core/trajectory/safety_monitor.h): its rate, the rest of the flight
// against the map, and the right of way between drones.
#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/trajectory/safety_monitor.h"
#include "core/trajectory/trajectory_optimizer.h"
#include "tests/support/test_maps.h"

namespace parallax::trajectory {
namespace {

TimePoint at(double s) { return TimePoint{} + fromSeconds(s); }

Trajectory line(const map::OccupancyMap& map, const map::Esdf& esdf, const Vec3& from, const Vec3& to) {
  const TrajectoryOptimizer opt(map, esdf, TrajectoryOptimizerParams{});
  return Trajectory(TimePoint{}, opt.initialise({from, Vec3::Zero(), 0.0, 0.0}, {{from, 0.0}, {to, 0.0}}));
}

PredictedPath drone(int uav, double since_s, const Vec3& rest = Vec3::Zero()) {
  PredictedPath p;
  p.uav = uav;
  p.since = at(since_s);
  p.rest_position = rest;
  return p;
}

TEST(SafetyMonitorTest, ChecksAtItsRate) {
  test::KnownRoom room(false);
  SafetyMonitor monitor(room.map, *room.esdf, DynamicLimits{}, 10.0, 2.0);
  EXPECT_TRUE(monitor.due(at(0.0)));
  EXPECT_FALSE(monitor.due(at(0.05)));
  EXPECT_TRUE(monitor.due(at(0.1)));
  EXPECT_FALSE(monitor.due(at(0.15)));
  EXPECT_TRUE(monitor.due(at(1.0)));  // after a gap: due at once, the next a period later
  EXPECT_FALSE(monitor.due(at(1.09)));
}

TEST(SafetyMonitorTest, ARateThatIsNotPositiveIsRefused) {
  test::KnownRoom room(false);
  EXPECT_THROW(SafetyMonitor(room.map, *room.esdf, DynamicLimits{}, 0.0, 2.0), ConfigError);
}

TEST(SafetyMonitorTest, StopsAFlightIntoAWallAndPassesOneThatStaysClear) {
  test::KnownRoom room(true);  // wall voxels centred at x = 5.05
  const SafetyMonitor monitor(room.map, *room.esdf, DynamicLimits{}, 10.0, 2.0);
  const TrajectoryCheckParams params;
  const Trajectory into = line(room.map, *room.esdf, Vec3(3.0, 2, 1.5), Vec3(4.95, 2, 1.5));
  const TrajectoryCheck stopped = monitor.checkRest(TimePoint{}, into, drone(0, 0.0), {}, params, nullptr);
  EXPECT_FALSE(stopped.ok());
  EXPECT_NE(stopped.reason.find("clearance"), std::string::npos) << stopped.reason;
  const Trajectory clear = line(room.map, *room.esdf, Vec3(1.0, 2, 1.5), Vec3(3.5, 2, 1.5));
  EXPECT_TRUE(monitor.checkRest(TimePoint{}, clear, drone(0, 0.0), {}, params, nullptr).ok());
}

TEST(SafetyMonitorTest, OnlyTheRestOfTheFlightIsChecked) {
  test::KnownRoom room(false);
  const SafetyMonitor monitor(room.map, *room.esdf, DynamicLimits{}, 10.0, 100.0);
  const Trajectory flight = line(room.map, *room.esdf, Vec3(1.0, 2, 1.5), Vec3(4.0, 2, 1.5));
  // A drone resting on the flight's first part: a conflict there only.
  const PredictedPaths at_start{drone(1, -1.0, Vec3(2.0, 2, 1.5))};
  EXPECT_FALSE(monitor.checkRest(TimePoint{}, flight, drone(0, 0.0), at_start, TrajectoryCheckParams{}, nullptr).ok());
  const double past = 0.8 * flight.duration();
  ASSERT_GT(flight.at(past).position.x(), 2.0 + TrajectoryCheckParams{}.min_separation_m);
  EXPECT_TRUE(monitor.checkRest(at(past), flight, drone(0, 0.0), at_start, TrajectoryCheckParams{}, nullptr).ok());
}

TEST(SafetyMonitorTest, APathCommittedLaterStopsThisDroneOnlyWithinTheYieldHorizon) {
  test::KnownRoom room(false);
  const double horizon_s = 0.5;
  const SafetyMonitor monitor(room.map, *room.esdf, DynamicLimits{}, 10.0, horizon_s);
  const Trajectory flight = line(room.map, *room.esdf, Vec3(1.0, 2, 1.5), Vec3(4.0, 2, 1.5));
  ASSERT_GT(flight.duration(), 3.0 * horizon_s);
  const PredictedPath own = drone(0, 5.0);
  // Another drone hovering at the end of the flight.
  const PredictedPaths earlier{drone(1, 4.0, Vec3(4.0, 2, 1.5))};
  const PredictedPaths later{drone(1, 6.0, Vec3(4.0, 2, 1.5))};
  const TrajectoryCheckParams params;
  const TrajectoryCheck blocked = monitor.checkRest(TimePoint{}, flight, own, earlier, params, nullptr);
  EXPECT_FALSE(blocked.ok()) << "a path committed first has the right of way over the whole flight";
  EXPECT_EQ(blocked.conflict_uav, 1);
  EXPECT_TRUE(monitor.checkRest(TimePoint{}, flight, own, later, params, nullptr).ok())
      << "the later drone yields: its conflict is seconds away";
  const TrajectoryCheck close = monitor.checkRest(at(flight.duration() - 0.2), flight, own, later, params, nullptr);
  EXPECT_FALSE(close.ok()) << "within the horizon even a later path stops this drone";
  // Same since: the lower id goes first.
  EXPECT_FALSE(monitor.checkRest(TimePoint{}, flight, drone(2, 5.0), {drone(1, 5.0, Vec3(4.0, 2, 1.5))}, params, nullptr).ok());
  EXPECT_TRUE(monitor.checkRest(TimePoint{}, flight, drone(0, 5.0), {drone(1, 5.0, Vec3(4.0, 2, 1.5))}, params, nullptr).ok());
}

}  // namespace
}  // namespace parallax::trajectory
