// Fitting a depth image to the map before insertion (core/map/depth_alignment.h): the room's
// corner (floor and two walls) mapped from true poses, then a new view handed over with the
// kind of error an estimated pose has.

#include <gtest/gtest.h>

#include <cmath>
#include <span>

#include "core/common/errors.h"
#include "core/map/depth_alignment.h"
#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"
#include "drivers/sim/renderer.h"
#include "tests/support/test_scenes.h"

namespace parallax::map {
namespace {

constexpr double kPitch = 0.3;  // the gimbal looks down a little: the floor is in view

geometry::CameraIntrinsics camera() { return geometry::CameraParams{}.intrinsics(); }

struct MappedCorner {
  // Larger than the room's box: its walls and floor lie just outside it.
  OccupancyMap map{Vec3(-0.5, -0.5, -0.3), Vec3(6.5, 4.5, 2.8), OccupancyMapParams{}};
  sim::Scene scene = test::roomScene();
  sim::EmbreeRenderer renderer{scene, sim::RenderParams{}};
  std::unique_ptr<Esdf> esdf;
  MappedCorner() {
    for (const double yaw : {0.3, 0.6, 0.9}) {
      const Pose T = cameraPoseFromBody(Vec3(2.5, 1.5, 1.2), yaw, kPitch);
      const DepthImage depth = render(T);
      for (int k = 0; k < 2; ++k) map.insertDepth(depth, T, camera());
    }
    esdf = std::make_unique<Esdf>(map, EsdfParams{});
    esdf->recomputeAll();
  }
  DepthImage render(const Pose& T) {
    DepthImage depth;
    renderer.render(T, camera(), nullptr, &depth, 0);
    return depth;
  }
};

DepthAlignmentParams enabled() {
  DepthAlignmentParams p;
  p.enabled = true;
  return p;
}

// The pose an odometry might report for `truth`: off by `offset` and `yaw` (about the centre).
Pose perturbed(const Pose& truth, const Vec3& offset, double yaw) {
  Pose T = truth;
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix() * truth.linear();
  T.translation() += offset;
  return T;
}

double yawBetween(const Pose& a, const Pose& b) {
  const Eigen::Matrix3d R = b.linear() * a.linear().transpose();  // about the world's vertical
  return std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1));
}

TEST(DepthAlignmentTest, TheOdometrysErrorIsTakenOutOfAViewOfMappedSurfaces) {
  MappedCorner f;
  const Pose truth = cameraPoseFromBody(Vec3(2.8, 1.8, 1.25), 0.55, kPitch);
  // The yaw is read (0.1°): a VIO's yaw is off by a few tenths of a degree, its position by cm.
  const Pose estimate = perturbed(truth, Vec3(0.08, -0.06, 0.04), 0.006);
  const DepthAlignment a = alignDepthToMap(f.render(truth), estimate, camera(), f.map, *f.esdf, enabled());
  ASSERT_TRUE(a.applied) << a.detail;
  const double before = (estimate.translation() - truth.translation()).norm();
  const double after = (a.T_W_C.translation() - truth.translation()).norm();
  std::printf("alignment: centre %.3f -> %.3f m, yaw %.4f -> %.4f rad, scale %.4f, %d matches, rms %.3f -> %.3f m\n", before,
              after, yawBetween(truth, estimate), yawBetween(truth, a.T_W_C), a.scale, a.matches, a.rms_before_m, a.rms_after_m);
  EXPECT_LT(after, 0.035);
  EXPECT_LT(after, before / 3.0);
  // This view fixes the yaw only weakly against its prior: it must not get worse.
  EXPECT_LT(std::abs(yawBetween(truth, a.T_W_C)), 0.0065);
  EXPECT_NEAR(a.scale, 1.0, 0.01);
  EXPECT_LT(a.rms_after_m, a.rms_before_m);
}

TEST(DepthAlignmentTest, ADepthScaledByTheBaselinesErrorIsScaledBack) {
  // A pair whose baseline length the odometry had 4 % too long: every depth 4 % too far.
  MappedCorner f;
  const Pose truth = cameraPoseFromBody(Vec3(2.8, 1.8, 1.25), 0.55, kPitch);
  DepthImage depth = f.render(truth);
  for (float& z : std::span(depth.data(), depth.size())) z *= 1.04f;
  const DepthAlignment a = alignDepthToMap(depth, truth, camera(), f.map, *f.esdf, enabled());
  ASSERT_TRUE(a.applied) << a.detail;
  EXPECT_NEAR(a.scale, 1.0 / 1.04, 0.01);
  EXPECT_LT((a.T_W_C.translation() - truth.translation()).norm(), 0.04);

  DepthAlignmentParams fixed_scale = enabled();
  fixed_scale.estimate_scale = false;
  const DepthAlignment b = alignDepthToMap(depth, truth, camera(), f.map, *f.esdf, fixed_scale);
  EXPECT_EQ(b.scale, 1.0);
}

TEST(DepthAlignmentTest, AViewOfUnmappedSpaceKeepsTheOdometrysPose) {
  // Nothing mapped where it looks (the opposite corner): no evidence, no correction.
  MappedCorner f;
  const Pose truth = cameraPoseFromBody(Vec3(3.0, 2.5, 1.25), 0.55 + M_PI, kPitch);
  const Pose estimate = perturbed(truth, Vec3(0.08, -0.06, 0.04), 0.015);
  const DepthAlignment a = alignDepthToMap(f.render(truth), estimate, camera(), f.map, *f.esdf, enabled());
  EXPECT_FALSE(a.applied);
  EXPECT_NE(a.detail.find("near mapped surfaces"), std::string::npos) << a.detail;
  EXPECT_TRUE(a.T_W_C.isApprox(estimate));
  EXPECT_EQ(a.scale, 1.0);
}

TEST(DepthAlignmentTest, TheBoxBoundaryIsNoSurfaceToMatch) {
  // An empty map whose box ends at the floor and the walls (the scenes' boxes do): beyond the
  // box the ESDF is −max, so its boundary looks like a surface to a naive fit. Found in a
  // mission: the take-off pair "matched" 6870 points and asked for a 4.4 m correction.
  MappedCorner f;
  OccupancyMap empty(Vec3(0, 0, 0), Vec3(6, 4, 2.5), OccupancyMapParams{});
  Esdf esdf(empty, EsdfParams{});
  const Pose truth = cameraPoseFromBody(Vec3(2.8, 1.8, 1.25), 0.55, kPitch);
  const DepthAlignment a = alignDepthToMap(f.render(truth), truth, camera(), empty, esdf, enabled());
  EXPECT_FALSE(a.applied);
  EXPECT_EQ(a.matches, 0);
}

TEST(DepthAlignmentTest, InvalidParamsAreRejected) {
  DepthAlignmentParams p;
  p.pixel_stride = 0;
  EXPECT_THROW(validateParams(p), ConfigError);
  p = DepthAlignmentParams{};
  p.prior_scale_sigma = 0.0;
  EXPECT_THROW(validateParams(p), ConfigError);
}

}  // namespace
}  // namespace parallax::map
