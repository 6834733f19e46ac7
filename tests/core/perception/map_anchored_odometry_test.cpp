// A visual odometry held to the map it builds (core/perception/map_anchored_odometry.h): the
// room's corner mapped from true poses, then an odometry whose frame has drifted hands over
// the landmarks it sees in that frame.

#include <gtest/gtest.h>

#include <memory>

#include "core/common/errors.h"
#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"
#include "core/perception/map_anchored_odometry.h"
#include "drivers/sim/renderer.h"
#include "tests/support/test_scenes.h"

namespace parallax::perception {
namespace {

constexpr double kPitch = 0.3;  // the gimbal looks down a little: the floor is in view
const Vec3 kBody(2.5, 1.5, 1.2);
constexpr double kYaw = 0.6;    // towards the corner: both walls in view

geometry::CameraIntrinsics camera() { return geometry::CameraParams{}.intrinsics(); }

struct MappedCorner {
  map::OccupancyMap map{Vec3(-0.5, -0.5, -0.3), Vec3(6.5, 4.5, 2.8), map::OccupancyMapParams{}};
  sim::Scene scene = test::roomScene();
  sim::EmbreeRenderer renderer{scene, sim::RenderParams{}};
  std::unique_ptr<map::Esdf> esdf;
  MappedCorner() {
    for (const double yaw : {0.3, 0.6, 0.9}) {
      const Pose T = cameraPoseFromBody(kBody, yaw, kPitch);
      const DepthImage depth = render(T);
      for (int k = 0; k < 2; ++k) map.insertDepth(depth, T, camera());
    }
    esdf = std::make_unique<map::Esdf>(map, map::EsdfParams{});
    esdf->recomputeAll();
  }
  DepthImage render(const Pose& T) {
    DepthImage depth;
    renderer.render(T, camera(), nullptr, &depth, 0);
    return depth;
  }
  // Surface points a VIO would have triangulated, seen from `T` (every 40th pixel).
  std::vector<Vec3> landmarks(const Pose& T) {
    const DepthImage depth = render(T);
    const geometry::PinholeCamera cam(camera());
    std::vector<Vec3> points;
    for (int v = 20; v < depth.height(); v += 40)
      for (int u = 20; u < depth.width(); u += 40) {
        const float z = depth.at(u, v);
        if (z > 0.0f && z < 6.0f) points.push_back(T * cam.backProject(u, v, z));
      }
    return points;
  }
};

// A VIO whose whole frame is off by `drift`: its poses and its landmarks alike.
class DriftedOdometry final : public perception::Odometry {
 public:
  DriftedOdometry(const Pose& T_W_C, std::vector<Vec3> landmarks, const Vec3& drift)
      : T_W_C_(T_W_C), landmarks_(std::move(landmarks)), drift_(drift) {}
  std::string_view name() const override { return "drifted"; }
  void addTelemetry(const Telemetry&) override {}
  void addFrame(const CameraFrame& frame) override { last_ = frame; }
  std::optional<perception::OdometryEstimate> latest() const override {
    perception::OdometryEstimate e;
    e.stamp = last_.stamp;
    e.position_W = kBody + drift_;
    e.yaw_rad = kYaw;
    return e;
  }
  std::optional<Pose> cameraPoseOfFrame(std::uint64_t) const override {
    Pose T = T_W_C_;
    T.translation() += drift_;
    return T;
  }
  std::optional<perception::TrackedStructure> trackedStructure() const override {
    perception::TrackedStructure s;
    s.keyframe_sequence = last_.sequence;
    s.stamp = last_.stamp;
    s.camera_centre_W = T_W_C_.translation() + drift_;
    for (const Vec3& p : landmarks_) s.points_W.push_back(p + drift_);
    return s;
  }

