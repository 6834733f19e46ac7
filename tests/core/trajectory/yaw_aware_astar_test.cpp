#include <gtest/gtest.h>

#include <numbers>

#include "core/trajectory/yaw_aware_astar.h"
#include "tests/support/test_maps.h"

namespace parallax::trajectory {
namespace {

using Room = test::KnownRoom;

void checkConstraints(const YawPath& path, const YawAwareAStarParams& p) {
  for (std::size_t i = 1; i < path.waypoints.size(); ++i) {
    const Vec3 d = path.waypoints[i].position - path.waypoints[i - 1].position;
    ASSERT_GT(d.head<2>().norm(), 1e-6) << "rotation on the spot at step " << i;
    const double heading = std::atan2(d.y(), d.x());
    if (i + 1 < path.waypoints.size()) {  // the last step is snapped to the exact goal
      EXPECT_LE(std::abs(angleDiff(heading, path.waypoints[i - 1].yaw_rad)), p.half_fov_rad - p.fov_margin_rad + 1e-9);
      EXPECT_LE(std::abs(angleDiff(heading, path.waypoints[i].yaw_rad)), p.half_fov_rad - p.fov_margin_rad + 1e-9);
    }
  }
}

TEST(YawAwareAStarTest, InFreeSpaceThePathIsNearlyTheStraightLine) {
  Room room(false);
  const YawAwareAStar astar(room.map, *room.esdf, YawAwareAStarParams{});
  const YawPath path = astar.search({Vec3(1, 3, 1.5), 0.0}, {Vec3(8, 3, 1.5), 0.0});
  ASSERT_EQ(path.status, SearchStatus::kFound);
  EXPECT_NEAR(path.length_m, 7.0, 0.05);
  checkConstraints(path, astar.params());
}

TEST(YawAwareAStarTest, NeverRotatesOnTheSpotEvenWhenTheGoalFacesBackwards) {
  Room room(false);
  const YawAwareAStar astar(room.map, *room.esdf, YawAwareAStarParams{});
  // Facing +x, goal 1 m behind facing -x: the drone must fly a turn, not spin in place.
  const YawPath path = astar.search({Vec3(5, 3, 1.5), 0.0}, {Vec3(4, 3, 1.5), std::numbers::pi});
  ASSERT_EQ(path.status, SearchStatus::kFound);
  checkConstraints(path, astar.params());
  EXPECT_GT(path.length_m, 2.0) << "a turn through the field-of-view constraint is longer than 1 m";
  EXPECT_NEAR(std::abs(path.waypoints.back().yaw_rad), std::numbers::pi, 0.25);
}

double yawTravel(const YawPath& path) {
  double sum = 0.0;
  for (std::size_t i = 1; i < path.waypoints.size(); ++i)
    sum += std::abs(angleDiff(path.waypoints[i].yaw_rad, path.waypoints[i - 1].yaw_rad));
  return sum;
}

TEST(YawAwareAStarTest, ASidewaysHopFliesOneLoopAndNoMore) {
  Room room(false);
  const YawAwareAStar astar(room.map, *room.esdf, YawAwareAStarParams{});
  // The hop between the two views of a uniform pair: 1.2 m to the side, both views facing +y.
  // Leaving forwards (+y) and arriving forwards (+y) without turning on the spot, the flight
  // has to head down (-y) somewhere in between: one full loop, 2 pi of yaw, is the least.
  const double up = std::numbers::pi / 2;
  const YawPath path = astar.search({Vec3(4, 3, 1.5), up}, {Vec3(5.2, 3, 1.5), up});
  ASSERT_EQ(path.status, SearchStatus::kFound);
  checkConstraints(path, astar.params());
  EXPECT_GT(yawTravel(path), 1.5 * std::numbers::pi) << "turned on the spot";
  EXPECT_LT(yawTravel(path), 2.5 * std::numbers::pi) << "more than the one loop the constraints force";
  EXPECT_LT(path.length_m, 6.0);
}

// A mission's drones share one free-space table; a search with other lattice parameters
// cannot use it and builds its own.
TEST(YawAwareAStarTest, SearchesShareTheFreeSpaceTableOnlyWhenItIsTheirs) {
  Room room(false);
  const YawAwareAStar first(room.map, *room.esdf, YawAwareAStarParams{});
  const YawAwareAStar second(room.map, *room.esdf, YawAwareAStarParams{}, first.costToGo());
  ASSERT_NE(first.costToGo(), nullptr);
  EXPECT_EQ(second.costToGo(), first.costToGo());
  const double up = std::numbers::pi / 2;
  const YawPath a = first.search({Vec3(4, 3, 1.5), up}, {Vec3(5.2, 3, 1.5), up});
  const YawPath b = second.search({Vec3(4, 3, 1.5), up}, {Vec3(5.2, 3, 1.5), up});
  ASSERT_EQ(a.status, SearchStatus::kFound);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i].position, b.waypoints[i].position);

