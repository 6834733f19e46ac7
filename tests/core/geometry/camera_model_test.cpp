#include <gtest/gtest.h>

#include <numbers>

#include "core/geometry/camera_model.h"

namespace parallax::geometry {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

TEST(CameraModelTest, DjiMini3ProFieldOfViewFromTheDiagonal) {
  const PinholeCamera cam(CameraParams{}.intrinsics());
  EXPECT_NEAR(cam.horizontalFov() * kDeg, 69.7, 0.2);
  EXPECT_NEAR(cam.verticalFov() * kDeg, 55.1, 0.2);
  EXPECT_DOUBLE_EQ(cam.intrinsics().cx, 319.5);
}

TEST(CameraModelTest, ProjectionAndBackProjectionRoundTrip) {
  const PinholeCamera cam(CameraParams{}.intrinsics());
  for (double u : {0.0, 100.3, 319.5, 639.0}) {
    for (double v : {0.0, 240.7, 479.0}) {
      for (double depth : {0.3, 2.0, 17.0}) {
        const Vec3 p = cam.backProject(u, v, depth);
        EXPECT_NEAR(p.z(), depth, 1e-12);
        const auto px = cam.project(p);
        ASSERT_TRUE(px);
        EXPECT_NEAR(px->x(), u, 1e-9);
        EXPECT_NEAR(px->y(), v, 1e-9);
      }
    }
  }
}

TEST(CameraModelTest, PointsBehindOrOutsideAreNotSeen) {
  const PinholeCamera cam(CameraParams{}.intrinsics());
  EXPECT_FALSE(cam.project(Vec3(0, 0, -1)));
  EXPECT_TRUE(cam.sees(Vec3(0, 0, 2), 0.1, 4.5));
  EXPECT_FALSE(cam.sees(Vec3(0, 0, 5), 0.1, 4.5));           // beyond range
  EXPECT_FALSE(cam.sees(Vec3(10, 0, 2), 0.1, 4.5));          // outside the image
  const double edge = std::tan(cam.horizontalFov() / 2) * 2;  // x at the left/right border
  EXPECT_TRUE(cam.sees(Vec3(edge * 0.98, 0, 2), 0.1, 4.5));
  EXPECT_FALSE(cam.sees(Vec3(edge * 1.02, 0, 2), 0.1, 4.5));
}

TEST(CameraModelTest, InvalidParamsAreRejected) {
  CameraParams p;
  p.diagonal_fov_deg = 200;
  EXPECT_THROW(validateParams(p), ConfigError);
}

}  // namespace
}  // namespace parallax::geometry
