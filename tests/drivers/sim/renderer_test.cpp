#include <gtest/gtest.h>

#include <numbers>

#include "drivers/sim/renderer.h"
#include "tests/support/test_scenes.h"

namespace parallax::sim {
namespace {

geometry::CameraIntrinsics camera() { return geometry::CameraParams{}.intrinsics(); }

TEST(RendererTest, DepthOfAPlaneAtKnownDistanceWithinOneMillimetre) {
  const Scene scene = test::wallScene(5.0);
  const EmbreeRenderer r(scene, RenderParams{});
  // Camera at x = 1.3 looking along +x at the wall x = 5: z-depth is 3.7 m at every pixel
  // that sees the wall.
  const Pose T_W_C = cameraPoseFromBody(Vec3(1.3, 0.2, 1.5), 0.0, 0.0);
  DepthImage depth;
  r.render(T_W_C, camera(), nullptr, &depth, 0);
  int checked = 0;
  for (int y = 0; y < depth.height(); y += 7) {
    for (int x = 0; x < depth.width(); x += 7) {
      const float d = depth.at(x, y);
      // Pixels low in the image see the ground (z = 0) before the wall.
      const double ground_hit = 1.5 / ((y - camera().cy) / camera().fy);
      if (y > camera().cy && ground_hit < 3.7) {
        EXPECT_NEAR(d, ground_hit, 1e-3);
      } else {
        EXPECT_NEAR(d, 3.7, 1e-3) << x << "," << y;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000);
}

TEST(RendererTest, SilhouetteOfABoxMatchesItsProjection) {
  // Box spanning y in [-0.5, 0.5], z in [1, 2] with its front face at x = 4; camera at the
  // origin, 1.5 m high, looking along +x. No ground in the way above the horizon.
  const Scene scene = test::boxScene(Vec3(4, -0.5, 1.0), Vec3(5, 0.5, 2.0));
  const EmbreeRenderer r(scene, RenderParams{});
  const auto K = camera();
  const Pose T_W_C = cameraPoseFromBody(Vec3(0, 0, 1.5), 0.0, 0.0);
  DepthImage depth;
  r.render(T_W_C, K, nullptr, &depth, 0);
  // Front face projects to u in cx +- fx * 0.5 / 4, v in cy +- fy * 0.5 / 4.
  const double du = K.fx * 0.5 / 4.0, dv = K.fy * 0.5 / 4.0;
  int mismatches = 0, inside = 0;
  for (int y = 0; y < K.height; ++y) {
    for (int x = 0; x < K.width; ++x) {
      const double ux = std::abs(x - K.cx), vy = std::abs(y - K.cy);
      if (ux > du + 1 || vy > dv + 1) {
        // Outside the silhouette: nothing closer than the far ground, never 4 m at the horizon.
        if (y < K.cy && depth.at(x, y) > 0.0f) ++mismatches;
        continue;
      }
      if (ux < du - 1 && vy < dv - 1) {
        ++inside;
        if (std::abs(depth.at(x, y) - 4.0f) > 1e-3f) ++mismatches;
      }
    }
  }
  EXPECT_GT(inside, 3000);
  EXPECT_EQ(mismatches, 0);
}

TEST(RendererTest, EveryPixelOfAnOddSizedImageIsItsOwnRay) {
  // Rays go in packets of neighbouring pixels: a width that is no multiple of the packet leaves
  // a short packet at the end of each row. Each pixel must still be the cast of its own ray.
  const Scene scene = test::boxScene(Vec3(3, -0.6, 0.8), Vec3(3.8, 0.4, 1.9));
  RenderParams params;
  params.threads = 2;
  const EmbreeRenderer r(scene, params);
  geometry::CameraIntrinsics K = camera();
  K.width = 61;
  K.height = 23;
  K.cx = 30.5;
  K.cy = 11.5;
  K.fx = K.fy = 40.0;
  const Pose T_W_C = cameraPoseFromBody(Vec3(0.2, 0.1, 1.4), 0.15, 0.0);
  DepthImage depth;
  RgbImage rgb;
  r.render(T_W_C, K, &rgb, &depth, 9);
  ASSERT_EQ(depth.width(), 61);
  int hits = 0, sky = 0;
  for (int y = 0; y < K.height; ++y) {
    for (int x = 0; x < K.width; ++x) {
      const Vec3 d_C((x - K.cx) / K.fx, (y - K.cy) / K.fy, 1.0);
      const auto distance = r.castRay(T_W_C.translation(), T_W_C.linear() * d_C.normalized(), 100.0);
      if (!distance) {
        EXPECT_EQ(depth.at(x, y), 0.0f) << x << "," << y;
        ++sky;
        continue;
      }
      EXPECT_NEAR(depth.at(x, y), *distance / d_C.norm(), 1e-4) << x << "," << y;
      ++hits;
    }
  }
  EXPECT_GT(hits, 200);  // the box and the ground
  EXPECT_GT(sky, 200);   // and the sky above them
}

TEST(RendererTest, ImagesAreReproducibleForASeedAndNoisyAcrossSeeds) {
  const Scene scene = test::wallScene(4.0);
  const EmbreeRenderer r(scene, RenderParams{});
  const Pose T_W_C = cameraPoseFromBody(Vec3(0, 0, 1.0), 0.2, 0.1);
  RgbImage a, b, c;
  r.render(T_W_C, camera(), &a, nullptr, 42);
  r.render(T_W_C, camera(), &b, nullptr, 42);
  r.render(T_W_C, camera(), &c, nullptr, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  RenderParams single;
  single.threads = 1;
  const EmbreeRenderer r1(scene, single);
  RgbImage d;
  r1.render(T_W_C, camera(), &d, nullptr, 42);
  EXPECT_EQ(a, d) << "the image must not depend on the thread count";
}

TEST(RendererTest, RichTextureHasMoreContrastThanWeak) {
  Scene rich = test::wallScene(3.0);
  Scene weak = rich;
  weak.meshes[0].texture = TextureKind::kWeak;
  RenderParams p;
  p.image_noise_std_dn = 0.0;
  auto stddev = [&](const Scene& s) {
    const EmbreeRenderer r(s, p);
    RgbImage img;
    r.render(cameraPoseFromBody(Vec3(0, 0, 1.5), 0.0, 0.0), camera(), &img, nullptr, 0);
    double sum = 0, sq = 0;
    int n = 0;
    for (int y = 100; y < 200; ++y) {
      for (int x = 100; x < 540; ++x) {
        const double g = img.at(x, y, 1);
        sum += g;
        sq += g * g;
        ++n;
      }
    }
    return std::sqrt(sq / n - (sum / n) * (sum / n));
  };
  EXPECT_GT(stddev(rich), 4.0 * stddev(weak));
}

TEST(RendererTest, DistanceToSurfaceAndRayCastAreExact) {
  const Scene scene = test::boxScene(Vec3(2, -1, 0), Vec3(3, 1, 2));
  const EmbreeRenderer r(scene, RenderParams{});
  EXPECT_NEAR(r.distanceToSurface(Vec3(1.5, 0, 1), 5.0), 0.5, 1e-5);   // face of the box
  EXPECT_NEAR(r.distanceToSurface(Vec3(0, 0, 0.7), 5.0), 0.7, 1e-5);   // ground
  EXPECT_NEAR(r.distanceToSurface(Vec3(0, 0, 4.0), 1.0), 1.0, 1e-9);   // capped at the radius
  const auto hit = r.castRay(Vec3(0, 0, 1), Vec3::UnitX(), 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(*hit, 2.0, 1e-5);
  EXPECT_FALSE(r.castRay(Vec3(0, 0, 1), Vec3::UnitZ(), 10.0));
}

}  // namespace
}  // namespace parallax::sim
