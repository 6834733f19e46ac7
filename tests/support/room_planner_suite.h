#pragma once
// Test suites over the looked-around room (room_map.h), climbed to from the ground and built
// once per suite (a dozen renders), and a planner on it (the search's tables).

#include <gtest/gtest.h>

#include <memory>

#include "core/planning/exploration_planner.h"
#include "tests/support/room_map.h"

namespace parallax::test {

inline exploration::ExplorationMap roomTurnedTwice() { return lookedAroundRoom({1.2, 2.2}, 0.0); }
// More frontiers left active (turned at one height only).
inline exploration::ExplorationMap roomTurnedOnce() { return lookedAroundRoom({1.2}, 0.0); }

/// A suite whose room `Build` makes, once.
template <exploration::ExplorationMap (*Build)()>
class RoomSuiteOf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { room_ = std::make_unique<exploration::ExplorationMap>(Build()); }
  static void TearDownTestSuite() { room_.reset(); }
  static inline std::unique_ptr<exploration::ExplorationMap> room_;
};
using RoomSuite = RoomSuiteOf<roomTurnedTwice>;
using OneTurnRoomSuite = RoomSuiteOf<roomTurnedOnce>;

class RoomPlannerSuite : public RoomSuite {
 protected:
  static void SetUpTestSuite() {
    RoomSuite::SetUpTestSuite();
    planner_ = std::make_unique<planning::ExplorationPlanner>(*room_, planning::PlannerParams{});
  }
  static void TearDownTestSuite() {
    planner_.reset();
    RoomSuite::TearDownTestSuite();
  }
  static inline std::unique_ptr<planning::ExplorationPlanner> planner_;
};

}  // namespace parallax::test
