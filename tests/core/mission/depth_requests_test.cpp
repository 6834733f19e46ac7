// The depth one drone asks for and gets back (core/mission/depth_requests.h).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/common/vehicle_link.h"
#include "core/mission/depth_requests.h"
#include "tests/support/wall_estimator.h"

namespace parallax::mission {
namespace {

// Knows a refined pose for frame 2 only.
class FakeOdometry final : public perception::Odometry {
 public:
  std::string_view name() const override { return "fake"; }
  void addTelemetry(const Telemetry&) override {}
  void addFrame(const CameraFrame&) override {}
  std::optional<perception::OdometryEstimate> latest() const override { return std::nullopt; }
  std::optional<Pose> cameraPoseOfFrame(std::uint64_t sequence) const override {
    if (sequence != 2) return std::nullopt;
    Pose p = cameraPoseFromBody(Vec3(1.0, 0.1, 1.2), 0.0, 0.0);
    return p;
  }
};

// A drone's link that keeps the stills asked for, and answers them at once or when told.
class StillLink final : public VehicleLink {
 public:
  explicit StillLink(UavId uav = 0) : uav_(uav) {}
  UavId uavId() const override { return uav_; }
  LinkState linkState() const override { return {LinkStatus::kConnected, {}, 0, 0}; }
  void poll(LinkInbox&) override {}
  void send(const VelocityCommand&) override {}
  void send(VehicleAction) override {}
  void requestStill(std::uint64_t sequence) override {
    asked.push_back(sequence);
    if (at_once) answer(sequence);
  }
  void takeStills(std::vector<CameraFrame>& stills) override { stills.insert(stills.end(), answered.begin(), answered.end()); answered.clear(); }
  /// The still of `sequence` (an 80 x 60 image, or none when it cannot be had).
  void answer(std::uint64_t sequence, bool available = true) {
    answered.push_back({TimePoint{}, sequence, available ? std::make_shared<const RgbImage>(80, 60, 3) : nullptr});
  }
  std::vector<std::uint64_t> asked;
  std::vector<CameraFrame> answered;
  bool at_once = true;

