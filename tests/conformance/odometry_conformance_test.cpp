// The Odometry contract (core/perception/odometry.h), held by every implementation: the
// oracle, the visual-inertial odometry, the VIO held to the map, and the shadowed pair.
//   - nothing is known of a frame it never saw;
//   - once it has had a drone's readings and frames, it has a finite estimate near the drone,
//     and a camera pose for a recent frame;
//   - estimates never go back in time; loop closures are only ever added;
//   - a reading with NaN in it is refused (an exception the agent counts) or ignored, and the
//     readings after it are used as before.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "core/exploration/exploration_map.h"
#include "core/perception/map_anchored_odometry.h"
#include "core/perception/shadow_odometry.h"
#include "core/perception/visual_inertial_odometry.h"
#include "drivers/sim/oracle_perception.h"
#include "drivers/sim/sim_world.h"
#include "tests/support/test_scenes.h"

namespace parallax {
namespace {

using perception::Odometry;

sim::SimParams hovering() {
  sim::SimParams p;
  p.start_airborne = true;
  return p;
}

// A drone hovering in the textured room, its link's readings and frames fed to the subject.
struct Room {
  sim::SimWorld world{test::roomScene(), hovering(), 1};
  sim::SimLink link{world, 0};
  std::unique_ptr<perception::VisualInertialOdometry> vio() const {
    return std::make_unique<perception::VisualInertialOdometry>(world.streamIntrinsics(), world.gimbalPitchDownRad(),
                                                                perception::VioStart{world.droneState(0).position_W},
                                                                perception::VioParams{});
  }
};

struct OracleSubject {
  Room room;
  sim::OracleOdometry odometry{room.world, 0, sim::OracleOdometryParams{}};
  Odometry& get() { return odometry; }
};
struct VioSubject {
  Room room;
  std::unique_ptr<Odometry> odometry = room.vio();
  Odometry& get() { return *odometry; }
};
struct AnchoredSubject {
  Room room;
  exploration::ExplorationMap map{Vec3(-0.5, -0.5, -0.3), Vec3(6.5, 4.5, 2.8), room.world.cameraIntrinsics(),
                                  room.world.gimbalPitchDownRad(), {}};
  perception::MapAnchoredOdometry odometry{room.vio(), map.map(), map.esdf(), perception::MapAnchorParams{}};
  Odometry& get() { return odometry; }
};
struct ShadowSubject {
  Room room;
  perception::ShadowedOdometry odometry{std::make_unique<sim::OracleOdometry>(room.world, 0, sim::OracleOdometryParams{}),
                                        room.vio()};
  Odometry& get() { return odometry; }
};

template <class Subject>
class OdometryConformance : public ::testing::Test {
 protected:
  // Steps the world for `seconds` at the physics rate, feeding the subject what the link brings.
  void hover(double seconds) {
    sim::SimWorld& world = subject_.room.world;
    const int steps = static_cast<int>(std::round(seconds / 0.005));
    for (int i = 0; i < steps; ++i) {
      world.tick(world.now() + fromSeconds(0.005));
      LinkInbox inbox;
      subject_.room.link.poll(inbox);
      for (const Telemetry& t : inbox.telemetry) subject_.get().addTelemetry(t);
      for (const CameraFrame& f : inbox.frames) {
        subject_.get().addFrame(f);
        last_frame_ = f.sequence;
      }
      if (const auto e = subject_.get().latest()) {
        EXPECT_GE(e->stamp, last_stamp_) << "an estimate went back in time";
        last_stamp_ = e->stamp;
      }
      const std::size_t loops = subject_.get().loopClosures().size();
      EXPECT_GE(loops, loops_);
      loops_ = loops;
    }
  }
  Subject subject_;
  std::uint64_t last_frame_ = 0;
  TimePoint last_stamp_{};
  std::size_t loops_ = 0;
};

using Implementations = ::testing::Types<OracleSubject, VioSubject, AnchoredSubject, ShadowSubject>;
TYPED_TEST_SUITE(OdometryConformance, Implementations);

TYPED_TEST(OdometryConformance, KnowsNothingOfAFrameItNeverSaw) {
  EXPECT_FALSE(this->subject_.get().name().empty());
  EXPECT_FALSE(this->subject_.get().cameraPoseOfFrame(123456));
  this->hover(1.0);
  EXPECT_FALSE(this->subject_.get().cameraPoseOfFrame(this->last_frame_ + 1000));
}

TYPED_TEST(OdometryConformance, EstimatesTheHoveringDroneFromItsReadingsAndFrames) {
  this->hover(2.0);
  const auto est = this->subject_.get().latest();
  ASSERT_TRUE(est);
  EXPECT_TRUE(est->position_W.allFinite());
  EXPECT_TRUE(std::isfinite(est->yaw_rad));
  const Vec3 truth = this->subject_.room.world.droneState(0).position_W;
  EXPECT_LT((est->position_W - truth).norm(), 0.3);
  const auto predicted = this->subject_.get().predicted(this->subject_.room.world.now());
  ASSERT_TRUE(predicted);
  EXPECT_LT((predicted->position_W - truth).norm(), 0.3);
  ASSERT_GT(this->last_frame_, 0u);
  EXPECT_TRUE(this->subject_.get().cameraPoseOfFrame(this->last_frame_)) << "a pose for the latest frame";
}

TYPED_TEST(OdometryConformance, AReadingWithNaNIsRefusedOrIgnoredAndTheNextOnesAreUsed) {
  this->hover(1.0);
  Telemetry bad;
  bad.stamp = this->subject_.room.world.now();
  bad.velocity_W_mps = Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  bad.height_m = std::numeric_limits<double>::quiet_NaN();
  try {
    this->subject_.get().addTelemetry(bad);
  } catch (const std::exception&) {
    // Refused: the agent counts it (odometry_errors) and drops the input.
  }
  this->hover(1.0);
  const auto est = this->subject_.get().latest();
  ASSERT_TRUE(est);
  EXPECT_TRUE(est->position_W.allFinite()) << "a NaN reading poisoned the estimate";
  EXPECT_LT((est->position_W - this->subject_.room.world.droneState(0).position_W).norm(), 0.3);
}

}  // namespace
}  // namespace parallax
