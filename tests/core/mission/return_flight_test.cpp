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

}  // namespace
}  // namespace parallax::mission