  YawAwareAStarParams other;
  other.yaw_bins = 24;
  const YawAwareAStar third(room.map, *room.esdf, other, first.costToGo());
  EXPECT_NE(third.costToGo(), first.costToGo());
  other = YawAwareAStarParams{};
  other.free_space_radius_m = 4.0;
  const YawAwareAStar fourth(room.map, *room.esdf, other, first.costToGo());
  EXPECT_NE(fourth.costToGo(), first.costToGo());
}

TEST(YawAwareAStarTest, GoesThroughTheGapAndKeepsClearance) {
  Room room(true);
  YawAwareAStarParams p;
  p.max_expansions = 1000000;  // the 6 m detour in a 3 m tall room
  const YawAwareAStar astar(room.map, *room.esdf, p);
  const YawPath path = astar.search({Vec3(2, 2, 1.5), 0.0}, {Vec3(8, 2, 1.5), 0.0});
  ASSERT_EQ(path.status, SearchStatus::kFound);
  checkConstraints(path, p);
  bool through_gap = false;
  for (const auto& w : path.waypoints) {
    EXPECT_GE(room.esdf->distance(w.position), p.clearance_m - 1e-6);
    through_gap |= std::abs(w.position.x() - 5.05) < 0.3 && w.position.y() > 4.5;
  }
  EXPECT_TRUE(through_gap);
}

TEST(YawAwareAStarTest, ReportsBlockedStartAndGoal) {
  Room room(true);
  const YawAwareAStar astar(room.map, *room.esdf, YawAwareAStarParams{});
  EXPECT_EQ(astar.search({Vec3(5.05, 2, 1.5), 0.0}, {Vec3(8, 2, 1.5), 0.0}).status, SearchStatus::kStartInCollision);
  EXPECT_EQ(astar.search({Vec3(2, 2, 1.5), 0.0}, {Vec3(5.0, 1, 1.5), 0.0}).status, SearchStatus::kGoalInCollision);
  YawAwareAStarParams tiny;
  tiny.max_expansions = 10;
  const YawAwareAStar limited(room.map, *room.esdf, tiny);
  EXPECT_EQ(limited.search({Vec3(2, 2, 1.5), 0.0}, {Vec3(8, 2, 1.5), 0.0}).status, SearchStatus::kExpansionLimit);
}

TEST(YawAwareAStarTest, ACallsBudgetLowersTheLimitButNeverRaisesIt) {
  // The planning step's budget: the same search, found with the configured limit, stops at a
  // smaller one given per call; a per-call number above the configured limit changes nothing.
  Room room(false);
  const YawAwareAStar astar(room.map, *room.esdf, YawAwareAStarParams{});
  const double up = std::numbers::pi / 2;
  const PoseWaypoint from{Vec3(4, 3, 1.5), up}, to{Vec3(5.2, 3, 1.5), up};
  const YawPath full = astar.search(from, to);
  ASSERT_EQ(full.status, SearchStatus::kFound);
  ASSERT_GT(full.expansions, 2);
  const YawPath cut = astar.search(from, to, -1.0, full.expansions / 2);
  EXPECT_EQ(cut.status, SearchStatus::kExpansionLimit);
  EXPECT_LE(cut.expansions, full.expansions / 2 + 1);
  YawAwareAStarParams tiny;
  tiny.max_expansions = full.expansions / 2;
  const YawAwareAStar limited(room.map, *room.esdf, tiny);
  EXPECT_EQ(limited.search(from, to, -1.0, 10 * full.expansions).status, SearchStatus::kExpansionLimit);
}

TEST(YawAwareAStarTest, AGoalWhoseApproachIsWalledOffIsProvenUnreachable) {
  Room room(true);
  // Facing away from the wall 0.5 m behind it: the last step must come from 0.2 m behind
  // the goal, inside the wall's clearance, so no in-view path arrives. Without the backward
  // enumeration the search floods the room up to its expansion limit.
  const PoseWaypoint start{Vec3(2, 2, 1.5), 0.0}, goal{Vec3(4.5, 2, 1.5), std::numbers::pi};
  YawAwareAStarParams p;
  p.unreachable_probe_states = 0;
  EXPECT_EQ(YawAwareAStar(room.map, *room.esdf, p).search(start, goal).status, SearchStatus::kExpansionLimit);
  const YawAwareAStar astar(room.map, *room.esdf, YawAwareAStarParams{});
  const YawPath path = astar.search(start, goal);
  EXPECT_EQ(path.status, SearchStatus::kNoPath);
  EXPECT_LE(path.expansions, astar.params().unreachable_probe_after);
  // The position search still gets there: it is the in-view rule that cannot.
  EXPECT_EQ(astar.searchPosition(start, goal).status, SearchStatus::kFound);
}

