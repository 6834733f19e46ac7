#include <gtest/gtest.h>

#include <numbers>

#include "core/trajectory/yaw_aware_astar.h"

namespace parallax::trajectory {
namespace {

// A known-free room of 10 x 6 x 3 m, optionally with a wall segment: built from point clouds
// (free rays to far points, and hits on the wall).
struct Room {
  map::OccupancyMap map{Vec3(0, 0, 0), Vec3(10, 6, 3), map::OccupancyMapParams{.max_ray_length_m = 20.0}};
  std::unique_ptr<map::Esdf> esdf;
  explicit Room(bool wall) {
    // Make everything known free: rays along +x through every (y, z) voxel row.
    std::vector<Vec3> ends;
    for (double y = 0.05; y < 6; y += 0.1)
      for (double z = 0.05; z < 3; z += 0.1) {
        map.insertPointCloud(std::vector<Vec3>{Vec3(30, y, z)}, Vec3(0.01, y, z));
      }
    if (wall) {
      // A wall at x = 5 from y = 0 to 4.5 (a gap at y > 4.5), full height.
      std::vector<Vec3> hits;
      for (double y = 0.05; y < 4.5; y += 0.1)
        for (double z = 0.05; z < 3; z += 0.1) hits.push_back(Vec3(5.05, y, z));
      // Known-free voxels need two hits to pass p_occupied.
      for (int k = 0; k < 2; ++k) map.insertPointCloud(hits, Vec3(4.0, 3.0, 1.5));
    }
    esdf = std::make_unique<map::Esdf>(map, map::EsdfParams{});
  }
};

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

TEST(YawAwareAStarTest, GoesThroughTheGapAndKeepsClearance) {
  Room room(true);
  YawAwareAStarParams p;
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

}  // namespace
}  // namespace parallax::trajectory
