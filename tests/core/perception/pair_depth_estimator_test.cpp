#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/perception/pair_depth_estimator.h"
#include "drivers/sim/renderer.h"
#include "tests/support/test_scenes.h"

namespace parallax::perception {
namespace {

geometry::CameraIntrinsics camera() { return geometry::CameraParams{}.intrinsics(); }

TEST(TriangulationTest, RecoversExactCorrespondences) {
  const Pose T_other_ref = Pose(Eigen::Translation3d(-0.5, 0.1, 0.05) * Eigen::AngleAxisd(0.1, Vec3::UnitY()));
  for (const Vec3& X : {Vec3(0.2, -0.3, 3.0), Vec3(-1.0, 0.5, 6.0), Vec3(0.0, 0.0, 1.0)}) {
    const Vec3 Xo = T_other_ref * X;
    const auto t = triangulate(X.head<2>() / X.z(), Xo.head<2>() / Xo.z(), T_other_ref, 3, 459.0);
    ASSERT_TRUE(t);
    EXPECT_LT((t->point_ref - X).norm(), 1e-9);
    EXPECT_LT(t->reprojection_px, 1e-6);
    EXPECT_GT(t->angle_rad, 0.0);
  }
}

TEST(TriangulationTest, NoisyCorrespondencesStayWithinTheExpectedDepthError) {
  // sigma_Z ~ Z^2 sigma_d / (f b): Z = 3 m, b = 0.5 m, f = 459 px, sigma_d = 0.5 px -> 2 cm.
  const Pose T_other_ref = Pose(Eigen::Translation3d(-0.5, 0.0, 0.0));
  std::mt19937 rng(3);
  std::normal_distribution<double> px(0.0, 0.5 / 459.0);
  double sum2 = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Vec3 X(0.3, -0.2, 3.0);
    const Vec3 Xo = T_other_ref * X;
    const auto t = triangulate(X.head<2>() / X.z() + Eigen::Vector2d(px(rng), px(rng)),
                               Xo.head<2>() / Xo.z() + Eigen::Vector2d(px(rng), px(rng)), T_other_ref, 3, 459.0);
    ASSERT_TRUE(t);
    sum2 += std::pow(t->point_ref.z() - 3.0, 2);
  }
  const double rms = std::sqrt(sum2 / n);
  EXPECT_LT(rms, 0.04);
  EXPECT_GT(rms, 0.01);  // the noise is really there
}

TEST(TriangulationTest, RejectsPointsBehindTheCameras) {
  const Pose T_other_ref = Pose(Eigen::Translation3d(-0.5, 0.0, 0.0));
  // Rays that converge behind the reference camera.
  EXPECT_FALSE(triangulate(Eigen::Vector2d(-0.2, 0.0), Eigen::Vector2d(0.2, 0.0), T_other_ref, 3, 459.0));
}

struct RenderedPair {
  RgbImage a, b;
  DepthImage truth;
  Pose T_a, T_b;
};

RenderedPair renderPair(const sim::Scene& scene, const Pose& T_a, const Pose& T_b) {
  const sim::EmbreeRenderer r(scene, sim::RenderParams{});
  RenderedPair p{{}, {}, {}, T_a, T_b};
  r.render(T_a, camera(), &p.a, &p.truth, 1);
  r.render(T_b, camera(), &p.b, nullptr, 2);
  return p;
}

TEST(PairDepthEstimatorTest, DepthOfARenderedWallFromALateralPair) {
  // The wall x = 5, seen from x = 2 (3 m) by two views 0.5 m apart.
  const auto p = renderPair(test::wallScene(5.0), cameraPoseFromBody(Vec3(2.0, 0.0, 1.5), 0.0, 0.0),
                            cameraPoseFromBody(Vec3(2.0, -0.5, 1.5), 0.0, 0.0));
  const PairDepthEstimator est(camera(), PairDepthParams{});
  const PairDepth d = est.estimate(p.a, p.T_a, p.b, p.T_b);
  std::vector<double> rel;
  std::size_t bad = 0;
  for (int v = 0; v < d.depth.height(); ++v)
    for (int u = 0; u < d.depth.width(); ++u) {
      const float z = d.depth.at(u, v), t = p.truth.at(u, v);
      if (z <= 0.0f || !(t > 0.0f) || !std::isfinite(t)) continue;
      rel.push_back(std::abs(z - t) / t);
      bad += std::abs(z - t) > 0.1 * t;
    }
  ASSERT_GT(rel.size(), d.depth.size() / 2) << "density below 50 %";
  std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
  std::printf("wall at 3 m, 0.5 m baseline: density %.1f %%, median relative error %.3f %%, flow %.0f ms, triangulation %.0f ms\n",
              100.0 * double(rel.size()) / double(d.depth.size()), 100.0 * rel[rel.size() / 2], d.flow_ms, d.triangulation_ms);
  EXPECT_LT(rel[rel.size() / 2], 0.01) << "median relative depth error";
  EXPECT_LT(double(bad) / double(rel.size()), 0.05) << "share of pixels off by more than 10 %";
}

// A box whose front face is 2 m in front of cameras at x = 1.5, before a wall at x = 6.
sim::Scene boxBeforeTheWall() {
  sim::Scene scene = test::wallScene(6.0);
  sim::MeshBuilder box;
  box.box(Vec3(3.5, -0.4, 1.0), Vec3(4.0, 0.4, 2.0));
  scene.meshes.push_back(box.build("box"));
  return scene;
}

struct FaceAccuracy {
  int pixels = 0;      // sampled pixels that see the face and got a depth
  double share = 0.0;  // of those, within the tolerance
};

// Every 4th pixel whose true depth is `face_m` (the box's front face).
FaceAccuracy faceAccuracy(const PairDepth& d, const DepthImage& truth, float face_m, float tolerance_m) {
  FaceAccuracy a;
  int good = 0;
  for (int v = 0; v < d.depth.height(); v += 4)
    for (int u = 0; u < d.depth.width(); u += 4) {
      if (std::abs(truth.at(u, v) - face_m) > 1e-3f || d.depth.at(u, v) <= 0.0f) continue;
      ++a.pixels;
      good += std::abs(d.depth.at(u, v) - face_m) < tolerance_m;
    }
  a.share = a.pixels > 0 ? double(good) / a.pixels : 0.0;
  return a;
}

TEST(PairDepthEstimatorTest, DepthOfABoxInFrontOfTheWall) {
  const auto p = renderPair(boxBeforeTheWall(), cameraPoseFromBody(Vec3(1.5, 0.2, 1.5), 0.0, 0.0),
                            cameraPoseFromBody(Vec3(1.5, -0.4, 1.6), 0.05, 0.0));
  const PairDepth d = PairDepthEstimator(camera(), PairDepthParams{}).estimate(p.a, p.T_a, p.b, p.T_b);
  const FaceAccuracy a = faceAccuracy(d, p.truth, 2.0f, 0.05f);
  ASSERT_GT(a.pixels, 200);
  EXPECT_GT(a.share, 0.9);
}

// 3000 points 1.5-6 m away seen in both views, 0.3 px of noise (f = 459 px), normalised.
std::vector<Correspondence> noisyCorrespondences(const Pose& T_other_ref, std::mt19937& rng) {
  std::uniform_real_distribution<double> coord(-1.0, 1.0), depth(1.5, 6.0);
  std::normal_distribution<double> px(0.0, 0.3 / 459.0);
  std::vector<Correspondence> c;
  for (int i = 0; i < 3000; ++i) {
    const double z = depth(rng);
    const Vec3 X(coord(rng) * 0.6 * z, coord(rng) * 0.45 * z, z);
    const Vec3 Xo = T_other_ref * X;
    c.push_back({X.head<2>() / X.z() + Eigen::Vector2d(px(rng), px(rng)), Xo.head<2>() / Xo.z() + Eigen::Vector2d(px(rng), px(rng))});
  }
  return c;
}

TEST(BaselineRefinementTest, RecoversTheDirectionFromNoisyCorrespondences) {
  // Points 1.5-6 m away, a 0.8 m baseline; the odometry's direction is 6 degrees off.
  const Pose T_other_ref = Pose(Eigen::Translation3d(-0.8, 0.05, 0.1) * Eigen::AngleAxisd(0.2, Vec3::UnitY()));
  std::mt19937 rng(5);
  std::vector<Correspondence> c = noisyCorrespondences(T_other_ref, rng);
  // A tenth of the flow is wrong (repeated texture): the Huber weights must hold.
  std::uniform_real_distribution<double> wrong(-0.05, 0.05);
  for (std::size_t i = 0; i < c.size(); i += 10) c[i].other += Eigen::Vector2d(wrong(rng), wrong(rng));
  const Vec3 truth = T_other_ref.translation().normalized();
  const Vec3 prior = Eigen::AngleAxisd(6.0 * std::numbers::pi / 180.0, Vec3::UnitZ()) * T_other_ref.translation();
  // The rotation exact, as the test builds it: held (the default), the direction comes back to
  // 0.3°; refined along, it has three more unknowns and comes back nearly as far.
  BaselineRefinementParams refine_rotation;
  refine_rotation.rotation_sigma_deg = 0.5;
  for (const auto& [params, tolerance_deg] : {std::pair{BaselineRefinementParams{}, 0.3}, std::pair{refine_rotation, 0.4}}) {
    const auto refined = refineBaselineDirection(c, T_other_ref.linear(), prior, 459.0, params);
    ASSERT_TRUE(refined);
    const double error_deg = std::acos(std::clamp(refined->direction.dot(truth), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    EXPECT_LT(error_deg, tolerance_deg) << "rotation_sigma_deg " << params.rotation_sigma_deg;
  }
}

TEST(BaselineRefinementTest, ARotationErrorIsRefinedInsteadOfBendingTheDirection) {
  // The odometry's relative rotation 0.5° off (the VIO's is up to 0.9° over a hop), its
  // direction right: held fixed, the rotation error turns the fitted direction; refined under
  // its prior, both come out right.
  const Pose T_other_ref = Pose(Eigen::Translation3d(-0.8, 0.05, 0.1) * Eigen::AngleAxisd(0.2, Vec3::UnitY()));
  std::mt19937 rng(11);
  const std::vector<Correspondence> c = noisyCorrespondences(T_other_ref, rng);
  const Mat3 R_odometry = Eigen::AngleAxisd(0.5 * std::numbers::pi / 180.0, Vec3(0.3, 1.0, 0.2).normalized()) * T_other_ref.linear();
  const Vec3 truth = T_other_ref.translation().normalized();
  auto degrees = [](double rad) { return rad * 180.0 / std::numbers::pi; };
  auto directionError = [&](const RefinedRelativePose& p) { return degrees(std::acos(std::clamp(p.direction.dot(truth), -1.0, 1.0))); };

  const auto held = refineBaselineDirection(c, R_odometry, T_other_ref.translation(), 459.0, BaselineRefinementParams{});
  BaselineRefinementParams refine_rotation;
  refine_rotation.rotation_sigma_deg = 0.5;
  const auto refined = refineBaselineDirection(c, R_odometry, T_other_ref.translation(), 459.0, refine_rotation);
  ASSERT_TRUE(held && refined);
  const double rotation_error = degrees(Eigen::AngleAxisd(refined->R_other_ref * T_other_ref.linear().transpose()).angle());
  std::printf("rotation 0.5 deg off: direction %.2f deg off with R held, %.2f deg with R refined (R %.3f deg off)\n",
              directionError(*held), directionError(*refined), rotation_error);
  EXPECT_GT(directionError(*held), 0.3);
  EXPECT_LT(directionError(*refined), 0.5 * directionError(*held));
  EXPECT_LT(rotation_error, 0.1);
}

TEST(BaselineRefinementTest, NoParallaxLeavesTheOdometrysDirection) {
  // Every point at infinity: the correspondences say nothing about the baseline.
  const Pose T_other_ref = Pose(Eigen::Translation3d(-0.5, 0.0, 0.0));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-0.5, 0.5);
  std::normal_distribution<double> px(0.0, 0.3 / 459.0);
  std::vector<Correspondence> c;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d x(coord(rng), coord(rng));
    c.push_back({x, x + Eigen::Vector2d(px(rng), px(rng))});
  }
  EXPECT_FALSE(refineBaselineDirection(c, Mat3::Identity(), T_other_ref.translation(), 459.0, BaselineRefinementParams{}));
  EXPECT_FALSE(refineBaselineDirection(std::span(c).first(100), Mat3::Identity(), T_other_ref.translation(), 459.0,
                                       BaselineRefinementParams{}))
      << "too few correspondences";
}

TEST(PairDepthEstimatorTest, AnOdometryErrorInThePairsBaselineIsCorrectedFromTheImages) {
  // The box of the test above, but the second view's pose is 6 cm off along the optical axis
  // and 4 cm vertically (a pair's hop of 10-25 s drifts that much), a 0.6 m baseline.
  const auto p = renderPair(boxBeforeTheWall(), cameraPoseFromBody(Vec3(1.5, 0.2, 1.5), 0.0, 0.0),
                            cameraPoseFromBody(Vec3(1.5, -0.4, 1.5), 0.0, 0.0));
  const Pose T_b_odometry = cameraPoseFromBody(Vec3(1.56, -0.4, 1.54), 0.0, 0.0);
  auto boxShare = [&](const PairDepth& d) { return faceAccuracy(d, p.truth, 2.0f, 0.05f).share; };
  PairDepthParams off, on;
  off.baseline.enabled = false;
  on.baseline.enabled = true;
  const PairDepth without = PairDepthEstimator(camera(), off).estimate(p.a, p.T_a, p.b, T_b_odometry);
  const PairDepth with = PairDepthEstimator(camera(), on).estimate(p.a, p.T_a, p.b, T_b_odometry);
  std::printf("box at 2 m, baseline 6 cm + 4 cm off: within 5 cm %.1f %% without, %.1f %% with the refinement (turned %.1f deg)\n",
              100.0 * boxShare(without), 100.0 * boxShare(with), with.baseline_correction_deg.value_or(-1.0));
  ASSERT_TRUE(with.baseline_correction_deg);
  EXPECT_GT(*with.baseline_correction_deg, 3.0);
  EXPECT_GT(boxShare(with), 0.9);
  EXPECT_LT(boxShare(without), 0.5) << "the error must matter, or the test shows nothing";
}

TEST(PairDepthEstimatorTest, APairWithoutParallaxGivesNoDepth) {
  // Pure rotation: no baseline, nothing to triangulate; the angle gate rejects every pixel.
  const auto p = renderPair(test::wallScene(5.0), cameraPoseFromBody(Vec3(2.0, 0.0, 1.5), 0.0, 0.0),
                            cameraPoseFromBody(Vec3(2.0, 0.0, 1.5), 0.15, 0.0));
  const PairDepth d = PairDepthEstimator(camera(), PairDepthParams{}).estimate(p.a, p.T_a, p.b, p.T_b);
  EXPECT_LT(double(d.valid) / double(d.depth.size()), 0.01);
}

TEST(PairDepthEstimatorTest, TheSkyAndFarSurfacesBecomeFreeRaysAndNothingNearDoes) {
  // Outdoors, a level camera: a textured box 4 m ahead reaching above the horizon, the ground
  // below and the sky over both. The sky has no texture and the far ground too little parallax
  // to triangulate; both must come out as +inf (free rays), and nothing nearer than the map's
  // 4.5 m rays may.
  sim::Scene scene = test::boxScene(Vec3(4.0, -1.0, 0.0), Vec3(4.5, 1.0, 2.5));
  const auto p = renderPair(scene, cameraPoseFromBody(Vec3(0.0, 0.2, 1.0), 0.0, 0.0),
                            cameraPoseFromBody(Vec3(0.0, -0.3, 1.0), 0.0, 0.0));
  const PairDepth d = PairDepthEstimator(camera(), PairDepthParams{}).estimate(p.a, p.T_a, p.b, p.T_b);
  const geometry::CameraIntrinsics k = camera();
  const Mat3 R = p.T_a.linear();
  std::size_t sky_truth = 0, sky_found = 0, near_free = 0, far_ground = 0;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const float truth = p.truth.at(u, v);
      const bool is_sky = !(truth > 0.0f);  // the renderer's ray hit nothing
      const bool free_ray = std::isinf(d.depth.at(u, v));
      const Vec3 ray = R * Vec3((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      if (is_sky && ray.normalized().z() > std::sin(5.0 * std::numbers::pi / 180.0)) {
        ++sky_truth;
        sky_found += free_ray;
      }
      near_free += free_ray && !is_sky && truth < 4.5f;
      far_ground += free_ray && !is_sky && truth > 5.0f;
    }
  std::printf("sky: %zu of %zu sky pixels (above 5 deg) free, far %zu (ground beyond 5 m %zu), near surfaces claimed free %zu\n",
              sky_found, sky_truth, d.far, far_ground, near_free);
  ASSERT_GT(sky_truth, 20000u);
  EXPECT_GT(double(sky_found) / double(sky_truth), 0.95);
  EXPECT_GE(d.sky, sky_found) << "every masked pixel is counted";
  EXPECT_GT(far_ground, 5000u) << "the far ground is free within range";
  EXPECT_EQ(near_free, 0u) << "a free ray through a near surface would carve it away";

  PairDepthParams off;
  off.sky.enabled = false;
  off.far_free = false;
  const PairDepth none = PairDepthEstimator(camera(), off).estimate(p.a, p.T_a, p.b, p.T_b);
  EXPECT_EQ(none.sky + none.far, 0u);
}

TEST(DepthEdgesTest, PixelsAtADepthStepAreDroppedAndASlantedSurfaceIsKept) {
  // Left half a jamb at 2 m, right half a wall at 5 m; below, a floor whose depth grows 1 % per row.
  DepthImage d(40, 40, 1, 0.0f);
  for (int v = 0; v < 20; ++v)
    for (int u = 0; u < 40; ++u) d.at(u, v) = u < 20 ? 2.0f : 5.0f;
  for (int v = 20; v < 40; ++v)
    for (int u = 0; u < 40; ++u) d.at(u, v) = 3.0f * (1.0f + 0.01f * float(v - 20));
  d.at(5, 5) = std::numeric_limits<float>::infinity();  // a free ray beside the jamb
  const std::size_t dropped = dropDepthEdges(d, 2, 0.1);
  EXPECT_EQ(d.at(18, 5), 0.0f) << "2 px from the step";
  EXPECT_EQ(d.at(21, 5), 0.0f);
  EXPECT_GT(d.at(22, 5), 0.0f) << "3 px from the step";
  EXPECT_EQ(d.at(7, 5), 0.0f) << "beside a free ray";
  EXPECT_TRUE(std::isinf(d.at(5, 5))) << "free rays stay";
  EXPECT_GT(d.at(12, 5), 0.0f) << "the jamb's face stays";
  EXPECT_GT(d.at(30, 10), 0.0f) << "the wall's face stays";
  EXPECT_GT(d.at(10, 30), 0.0f) << "the slanted floor stays";
  // Columns 18-21 of rows 0-17, rows 18-21 where jamb and wall meet the floor (all 40
  // columns), and the 24 pixels around the free ray.
  EXPECT_EQ(dropped, 4u * 18u + 4u * 40u + 24u);
}

TEST(PairDepthEstimatorTest, RequestsWithoutImagesFailWithAReason) {
  PairDepthEstimator est(camera(), PairDepthParams{});
  DepthRequest r;
  r.id = 7;
  est.submit(r);
  const auto results = est.takeResults();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].status, DepthStatus::kNoImage);
  EXPECT_EQ(results[0].request_id, 7u);
  EXPECT_FALSE(results[0].detail.empty());
}

// Measured: a three-drone mission died on `I0.sameSize(I1)` inside DIS when one view was the
// stream's smaller image. Views that do not fit the camera fail their request with a reason.
TEST(PairDepthEstimatorTest, ViewsOfDifferentSizesFailTheirRequestAlone) {
  PairDepthEstimator est(camera(), PairDepthParams{});
  const geometry::CameraIntrinsics k = camera();
  DepthRequest r;
  r.id = 3;
  r.reference.frame = {TimePoint{}, 1, std::make_shared<const RgbImage>(k.width, k.height, 3)};
  r.other.frame = {TimePoint{}, 2, std::make_shared<const RgbImage>(k.width / 2, k.height / 2, 3)};
  est.submit(r);
  r.id = 4;
  r.other.frame.rgb = std::make_shared<const RgbImage>(k.width, k.height, 3);  // blank, the right size: runs
  est.submit(r);
  const auto results = est.takeResults();
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].status, DepthStatus::kInvalidViews);
  EXPECT_NE(results[0].detail.find("320x240"), std::string::npos) << results[0].detail;
  EXPECT_EQ(results[1].status, DepthStatus::kNoDepth) << "blank views have no texture to match";
}

}  // namespace
}  // namespace parallax::perception
