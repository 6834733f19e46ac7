// The way home and the landing (core/mission/return_flight.h), in the looked-around room.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/mission/return_flight.h"
#include "tests/support/agent_parts.h"

namespace parallax::mission {
namespace {

using test::at;

class ReturnFlightTest : public test::AgentPartsTest {
 protected:
  ReturnFlightTest() {
    ws_.home = {at(0.0), Vec3(test::kRoomMiddle.x(), test::kRoomMiddle.y(), 0.0), 0.0, 1.2};
    ws_.status.phase = AgentPhase::kExploring;
  }
  bool landed() const { return std::count(link_.actions.begin(), link_.actions.end(), VehicleAction::kLand) == 1; }
  RecoveryFlights recoveries_{ws_};
  ReturnFlight returning_{link_, ws_, recoveries_};
};

TEST_F(ReturnFlightTest, FliesBackOverTheTakeOffPointAndLands) {
  const Vec3 away = test::kRoomMiddle + Vec3(1.2, 0.5, 0.0);
  ws_.target.plan.frontier_id = 3;
  ws_.status.task = AgentTask::kToFirst;
  returning_.start(at(10.0), test::placedAt(10.0, away));
  EXPECT_EQ(ws_.status.phase, AgentPhase::kReturning);
  EXPECT_EQ(ws_.status.task, AgentTask::kNone);
  EXPECT_EQ(ws_.target.plan.frontier_id, -1) << "no target on the way home";
  ASSERT_TRUE(ws_.flight.following()) << ws_.record.log.back();
  const double end_s = toSeconds(ws_.flight.trajectory().end());
  const Vec3 end = ws_.flight.trajectory().at(ws_.flight.trajectory().end()).position;
  EXPECT_NEAR(end.x(), ws_.home.position.x(), 1e-6);
  EXPECT_NEAR(end.y(), ws_.home.position.y(), 1e-6);
  EXPECT_NEAR(end.z(), ws_.home.flight_height_m, 1e-6) << "at the flight height over the take-off point";
  returning_.step(at(10.5), onTrajectory(10.5));
  EXPECT_FALSE(landed()) << "on the way";
  returning_.step(at(end_s), onTrajectory(end_s));
  EXPECT_TRUE(landed());
  EXPECT_EQ(ws_.status.phase, AgentPhase::kLanding);
  EXPECT_TRUE(ws_.record.returned_home);
}

TEST_F(ReturnFlightTest, WithNoWayHomeItRetriesThenHoversAndHandsOverToTheOperator) {
  ws_.home.position = Vec3(-3.0, -3.0, 0.0);  // outside the room's box: no way there, nor beside it
  double t = 10.0;
  returning_.start(at(t), test::placedAt(t, test::kRoomMiddle));
  for (int i = 0; i < 100 && ws_.status.phase == AgentPhase::kReturning; ++i) {
    t += 0.1;
    returning_.step(at(t), test::placedAt(t, test::kRoomMiddle));
  }
  EXPECT_EQ(ws_.status.phase, AgentPhase::kDone);
  EXPECT_EQ(ws_.record.end_reason, EndReason::kNoWayHome);
  EXPECT_FALSE(landed()) << "landing blind could put it on an obstacle";
  EXPECT_TRUE(ws_.flight.holding());
  const auto attempts = std::count_if(ws_.record.log.begin(), ws_.record.log.end(),
                                      [](const std::string& line) { return line.find("no way home (") != std::string::npos; });
  EXPECT_EQ(attempts, ws_.params.max_return_attempts + 1) << "each attempt noted, then the end";
}

TEST_F(ReturnFlightTest, WithNoWayHomeItStepsBackAlongTheTrackItFlewAndPlansHomeAgainAfterEachStep) {
  ws_.home.position = Vec3(-3.0, -3.0, 0.0);  // no way there: only the track is left
  // The track flown in, about 0.1 m apart: across the room and back along its far side (8 m).
  const Vec3 from(1.0, 2.0, 1.2), turn(4.5, 2.0, 1.2), to(4.5 - 3.0, 3.0, 1.2);
  double stamp = 0.0;
  for (const auto& [a, b] : {std::pair{from, turn}, std::pair{turn, to}}) {
    const int n = static_cast<int>((b - a).norm() / 0.1);
    for (int i = 0; i < n; ++i) ws_.record.estimated.push_back({stamp += 0.5, poseFromXyzYaw(a + (b - a) * (double(i) / n), 0.0)});
  }
  ws_.record.estimated.push_back({stamp + 0.5, poseFromXyzYaw(to, 0.0)});
  double t = 40.0;
  Vec3 here = to;
  returning_.start(at(t), test::placedAt(t, here));
  ASSERT_EQ(ws_.record.retraces, 1) << ws_.record.log.back();
  EXPECT_TRUE(ws_.flight.following());
  std::vector<double> ends;  // each step's end: its distance from the track's start
  for (int i = 0; i < 400 && ws_.status.phase == AgentPhase::kReturning; ++i) {
    const trajectory::Trajectory& flown = ws_.flight.trajectory();
    if (ws_.flight.onTrajectory() && toSeconds(flown.end()) > t) {  // fly it: the drone is at its end
      t = toSeconds(flown.end());
      here = flown.at(flown.end()).position;
      ends.push_back((here - from).norm());
    } else {
      t += 0.1;  // hovering: a retry is due later
    }
    returning_.step(at(t), test::placedAt(t, here));
  }
  EXPECT_EQ(ws_.status.phase, AgentPhase::kDone) << "home stays out of reach: handed over at the end";
  EXPECT_EQ(ws_.record.end_reason, EndReason::kNoWayHome);
  EXPECT_GE(ws_.record.retraces, 2) << "8 m of track: more than one step of retrace_step_m";
  ASSERT_FALSE(ends.empty());
  for (std::size_t i = 1; i < ends.size(); ++i) EXPECT_LT(ends[i], ends[i - 1] + 1e-6) << "each step goes further back";
  EXPECT_LT(ends.back(), 0.6) << "back to where the track began";
}

}  // namespace
}  // namespace parallax::mission