 private:
  UavId uav_;
};

geometry::CameraIntrinsics camera() {
  return geometry::CameraIntrinsics{.width = 80, .height = 60, .fx = 60.0, .fy = 60.0, .cx = 39.5, .cy = 29.5};
}

perception::PairView view(std::uint64_t sequence, const Vec3& body) {
  return {CameraFrame{TimePoint{} + fromSeconds(double(sequence)), sequence, nullptr}, cameraPoseFromBody(body, 0.0, 0.0)};
}

class DepthRequestsTest : public ::testing::Test {
 protected:
  exploration::ExplorationMap map_{Vec3(-0.5, -2.5, -0.3), Vec3(6.5, 2.5, 2.8), camera(), 0.0, {}};
  exploration::MapWriter writer_{map_, camera(), false};
  test::WallEstimator estimator_{80, 60};
  FakeOdometry odometry_;
  StillLink link_;
  std::vector<std::shared_ptr<const FlownPair>> flown_;
  static DepthRequestsParams params(bool both_views = false) { return {both_views, camera().width, camera().height, 5.0}; }
  static bool hasStill(const perception::PairView& v) { return v.frame.rgb && v.frame.rgb->width() == camera().width; }
};

TEST_F(DepthRequestsTest, APairGoesOutWithItsKindFrontierAndTheLatestPoses) {
  StillLink drone3(3);
  DepthRequests requests(drone3, odometry_, estimator_, writer_, params());
  exploration::ViewpointPair planned;
  requests.send(TimePoint{}, view(1, Vec3(1, 0, 1.2)), view(2, Vec3(1, 0.4, 1.2)), perception::PairKind::kViewpointPair, 17,
                &planned, flown_);
  ASSERT_EQ(estimator_.requests.size(), 1u);
  const perception::DepthRequest& r = estimator_.requests.front();
  EXPECT_EQ(r.uav, 3);
  EXPECT_EQ(r.kind, perception::PairKind::kViewpointPair);
  EXPECT_EQ(r.frontier_id, 17);
  EXPECT_TRUE(r.other.T_W_C_estimate.translation().isApprox(Vec3(1.0, 0.1, 1.2))) << "the odometry's refined pose of frame 2";
  EXPECT_TRUE(r.reference.T_W_C_estimate.translation().isApprox(Vec3(1.0, 0.0, 1.2))) << "frame 1 as captured";
  ASSERT_EQ(flown_.size(), 1u);
  EXPECT_EQ(flown_.front()->request_id, r.id);
  EXPECT_EQ(flown_.front()->frontier_id, 17);
}

TEST_F(DepthRequestsTest, AnswersGoIntoTheMapAndTheirRecords) {
  DepthRequests requests(link_, odometry_, estimator_, writer_, params());
  requests.send(TimePoint{}, view(1, Vec3(1, 0, 1.2)), view(3, Vec3(1, 0.4, 1.2)), perception::PairKind::kTakeOff, -1, nullptr, flown_);
  estimator_.fail = true;
  requests.send(TimePoint{}, view(4, Vec3(1, 0, 1.2)), view(5, Vec3(1, 0.4, 1.2)), perception::PairKind::kPeriodic, -1, nullptr, flown_);
  std::vector<std::pair<std::uint64_t, bool>> answers;
  requests.takeAnswers(
      [&](const perception::DepthResult& r, const exploration::MapWriter::DepthWrite* written) {
        answers.emplace_back(r.request_id, written != nullptr);
        if (written) {
          EXPECT_GT(written->timing.changed_voxels, 0u);
        }
      },
      flown_);
  ASSERT_EQ(answers.size(), 2u);
  EXPECT_EQ(answers[0], std::make_pair(std::uint64_t{1}, true));
  EXPECT_EQ(answers[1], std::make_pair(std::uint64_t{2}, false));
  EXPECT_EQ(map_.map().stateAt(Vec3(3.05, 0.0, 1.2)), map::VoxelState::kOccupied) << "the wall 2 m ahead";
  EXPECT_TRUE(flown_[0]->depth_ready && flown_[0]->depth_ok);
  EXPECT_GT(flown_[0]->changed_voxels, 0u);
  EXPECT_TRUE(flown_[1]->depth_ready);
  EXPECT_FALSE(flown_[1]->depth_ok);
  EXPECT_EQ(flown_[1]->detail, "no texture");
}

TEST_F(DepthRequestsTest, BothViewsAskTwiceAndKeepOneRecord) {
  DepthRequests requests(link_, odometry_, estimator_, writer_, params(true));
  requests.send(TimePoint{}, view(1, Vec3(1, 0, 1.2)), view(3, Vec3(1, 0.4, 1.2)), perception::PairKind::kLookAround, -1, nullptr, flown_);
  ASSERT_EQ(estimator_.requests.size(), 2u);
  EXPECT_EQ(estimator_.requests[1].reference.frame.sequence, 3u) << "the second asks for the other view's depth";
  EXPECT_EQ(flown_.size(), 1u);
  int answered = 0;
  requests.takeAnswers([&](const perception::DepthResult&, const exploration::MapWriter::DepthWrite*) { ++answered; }, flown_);
  EXPECT_EQ(answered, 2);
  EXPECT_TRUE(flown_.front()->depth_ready);
  // A single view asks once.
  requests.send(TimePoint{}, view(6, Vec3(1, 0, 1.2)), view(6, Vec3(1, 0, 1.2)), perception::PairKind::kSingleView, 4, nullptr, flown_);
  EXPECT_EQ(estimator_.requests.size(), 3u);
}

TEST_F(DepthRequestsTest, AnEstimatorWithoutStillsAsksTheLinkForNone) {
  DepthRequests requests(link_, odometry_, estimator_, writer_, params());
  requests.send(TimePoint{}, view(1, Vec3(1, 0, 1.2)), view(2, Vec3(1, 0.4, 1.2)), perception::PairKind::kTakeOff, -1, nullptr, flown_);
  EXPECT_TRUE(link_.asked.empty()) << "the oracle renders its own depth";
  ASSERT_EQ(estimator_.requests.size(), 1u);
}

TEST_F(DepthRequestsTest, StillsComeOverTheLinkBeforeTheEstimatorSeesThePair) {
  estimator_.wants_stills = true;
  DepthRequests requests(link_, odometry_, estimator_, writer_, params());
  requests.send(TimePoint{}, view(1, Vec3(1, 0, 1.2)), view(2, Vec3(1, 0.4, 1.2)), perception::PairKind::kViewpointPair, 3, nullptr,
                flown_);
  EXPECT_EQ(link_.asked, (std::vector<std::uint64_t>{1, 2}));
  ASSERT_EQ(estimator_.requests.size(), 1u) << "a link that answers at once: sent in the same step";
  EXPECT_TRUE(hasStill(estimator_.requests[0].reference));
  EXPECT_TRUE(hasStill(estimator_.requests[0].other));
  // The next pair of a chain starts at frame 2: its still is kept, not asked again.
  requests.send(TimePoint{}, view(2, Vec3(1, 0.4, 1.2)), view(3, Vec3(1, 0.8, 1.2)), perception::PairKind::kPeriodic, -1, nullptr,
                flown_);
  EXPECT_EQ(link_.asked, (std::vector<std::uint64_t>{1, 2, 3}));
  // A stream frame at the camera's full size is its own still.
  perception::PairView full = view(7, Vec3(1, 0, 1.2));
  full.frame.rgb = std::make_shared<const RgbImage>(80, 60, 3);
  requests.send(TimePoint{}, full, full, perception::PairKind::kSingleView, 3, nullptr, flown_);
  EXPECT_EQ(link_.asked.size(), 3u);
  EXPECT_EQ(estimator_.requests.size(), 3u);
}

TEST_F(DepthRequestsTest, ALateStillHoldsItsPairAndThePairsAfterIt) {
  estimator_.wants_stills = true;
  link_.at_once = false;
  DepthRequests requests(link_, odometry_, estimator_, writer_, params());
  const TimePoint t0{};
  requests.send(t0, view(1, Vec3(1, 0, 1.2)), view(2, Vec3(1, 0.4, 1.2)), perception::PairKind::kViewpointPair, 3, nullptr, flown_);
  requests.send(t0, view(4, Vec3(1, 0, 1.2)), view(5, Vec3(1, 0.4, 1.2)), perception::PairKind::kPeriodic, -1, nullptr, flown_);
  EXPECT_TRUE(estimator_.requests.empty());
  EXPECT_EQ(requests.waitingForStills(), 2u);
  EXPECT_EQ(flown_.size(), 2u) << "recorded when sent";
  link_.answer(4);
  link_.answer(5);
  link_.answer(1);
  requests.sendReady(t0 + fromSeconds(0.5));
  EXPECT_TRUE(estimator_.requests.empty()) << "in the order sent: the first still waits for frame 2";
  link_.answer(2);
  requests.sendReady(t0 + fromSeconds(1.0));
  ASSERT_EQ(estimator_.requests.size(), 2u);
  EXPECT_EQ(estimator_.requests[0].id, 1u);
  EXPECT_EQ(estimator_.requests[1].id, 2u);
  EXPECT_TRUE(hasStill(estimator_.requests[1].other));
  EXPECT_EQ(requests.waitingForStills(), 0u);
}

TEST_F(DepthRequestsTest, AStillThatCannotBeHadOrNeverComesLeavesTheViewWithoutAnImage) {
  estimator_.wants_stills = true;
  link_.at_once = false;
  DepthRequests requests(link_, odometry_, estimator_, writer_, params());
  const TimePoint t0{};
  requests.send(t0, view(1, Vec3(1, 0, 1.2)), view(2, Vec3(1, 0.4, 1.2)), perception::PairKind::kViewpointPair, 3, nullptr, flown_);
  link_.answer(1, false);  // too old for the drone's frame buffer
  link_.answer(2);
  requests.sendReady(t0);
  ASSERT_EQ(estimator_.requests.size(), 1u);
  EXPECT_EQ(estimator_.requests[0].reference.frame.rgb, nullptr) << "the estimator answers it as no image";
  EXPECT_TRUE(hasStill(estimator_.requests[0].other));
  // Never answered: sent without it after still_timeout_s.
  requests.send(t0, view(8, Vec3(1, 0, 1.2)), view(9, Vec3(1, 0.4, 1.2)), perception::PairKind::kPeriodic, -1, nullptr, flown_);
  requests.sendReady(t0 + fromSeconds(4.9));
  EXPECT_EQ(estimator_.requests.size(), 1u);
  requests.sendReady(t0 + fromSeconds(5.0));
  ASSERT_EQ(estimator_.requests.size(), 2u);
  EXPECT_EQ(estimator_.requests[1].reference.frame.rgb, nullptr);
  EXPECT_EQ(estimator_.requests[1].other.frame.rgb, nullptr);
}

}  // namespace
}  // namespace parallax::mission