 private:
  Pose T_W_C_;
  std::vector<Vec3> landmarks_;
  Vec3 drift_;
  CameraFrame last_;
};

// The VIO seeing the corner from `T` with its frame off by `drift`, held to the corner's map.
MapAnchoredOdometry anchored(MappedCorner& f, const Pose& T, const Vec3& drift, const MapAnchorParams& params) {
  return MapAnchoredOdometry(std::make_unique<DriftedOdometry>(T, f.landmarks(T), drift), f.map, *f.esdf, params);
}

MapAnchorParams enabled() {
  MapAnchorParams p;
  p.enabled = true;
  return p;
}

CameraFrame frameAt(double t_s, std::uint64_t sequence) {
  CameraFrame f;
  f.stamp = TimePoint{} + fromSeconds(t_s);
  f.sequence = sequence;
  return f;
}

// The start (the offset's uncertainty grows from it), then one keyframe `t_s` later.
void startThenRegisterAt(MapAnchoredOdometry& odometry, double t_s) {
  odometry.addFrame(frameAt(0.0, 1));
  odometry.addFrame(frameAt(t_s, 2));
}

TEST(MapAnchoredOdometryTest, ADriftedVioIsPulledBackOntoTheMappedSurfaces) {
  MappedCorner f;
  const Pose truth = cameraPoseFromBody(kBody, kYaw, kPitch);
  const Vec3 drift(0.15, -0.12, 0.0);
  MapAnchoredOdometry odometry = anchored(f, truth, drift, enabled());
  odometry.addFrame(frameAt(0.0, 1));  // the start: the offset's uncertainty grows from here
  for (int k = 1; k <= 20; ++k) odometry.addFrame(frameAt(60.0 + 2.0 * k, 1 + k));
  EXPECT_GT(odometry.stats().applied, 3);
  // Every output carries the correction: the body, a frame's camera, the structure.
  EXPECT_LT((odometry.latest()->position_W - kBody).norm(), 0.03) << odometry.offset().transpose();
  EXPECT_LT((odometry.cameraPoseOfFrame(7)->translation() - truth.translation()).norm(), 0.03);
  EXPECT_LT((odometry.trackedStructure()->camera_centre_W - truth.translation()).norm(), 0.03);
  EXPECT_EQ(odometry.offset().z(), 0.0);  // the barometer's
}

TEST(MapAnchoredOdometryTest, NoStepMovesTheEstimateMoreThanItsLimit) {
  // A jump of the estimate would be a jump of the controller's error: the offset creeps.
  MappedCorner f;
  const Pose truth = cameraPoseFromBody(kBody, kYaw, kPitch);
  MapAnchorParams params = enabled();
  params.max_step_m = 0.02;
  MapAnchoredOdometry odometry = anchored(f, truth, Vec3(0.2, 0.0, 0.0), params);
  startThenRegisterAt(odometry, 100.0);
  EXPECT_EQ(odometry.stats().applied, 1);
  EXPECT_NEAR(odometry.offset().norm(), 0.02, 1e-9);
}

TEST(MapAnchoredOdometryTest, AnEarlyLargeMismatchIsNotBelievedButALateOneIs) {
  // Right after the known start the drift cannot be 0.25 m: such a fit is a wrong match (the
  // innovation gate). After minutes of flight it can.
  MappedCorner f;
  const Pose truth = cameraPoseFromBody(kBody, kYaw, kPitch);
  MapAnchoredOdometry odometry = anchored(f, truth, Vec3(0.0, 0.25, 0.0), enabled());
  startThenRegisterAt(odometry, 2.0);
  EXPECT_EQ(odometry.stats().gated, 2);  // at the start and 2 s later
  EXPECT_EQ(odometry.offset().norm(), 0.0);
  odometry.addFrame(frameAt(400.0, 3));
  EXPECT_EQ(odometry.stats().applied, 1);
  EXPECT_LT(odometry.offset().y(), -0.01);
}

TEST(MapAnchoredOdometryTest, LandmarksInUnmappedSpaceChangeNothing) {
  MappedCorner f;
  // The opposite corner: nothing mapped there.
  const Pose elsewhere = cameraPoseFromBody(Vec3(3.0, 2.5, 1.25), kYaw + M_PI, kPitch);
  MapAnchoredOdometry odometry = anchored(f, elsewhere, Vec3(0.1, 0.1, 0.0), enabled());
  startThenRegisterAt(odometry, 100.0);
  EXPECT_EQ(odometry.stats().too_few, 2);
  EXPECT_EQ(odometry.offset().norm(), 0.0);
}

TEST(MapAnchoredOdometryTest, OffByDefaultItPassesTheEstimatesThrough) {
  MappedCorner f;
  const Pose truth = cameraPoseFromBody(kBody, kYaw, kPitch);
  MapAnchoredOdometry odometry = anchored(f, truth, Vec3(0.15, 0.0, 0.0), MapAnchorParams{});
  startThenRegisterAt(odometry, 100.0);
  EXPECT_EQ(odometry.stats().registrations, 0);
  EXPECT_NEAR(odometry.latest()->position_W.x(), kBody.x() + 0.15, 1e-12);
}

TEST(MapAnchoredOdometryTest, InvalidParamsAreRejected) {
  MapAnchorParams p;
  p.max_step_m = 0.0;
  EXPECT_THROW(validateParams(p), ConfigError);
  p = MapAnchorParams{};
  p.fit.min_matches = 0;
  EXPECT_THROW(validateParams(p), ConfigError);
}

}  // namespace
}  // namespace parallax::perception
