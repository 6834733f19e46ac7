#pragma once
// A test suite over the looked-around room (room_map.h) and a planner on it, both built once
// per suite (a dozen renders and the search's tables).

#include <gtest/gtest.h>

#include <memory>

#include "core/planning/exploration_planner.h"
#include "tests/support/room_map.h"

namespace parallax::test {

class RoomPlannerSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    room_ = std::make_unique<exploration::ExplorationMap>(lookedAroundRoom({1.2, 2.2}, 0.0));
    planner_ = std::make_unique<planning::ExplorationPlanner>(*room_, planning::PlannerParams{});
  }
  static void TearDownTestSuite() {
    planner_.reset();
    room_.reset();
  }
  static inline std::unique_ptr<exploration::ExplorationMap> room_;
  static inline std::unique_ptr<planning::ExplorationPlanner> planner_;
};

}  // namespace parallax::test