TEST(YawAwareAStarTest, TheBackwardEnumerationResumesUntilItCloses) {
  Room room(true);
  const PoseWaypoint start{Vec3(2, 2, 1.5), 0.0}, goal{Vec3(4.5, 2, 1.5), std::numbers::pi};
  // Probes after 1, 2, 4, ... expansions with as many states: the first ones are too small to
  // close the set, a later one resumes the same enumeration and closes it.
  YawAwareAStarParams p;
  p.unreachable_probe_after = 1;
  const YawPath path = YawAwareAStar(room.map, *room.esdf, p).search(start, goal);
  EXPECT_EQ(path.status, SearchStatus::kNoPath);
  EXPECT_GT(path.expansions, 1);
  EXPECT_LE(path.expansions, 2 * YawAwareAStarParams{}.unreachable_probe_after);
}

TEST(YawAwareAStarTest, AWalledOffApproachIsProvenBeforeAnySearch) {
  Room room(true);
  const YawAwareAStar astar(room.map, *room.esdf, YawAwareAStarParams{});
  const PoseWaypoint start{Vec3(2, 2, 1.5), 0.0};
  // Facing away from the wall 0.5 m behind it (the test above): closed in.
  EXPECT_TRUE(astar.approachProvenBlocked(start, {Vec3(4.5, 2, 1.5), std::numbers::pi}));
  // Facing the wall, the same goal is approached head on; and any arrival yaw is fine.
  EXPECT_FALSE(astar.approachProvenBlocked(start, {Vec3(4.5, 2, 1.5), 0.0}));
  EXPECT_FALSE(astar.approachProvenBlocked(start, {Vec3(4.5, 2, 1.5), std::numbers::pi}, std::numbers::pi));
  // Too small a set proves nothing; a goal in the wall is the search's to report.
  YawAwareAStarParams tiny;
  tiny.approach_probe_states = 2;
  EXPECT_FALSE(YawAwareAStar(room.map, *room.esdf, tiny).approachProvenBlocked(start, {Vec3(4.5, 2, 1.5), std::numbers::pi}));
  EXPECT_FALSE(astar.approachProvenBlocked(start, {Vec3(5.0, 2, 1.5), std::numbers::pi}));
}

TEST(YawAwareAStarTest, ThePositionSearchProvesAGoalInAClosedPocketUnreachable) {
  // A closed box of surfaces around (8, 3, 1.5): free inside, no way in.
  Room room(false);
  std::vector<Vec3> shell;
  const Vec3 centre(8, 3, 1.5);
  for (double u = -0.85; u <= 0.85 + 1e-9; u += 0.1)
    for (double v = -0.85; v <= 0.85 + 1e-9; v += 0.1)
      for (double side : {-0.85, 0.85}) {
        shell.push_back(centre + Vec3(side, u, v));
        shell.push_back(centre + Vec3(u, side, v));
        shell.push_back(centre + Vec3(u, v, side));
      }
  for (int k = 0; k < 2; ++k) room.map.insertPointCloud(shell, centre);
  room.esdf = std::make_unique<map::Esdf>(room.map, map::EsdfParams{});
  const PoseWaypoint start{Vec3(2, 2, 1.5), 0.0}, goal{centre, 0.0};
  YawAwareAStarParams p;
  ASSERT_TRUE(YawAwareAStar(room.map, *room.esdf, p).traversable(centre));
  const YawPath proven = YawAwareAStar(room.map, *room.esdf, p).searchPosition(start, goal);
  EXPECT_EQ(proven.status, SearchStatus::kNoPath);
  EXPECT_LE(proven.expansions, p.unreachable_probe_after) << "the first probe closes the pocket";
  // Without the probe the search floods the room before it gives up.
  p.unreachable_probe_states = 0;
  const YawPath flooded = YawAwareAStar(room.map, *room.esdf, p).searchPosition(start, goal);
  EXPECT_EQ(flooded.status, SearchStatus::kNoPath);
  EXPECT_GT(flooded.expansions, 2 * p.unreachable_probe_after);
}

}  // namespace
}  // namespace parallax::trajectory
