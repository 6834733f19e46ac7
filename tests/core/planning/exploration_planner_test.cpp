#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "core/exploration/exploration_map.h"
#include "core/planning/exploration_planner.h"
#include "core/trajectory/clearance.h"
#include "drivers/sim/renderer.h"
#include "tests/support/room_map.h"
#include "tests/support/test_scenes.h"

namespace parallax::planning {
namespace {

constexpr double kPitch = 0.3;
const Vec3 kBody(2.5, 2.0, 1.2);



// The map takes a dozen renders: the suite builds it once.
class ExplorationPlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { room_ = std::make_unique<exploration::ExplorationMap>(test::lookedAroundRoom()); }
  static void TearDownTestSuite() { room_.reset(); }
  static inline std::unique_ptr<exploration::ExplorationMap> room_;
};

// An expansion budget of one spends the in-view searches at once: the step goes on to the
// relaxed plans, as a step that finds no in-view path does.
PlannerParams noBudgetForInView() {
  PlannerParams p;
  p.step_expansion_budget = 1;
  return p;
}

const trajectory::StartState kAtRest{kBody, Vec3::Zero(), 0.0, 0.0};

TEST_F(ExplorationPlannerTest, FindsAnInViewTrajectoryToAFrontiersPair) {
  const exploration::ExplorationMap& map = *room_;
  ASSERT_FALSE(map.frontiers().active().empty());
  const ExplorationPlanner planner(map, PlannerParams{});
  const ExplorationPlan plan = planner.planNext(TimePoint{}, kAtRest, {});
  ASSERT_EQ(plan.status, ExplorationPlan::Status::kOk) << plan.detail;
  EXPECT_FALSE(plan.relaxed);
  EXPECT_FALSE(plan.tour.empty());
  EXPECT_EQ(plan.tour.front(), plan.frontier_id);
  EXPECT_LT((plan.trajectory.at(plan.trajectory.end()).position - plan.entry().position).norm(), 0.05);
}

TEST_F(ExplorationPlannerTest, WithNoInViewPathADroneAtRestGetsARelaxedPlan) {
  const exploration::ExplorationMap& map = *room_;
  const ExplorationPlanner planner(map, noBudgetForInView());
  const ExplorationPlan plan = planner.planNext(TimePoint{}, kAtRest, {});
  ASSERT_EQ(plan.status, ExplorationPlan::Status::kOk) << plan.detail;
  EXPECT_TRUE(plan.relaxed);
  EXPECT_EQ(planningOutcome(plan), PlanningOutcome::kRelaxed);
}

TEST_F(ExplorationPlannerTest, ExcludedFrontiersAreLeftOutOfTheTour) {
  const exploration::ExplorationMap& map = *room_;
  const ExplorationPlanner planner(map, PlannerParams{});
  const ExplorationPlan first = planner.planNext(TimePoint{}, kAtRest, {});
  ASSERT_EQ(first.status, ExplorationPlan::Status::kOk) << first.detail;
  const ExplorationPlan second = planner.planNext(TimePoint{}, kAtRest, {first.frontier_id});
  for (int id : second.tour) EXPECT_NE(id, first.frontier_id);
  std::set<int> all;
  for (const exploration::Frontier* f : map.frontiers().active())
    if (!f->pairs.empty()) all.insert(f->id);
  const ExplorationPlan none = planner.planNext(TimePoint{}, kAtRest, all);
  EXPECT_EQ(none.status, ExplorationPlan::Status::kNoFrontier);
  EXPECT_EQ(none.excluded_left, static_cast<int>(all.size()));
}

// 0.18 m under the map box's top: closer than any search may start from (the relief's floor
// is 0.25 m), in free space the flight made known.
const trajectory::StartState kUnderTheTop{Vec3(kBody.x(), kBody.y(), 2.62), Vec3::Zero(), 0.0, 0.0};

TEST_F(ExplorationPlannerTest, ABlockedStartBacksAwayToTheNearestPointASearchCanStartFrom) {
  const exploration::ExplorationMap& map = *room_;
  const ExplorationPlanner planner(map, PlannerParams{});
  ASSERT_TRUE(planner.startBlocked(kUnderTheTop.position));
  ASSERT_FALSE(planner.startBlocked(kBody));
  EXPECT_EQ(planner.planNext(TimePoint{}, kUnderTheTop, {}).status, ExplorationPlan::Status::kNoReachableTarget);

  const CheckedTrajectory escape = planner.planEscape(TimePoint{}, kUnderTheTop);
  ASSERT_TRUE(escape.ok()) << escape.detail;
  EXPECT_EQ(escape.verdict, TrajectoryVerdict::kOk);
  EXPECT_TRUE(escape.detail.empty());
  const trajectory::Trajectory& t = escape.plan.trajectory;
  const Vec3 end = t.at(t.duration()).position;
  EXPECT_FALSE(planner.startBlocked(end));
  EXPECT_LT(end.z(), kUnderTheTop.position.z() - 0.2);               // down, away from the top
  EXPECT_LE((end - kUnderTheTop.position).norm(), 0.3 + 1e-6);        // the nearest way: 0.25 m straight down
  const double start_clearance = trajectory::clearanceAt(kUnderTheTop.position, map.map(), map.esdf());
  for (double s = 0.0; s <= t.duration(); s += 0.05) {
    const Vec3 p = t.at(s).position;
    EXPECT_GE(trajectory::clearanceAt(p, map.map(), map.esdf()), start_clearance - 0.02) << "closer at t = " << s;
    EXPECT_NEAR(t.at(s).yaw_rad, kUnderTheTop.yaw_rad, 1e-6);
  }
  // The planner's own check refuses what the way out is held to: that is why it has its own.
  EXPECT_FALSE(trajectory::checkTrajectory(t, map.map(), map.esdf(), planner.params().trajectory.limits,
                                           planner.params().check, {.field_of_view = false, .heading_relaxed = true})
                   .ok());
  // And from where it ends, exploration goes on.
  const trajectory::StartState out{end, Vec3::Zero(), 0.0, 0.0};
  EXPECT_EQ(planner.planNext(TimePoint{}, out, {}).status, ExplorationPlan::Status::kOk);
}

TEST_F(ExplorationPlannerTest, NoWayOutWhenTurnedOffOrInUnknownSpace) {
  const exploration::ExplorationMap& map = *room_;
  PlannerParams off;
  off.escape.enabled = false;
  const CheckedTrajectory turned_off = ExplorationPlanner(map, off).planEscape(TimePoint{}, kUnderTheTop);
  EXPECT_FALSE(turned_off.ok());
  EXPECT_EQ(turned_off.verdict, TrajectoryVerdict::kTurnedOff);
  // Behind the room's wall, where the camera never looked: no free space to back away through.
  const ExplorationPlanner planner(map, PlannerParams{});
  const trajectory::StartState unknown{Vec3(-0.4, 2.0, 1.0), Vec3::Zero(), 0.0, 0.0};
  ASSERT_TRUE(planner.startBlocked(unknown.position));
  const CheckedTrajectory escape = planner.planEscape(TimePoint{}, unknown);
  EXPECT_FALSE(escape.ok());
  EXPECT_NE(escape.verdict, TrajectoryVerdict::kOk);
  EXPECT_FALSE(escape.detail.empty());
}

}  // namespace
}  // namespace parallax::planning
