// The DepthEstimator contract (core/perception/depth_estimator.h), held by every
// implementation: the oracle, the pair estimator, the worker pool's client, the shadowed
// estimator and the log's tap.
//   - every request is answered exactly once, with its id and its drone, and never again;
//   - a result goes into the map with the reference view's estimated pose;
//   - a request the estimator cannot serve (no image, a frame the source no longer has) fails
//     with a status and a reason, and fails only itself: nothing is thrown;
//   - a depth image comes with a valid fraction in [0, 1].
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/record/depth_tap.h"
#include "core/common/clock.h"
#include "core/perception/depth_worker_pool.h"
#include "core/perception/pair_depth_estimator.h"
#include "core/perception/shadow_depth.h"
#include "drivers/sim/oracle_perception.h"
#include "drivers/sim/sim_world.h"
#include "tests/support/test_scenes.h"

namespace parallax {
namespace {

using perception::DepthEstimator;
using perception::DepthRequest;
using perception::DepthResult;

// A drone hovering in the room, its frames' true poses in the world's history.
class Room {
 public:
  Room() : world_(test::roomScene(), params(), 2) {
    for (int i = 0; i < 200; ++i) world_.tick(world_.now() + fromSeconds(0.005));  // 1 s: 15 frames a drone
  }
  const sim::SimWorld& world() const { return world_; }

  /// A pair of drone `uav`'s frames `a` and `b`, with their images and true poses.
  DepthRequest pair(std::uint64_t id, UavId uav, std::uint64_t a, std::uint64_t b) const {
    DepthRequest r;
    r.id = id;
    r.uav = uav;
    r.reference = view(uav, a);
    r.other = view(uav, b);
    return r;
  }

 private:
  static sim::SimParams params() {
    sim::SimParams p;
    p.start_airborne = true;
    p.sensors.stream_images = false;
    return p;
  }
  perception::PairView view(UavId uav, std::uint64_t sequence) const {
    perception::PairView v;
    v.T_W_C_estimate = world_.frameCameraPose(uav, sequence).value();
    v.frame.sequence = sequence;
    v.frame.stamp = world_.now();
    v.frame.rgb = std::make_shared<const RgbImage>(world_.renderRgb(v.T_W_C_estimate, sequence));
    return v;
  }
  sim::SimWorld world_;
};

const Room& room() {
  static const Room r;
  return r;
}

// Each implementation, built with what it needs, behind the interface.
struct OracleSubject {
  sim::OracleDepthEstimator estimator{room().world(), sim::OracleDepthParams{}};
  DepthEstimator& get() { return estimator; }
};
struct PairSubject {
  perception::PairDepthEstimator estimator{room().world().cameraIntrinsics(), perception::PairDepthParams{}};
  DepthEstimator& get() { return estimator; }
};
struct PoolSubject {
  SimClock clock;
  perception::PairDepthEstimator inner{room().world().cameraIntrinsics(), perception::PairDepthParams{}};
  perception::DepthWorkerPool pool{clock, perception::DepthPoolParams{}};
  std::unique_ptr<DepthEstimator> client = pool.wrap(inner);
  DepthEstimator& get() { return *client; }
};
struct ShadowSubject {
  perception::PairDepthEstimator primary{room().world().cameraIntrinsics(), perception::PairDepthParams{}};
  sim::OracleDepthEstimator shadow{room().world(), sim::OracleDepthParams{}};
  int shadow_results = 0;
  perception::ShadowedDepth estimator{primary, shadow, [](const DepthRequest& r) { return std::optional<DepthRequest>(r); },
                                      [this](const DepthResult&, const DepthRequest&) { ++shadow_results; }};
  DepthEstimator& get() { return estimator; }
};
struct TapSubject {
  sim::OracleDepthEstimator inner{room().world(), sim::OracleDepthParams{}};
  TapSubject() { tap.enable(90, 8); }
  record::DepthTap tap;
  record::TappedDepthEstimator estimator{inner, tap, room().world().cameraIntrinsics()};
  DepthEstimator& get() { return estimator; }
};

template <class Subject>
class DepthEstimatorConformance : public ::testing::Test {
 protected:
  // The pool hands results out at the next call; the others at once. Either way a result
  // comes within a few calls.
  std::vector<DepthResult> drain(std::size_t expected) {
    std::vector<DepthResult> all;
    for (int call = 0; call < 100 && all.size() < expected; ++call) {
      std::vector<DepthResult> r = subject_.get().takeResults();
      all.insert(all.end(), r.begin(), r.end());
    }
    return all;
  }
  Subject subject_;
};

using Implementations = ::testing::Types<OracleSubject, PairSubject, PoolSubject, ShadowSubject, TapSubject>;
TYPED_TEST_SUITE(DepthEstimatorConformance, Implementations);

TYPED_TEST(DepthEstimatorConformance, EveryRequestIsAnsweredOnceWithItsIdAndDrone) {
  DepthEstimator& est = this->subject_.get();
  EXPECT_FALSE(est.name().empty());
  est.submit(room().pair(11, 0, 3, 9));
  est.submit(room().pair(12, 1, 4, 10));
  const std::vector<DepthResult> results = this->drain(2);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].request_id, 11u);
  EXPECT_EQ(results[0].uav, 0);
  EXPECT_EQ(results[1].request_id, 12u);
  EXPECT_EQ(results[1].uav, 1);
  EXPECT_TRUE(est.takeResults().empty()) << "answered once";
}

TYPED_TEST(DepthEstimatorConformance, DepthGoesInWithTheReferenceViewsEstimatedPose) {
  DepthEstimator& est = this->subject_.get();
  DepthRequest r = room().pair(5, 0, 2, 8);
  r.reference.T_W_C_estimate.translation() += Vec3(0.05, -0.02, 0.01);  // the odometry's, not the truth
  est.submit(r);
  const std::vector<DepthResult> results = this->drain(1);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].T_W_C.isApprox(r.reference.T_W_C_estimate, 1e-12));
  if (results[0].ok()) {
    EXPECT_FALSE(results[0].depth.empty());
    EXPECT_GE(results[0].valid_fraction, 0.0);
    EXPECT_LE(results[0].valid_fraction, 1.0);
  } else {
    EXPECT_FALSE(results[0].detail.empty()) << "a failure says why";
  }
}

TYPED_TEST(DepthEstimatorConformance, ARequestItCannotServeFailsAloneWithAReason) {
  DepthEstimator& est = this->subject_.get();
  DepthRequest unservable = room().pair(21, 0, 3, 9);
  unservable.reference.frame.rgb.reset();  // no image ...
  unservable.other.frame.rgb.reset();
  unservable.reference.frame.sequence = 1000000;  // ... of a frame the world never made
  unservable.other.frame.sequence = 1000001;
  est.submit(unservable);
  est.submit(room().pair(22, 0, 5, 11));
  const std::vector<DepthResult> results = this->drain(2);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].request_id, 21u);
  EXPECT_FALSE(results[0].ok());
  EXPECT_FALSE(results[0].detail.empty());
  EXPECT_EQ(results[1].request_id, 22u);
  EXPECT_TRUE(results[1].ok() || results[1].status == perception::DepthStatus::kNoDepth)
      << "the next request is served as if the failed one had not been: " << results[1].detail;
}

}  // namespace
}  // namespace parallax
