// The clearance kept from each surface on estimated poses: the drift since the drone saw it.

#include "core/mission/pose_error_margin.h"

#include <gtest/gtest.h>

#include "core/geometry/camera_model.h"
#include "core/trajectory/clearance.h"

namespace parallax::mission {
namespace {

// A wall at x = 3 seen from the origin looking along +x: every pixel's depth is 3 m.
struct WallScene {
  map::OccupancyMap map{Vec3(-1, -3, 0), Vec3(5, 3, 3), map::OccupancyMapParams{}};
  geometry::CameraIntrinsics camera = geometry::CameraParams{}.intrinsics();
  Pose T_W_C = cameraPoseFromBody(Vec3(0, 0, 1.5), 0.0, 0.0);
  DepthImage depth{camera.width, camera.height, 1, 3.0f};
  WallScene() { map.insertDepth(depth, T_W_C, camera); }
};

perception::OdometryEstimate at(const Vec3& p, double t_s, perception::OdometryQuality q = perception::OdometryQuality::kGood) {
  perception::OdometryEstimate e;
  e.stamp = timeFromSeconds(t_s);
  e.position_W = p;
  e.quality = q;
  return e;
}

TEST(PoseErrorMarginTest, ASurfaceSeenJustNowHasTheFreshMarginAndGrowsWithTheFlightSince) {
  WallScene scene;
  PoseMarginParams params;
  params.growth_per_s = 0.0;
  PoseErrorMargin margin(scene.map, params);
  const Vec3 on_wall(3.05, 0.0, 1.5);
  EXPECT_DOUBLE_EQ(margin.at(on_wall), params.max_m) << "never seen by this drone: another's drift";
  margin.update(at(Vec3::Zero(), 0.0));
  margin.stamp(scene.depth, scene.T_W_C, scene.camera);
  EXPECT_NEAR(margin.at(on_wall), params.fresh_m, 1e-9);
  margin.update(at(Vec3(4.0, 0.0, 0.0), 10.0));  // 4 m of flight
  EXPECT_NEAR(margin.at(on_wall), params.fresh_m + 4.0 * params.growth_per_m, 1e-6);
  margin.update(at(Vec3(4.0, 30.0, 0.0), 20.0));  // 30 m more: capped
  EXPECT_DOUBLE_EQ(margin.at(on_wall), params.max_m);
  margin.stamp(scene.depth, scene.T_W_C, scene.camera);  // seen again
  EXPECT_NEAR(margin.at(on_wall), params.fresh_m, 1e-6);
}

TEST(PoseErrorMarginTest, FlightWithTrackingLostWidensEveryMargin) {
  WallScene scene;
  PoseMarginParams params;
  PoseErrorMargin margin(scene.map, params);
  margin.update(at(Vec3::Zero(), 0.0));
  margin.stamp(scene.depth, scene.T_W_C, scene.camera);
  margin.update(at(Vec3(0.2, 0.0, 0.0), 0.5, perception::OdometryQuality::kDegraded));
  EXPECT_DOUBLE_EQ(margin.blindDistance(), 0.0) << "degraded tracking still corrects from the images";
  margin.update(at(Vec3(0.7, 0.0, 0.0), 1.0, perception::OdometryQuality::kLost));
  EXPECT_NEAR(margin.blindDistance(), 0.5, 1e-9);
  EXPECT_GT(margin.at(Vec3(3.05, 0.0, 1.5)), params.fresh_m + 0.5 * params.blind_growth_per_m - 1e-9);
  EXPECT_NEAR(margin.maximum(), params.max_m + 0.5 * params.blind_growth_per_m, 1e-9);
  margin.update(at(Vec3(0.8, 0.0, 0.0), 2.0));  // good again
  EXPECT_DOUBLE_EQ(margin.blindDistance(), 0.0);
}

TEST(PoseErrorMarginTest, TheClearanceToASurfaceIsItsDistanceLessItsMargin) {
  WallScene scene;
  map::Esdf esdf(scene.map, map::EsdfParams{});
  esdf.recomputeAll();
  PoseMarginParams params;
  PoseErrorMargin margin(scene.map, params);
  const Vec3 p(2.0, 0.0, 1.5);  // a metre in front of the wall
  const double plain = trajectory::clearanceAt(p, scene.map, esdf);
  EXPECT_NEAR(trajectory::clearanceAt(p, scene.map, esdf, &margin), plain - params.max_m, 1e-6) << "an unseen wall: the cap";
  margin.update(at(Vec3::Zero(), 0.0));
  margin.stamp(scene.depth, scene.T_W_C, scene.camera);
  EXPECT_NEAR(trajectory::clearanceAt(p, scene.map, esdf, &margin), plain - params.fresh_m, 1e-6);
}

}  // namespace
}  // namespace parallax::mission
