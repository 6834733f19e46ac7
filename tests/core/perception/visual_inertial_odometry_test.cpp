#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "core/perception/visual_inertial_odometry.h"
#include "drivers/sim/sim_world.h"
#include "tests/support/test_scenes.h"

namespace parallax::perception {
namespace {

// Flies one simulated drone with a scripted velocity command and feeds what its link delivers
// (telemetry and rendered frames, nothing else) to the VIO, stepping the simulated clock.
struct ScriptedVioFlight {
  struct Result {
    double final_error_m = 0.0;       // VIO position against the truth at the end
    double rms_error_m = 0.0;         // over every frame
    double dead_reckoning_error_m = 0.0;  // the readings integrated alone, at the end
    double max_yaw_error_rad = 0.0;
    int degraded_frames = 0;
    int frames = 0;
    int max_visible = 0;
    VioStats stats;
    std::vector<LoopClosure> loops;
    double error_before_first_loop_m = 0.0;  // the estimate's error on the frame before the first closure
  };

  static Result fly(const Vec3& start, double seconds, const std::function<VelocityCommand(double)>& command,
                    VioParams params = {}, double velocity_noise = 0.03, const Vec3& reading_bias = Vec3::Zero()) {
    sim::Scene scene = test::roomScene();
    scene.starts = {{start, 0.0}};
    sim::SimParams sp;
    sp.start_airborne = true;
    sp.sensors.velocity_noise_std_mps = velocity_noise;
    sim::SimWorld world(std::move(scene), sp, 1);
    sim::SimLink link(world, 0);
    VisualInertialOdometry vio(world.streamIntrinsics(), world.gimbalPitchDownRad(), VioStart{world.droneState(0).position_W}, params);
    Result out;
    Vec3 dead = world.droneState(0).position_W;
    std::optional<Telemetry> previous;
    double sum2 = 0.0;
    LinkInbox inbox;
    const double dt = 0.05;
    for (int k = 1; k * dt <= seconds + 1e-9; ++k) {
      const TimePoint now = TimePoint{} + fromSeconds(k * dt);
      VelocityCommand cmd = command(k * dt);
      cmd.stamp = now;
      link.send(cmd);
      world.tick(now);
      inbox.clear();
      link.poll(inbox);
      for (const Telemetry& t : inbox.telemetry) {
        if (previous) dead += 0.5 * (previous->velocity_W_mps + t.velocity_W_mps) * toSeconds(t.stamp - previous->stamp);
        previous = t;
        Telemetry biased = t;  // a velocity sensor off by a constant: the drift a loop must take out
        biased.velocity_W_mps += reading_bias;
        vio.addTelemetry(biased);
      }
      for (const CameraFrame& f : inbox.frames) {
        const std::size_t loops_before = vio.loopClosures().size();
        const auto before = vio.latest();
        vio.addFrame(f);
        if (loops_before == 0 && !vio.loopClosures().empty() && before) {
          out.error_before_first_loop_m = (before->position_W - world.droneState(0).position_W).norm();
        }
        const auto pose = vio.cameraPoseOfFrame(f.sequence);
        const auto truth = world.frameCameraPose(0, f.sequence);
        if (!pose || !truth) continue;
        sum2 += (pose->translation() - truth->translation()).squaredNorm();
        ++out.frames;
        const auto est = vio.latest();
        if (est && est->quality != OdometryQuality::kGood) ++out.degraded_frames;
        out.max_visible = std::max(out.max_visible, vio.stats().visible_landmarks);
      }
      if (const auto est = vio.latest()) {
        out.max_yaw_error_rad = std::max(out.max_yaw_error_rad, std::abs(angleDiff(est->yaw_rad, world.droneState(0).yaw_rad)));
      }
    }
    const Vec3 truth = world.droneState(0).position_W;
    out.final_error_m = (vio.latest()->position_W - truth).norm();
    out.dead_reckoning_error_m = (dead - truth).norm();
    out.rms_error_m = std::sqrt(sum2 / std::max(1, out.frames));
    out.stats = vio.stats();
    out.loops.assign(vio.loopClosures().begin(), vio.loopClosures().end());
    return out;
  }
};

TEST(VisualInertialOdometryTest, StraightFlightWithTheMotionInViewStaysAccurate) {
  // 2 m forward along +x towards the textured far wall, camera looking the way it flies.
  const auto r = ScriptedVioFlight::fly(Vec3(1.0, 2.0, 1.2), 6.0, [](double t) {
    VelocityCommand c;
    c.velocity_W_mps = Vec3(t < 4.5 ? 0.5 : 0.0, 0.0, 0.0);
    return c;
  });
  const double n = static_cast<double>(std::max<std::size_t>(1, r.stats.frames));
  std::printf("straight: final %.3f m, rms %.3f m, dead reckoning %.3f m, keyframes %zu, visible max %d, %.1f ms/frame "
              "(tracking %.1f, frame solve %.1f, window %.1f)\n",
              r.final_error_m, r.rms_error_m, r.dead_reckoning_error_m, r.stats.keyframes, r.max_visible, r.stats.total_ms / n,
              r.stats.tracking_ms / n, r.stats.frame_solve_ms / n, r.stats.window_solve_ms / n);
  EXPECT_GT(r.frames, 80);
  EXPECT_LT(r.final_error_m, 0.05);
  EXPECT_LT(r.rms_error_m, 0.05);
  EXPECT_LT(r.max_yaw_error_rad, 0.01);
  EXPECT_GT(r.max_visible, 40) << "landmarks constrain the pose";
  EXPECT_GE(r.stats.keyframes, 8u);
}

TEST(VisualInertialOdometryTest, CircleFlownAlongTheHeadingStaysAccurate) {
  // A full circle of radius 0.6 m, the heading along the motion (the paper's in-view flight).
  const double v = 0.3, w = 0.5;
  const auto r = ScriptedVioFlight::fly(Vec3(2.0, 1.5, 1.2), 2 * std::numbers::pi / w + 0.5, [&](double t) {
    VelocityCommand c;
    if (t > 2 * std::numbers::pi / w) return c;
    c.velocity_W_mps = Vec3(v * std::cos(w * t), v * std::sin(w * t), 0.0);
    c.yaw_rate_radps = w;
    return c;
  });
  std::printf("circle: final %.3f m, rms %.3f m, dead reckoning %.3f m, keyframes %zu, visible max %d, degraded %d/%d\n",
              r.final_error_m, r.rms_error_m, r.dead_reckoning_error_m, r.stats.keyframes, r.max_visible, r.degraded_frames, r.frames);
  EXPECT_GT(r.frames, 150);
  EXPECT_LT(r.final_error_m, 0.1);
  // 0.044 m with the frame prior carried from the last keyframe; 0.062 m when it was carried
  // from the previous frame (small corrections accumulated along the circle).
  EXPECT_LT(r.rms_error_m, 0.055);
  EXPECT_LE(r.final_error_m, r.dead_reckoning_error_m) << "the tracks must not make it worse than the readings alone";
}

TEST(VisualInertialOdometryTest, RotationOnTheSpotDegradesTheQuality) {
  // First a short forward leg to build landmarks, then a fast turn on the spot: the tracks
  // leave the image and the new ones have no parallax.
  const auto r = ScriptedVioFlight::fly(Vec3(1.0, 2.0, 1.2), 7.0, [](double t) {
    VelocityCommand c;
    if (t < 2.5) c.velocity_W_mps = Vec3(0.4, 0.0, 0.0);
    else if (t > 3.0) c.yaw_rate_radps = 1.2;
    return c;
  });
  std::printf("rotation: final %.3f m, degraded %d/%d frames\n", r.final_error_m, r.degraded_frames, r.frames);
  EXPECT_GT(r.degraded_frames, 20) << "pure rotation must show in the quality flag";
  EXPECT_LT(r.final_error_m, 0.1) << "the velocity readings still bound the drift";
}

TEST(VisualInertialOdometryTest, LandmarksAreRecognisedAfterATurnAndTheDriftIsTakenOut) {
  // A forward leg maps the far wall, then a full turn on the spot: every track is lost on the
  // way round and the readings alone carry the pose. Facing the wall again, the landmarks
  // mapped on the way in are recognised by their descriptors.
  auto command = [](double t) {
    VelocityCommand c;
    if (t < 2.5) c.velocity_W_mps = Vec3(0.5, 0.0, 0.0);
    else if (t > 3.0 && t < 3.0 + 2 * std::numbers::pi) c.yaw_rate_radps = 1.0;
    return c;
  };
  const double seconds = 3.0 + 2 * std::numbers::pi + 1.5;
  VioParams with;
  VioParams without;
  without.relocalisation.enabled = false;
  const auto r = ScriptedVioFlight::fly(Vec3(1.0, 2.0, 1.2), seconds, command, with, 0.06);
  const auto b = ScriptedVioFlight::fly(Vec3(1.0, 2.0, 1.2), seconds, command, without, 0.06);
  std::printf("turn: relocated %zu (recovered %zu), final %.3f m (without relocalisation %.3f, dead reckoning %.3f)\n",
              r.stats.relocated, r.stats.recovered, r.final_error_m, b.final_error_m, r.dead_reckoning_error_m);
  EXPECT_GT(r.stats.relocated, 10u) << "landmarks from before the turn come back";
  EXPECT_EQ(b.stats.relocated, 0u);
  EXPECT_LT(r.final_error_m, b.final_error_m);
}

TEST(VisualInertialOdometryTest, AReturnToAPlaceSeenBeforeClosesTheLoopAndTakesTheDriftOut) {
  // The far wall is mapped on a sideways leg (parallax: its landmarks are well placed and
  // kept when they leave the window); the drone turns round, flies back sideways facing the
  // other wall and turns again. Its velocity readings are off by 0.05 m/s sideways, so by the time it faces
  // the wall again the estimate has drifted further than relocalisation's search and gate
  // allow. The wall's landmarks, out of the window for more than min_age_s, close the loop.
  auto command = [](double t) {
    VelocityCommand c;
    const double turn = std::numbers::pi;  // at 1 rad/s
    if (t < 3.0) c.velocity_W_mps = Vec3(0.0, 0.4, 0.0);
    else if (t < 3.0 + turn) c.yaw_rate_radps = 1.0;
    else if (t < 6.0 + turn) c.velocity_W_mps = Vec3(0.0, -0.4, 0.0);
    else if (t < 6.0 + 2 * turn) c.yaw_rate_radps = 1.0;
    return c;
  };
  const double seconds = 6.0 + 2 * std::numbers::pi + 5.0;
  const Vec3 bias(0.0, 0.05, 0.0);
  VioParams with;
  with.loop_closure.enabled = true;
  with.loop_closure.min_age_s = 5.0;
  VioParams without = with;
  without.loop_closure.enabled = false;
  const auto r = ScriptedVioFlight::fly(Vec3(2.5, 1.4, 1.2), seconds, command, with, 0.03, bias);
  const auto b = ScriptedVioFlight::fly(Vec3(2.5, 1.4, 1.2), seconds, command, without, 0.03, bias);
  std::printf("loop: closures %zu, first shift %.3f m (error before it %.3f m), final %.3f m; without %.3f m\n",
              r.loops.size(), r.loops.empty() ? 0.0 : r.loops.front().shift_W.norm(), r.error_before_first_loop_m,
              r.final_error_m, b.final_error_m);
  ASSERT_FALSE(r.loops.empty()) << "the wall's landmarks must be recognised";
  EXPECT_TRUE(b.loops.empty());
  EXPECT_GT(b.final_error_m, 0.3) << "the scene must make a drift that needs a loop";
  EXPECT_LT(r.final_error_m, 0.5 * b.final_error_m);
  const LoopClosure& loop = r.loops.front();
  EXPECT_LT(loop.from, loop.to);
  EXPECT_GE(loop.inliers, with.loop_closure.min_inliers);
  EXPECT_NEAR(loop.shift_W.norm(), r.error_before_first_loop_m, 0.5 * r.error_before_first_loop_m)
      << "the jump is the drift the loop found";
  // Spread in time: nothing before `from`, all of it from `to` on.
  EXPECT_EQ(loop.correctionAt(loop.from - fromSeconds(1.0)), Vec3::Zero());
  EXPECT_EQ(loop.correctionAt(loop.to), loop.shift_W);
  EXPECT_NEAR((loop.correctionAt(loop.from + (loop.to - loop.from) / 2) - 0.5 * loop.shift_W).norm(), 0.0, 1e-9);
}

TEST(VisualInertialOdometryTest, BadParametersAreRejected) {
  VioParams p;
  p.window_keyframes = 1;
  EXPECT_THROW(validateParams(p), ConfigError);
  p = {};
  p.tracker.max_features = 2;
  EXPECT_THROW(validateParams(p), ConfigError);
  p = {};
  p.relocalisation.ratio = 1.5;
  EXPECT_THROW(validateParams(p), ConfigError);
  p = {};
  p.velocity_random_walk_m_per_sqrt_s = 0.0;  // readings without error would outvote every landmark
  EXPECT_THROW(validateParams(p), ConfigError);
  p = {};
  p.velocity_bias_mps = -0.01;
  EXPECT_THROW(validateParams(p), ConfigError);
  p = {};
  p.loop_closure.min_inliers = 2;  // two matches always agree on a centre
  EXPECT_THROW(validateParams(p), ConfigError);
}

}  // namespace
}  // namespace parallax::perception
