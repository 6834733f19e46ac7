// The depth one drone asks for and gets back (core/mission/depth_requests.h).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/mission/depth_requests.h"

namespace parallax::mission {
namespace {

// Remembers the requests; answers each with a wall 2 m ahead, or fails those asked to fail.
class FakeEstimator final : public perception::DepthEstimator {
 public:
  std::string_view name() const override { return "fake"; }
  void submit(const perception::DepthRequest& request) override {
    requests.push_back(request);
    perception::DepthResult r;
    r.request_id = request.id;
    r.uav = request.uav;
    r.T_W_C = request.reference.T_W_C_estimate;
    if (fail_next) {
      r.status = perception::DepthStatus::kNoDepth;
      r.detail = "no texture";
    } else {
      r.status = perception::DepthStatus::kOk;
      r.depth = DepthImage(80, 60, 1, 2.0f);
      r.valid_fraction = 1.0;
    }
    done_.push_back(r);
  }
  std::vector<perception::DepthResult> takeResults() override { return std::exchange(done_, {}); }
  std::vector<perception::DepthRequest> requests;
  bool fail_next = false;

 private:
  std::vector<perception::DepthResult> done_;
};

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
  FakeEstimator estimator_;
  FakeOdometry odometry_;
  std::vector<std::shared_ptr<const FlownPair>> flown_;
};

TEST_F(DepthRequestsTest, APairGoesOutWithItsKindFrontierAndTheLatestPoses) {
  DepthRequests requests(3, odometry_, estimator_, writer_, false);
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
  DepthRequests requests(0, odometry_, estimator_, writer_, false);
  requests.send(TimePoint{}, view(1, Vec3(1, 0, 1.2)), view(3, Vec3(1, 0.4, 1.2)), perception::PairKind::kTakeOff, -1, nullptr, flown_);
  estimator_.fail_next = true;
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
  DepthRequests requests(0, odometry_, estimator_, writer_, true);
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

}  // namespace
}  // namespace parallax::mission
