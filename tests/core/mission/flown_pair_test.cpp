// A pair as flown (core/mission/flown_pair.h): built from its request, then from its answer.
#include <gtest/gtest.h>

#include <limits>

#include "core/mission/flown_pair.h"

namespace parallax::mission {
namespace {

perception::DepthRequest request() {
  perception::DepthRequest r;
  r.id = 12;
  r.uav = 2;
  r.kind = perception::PairKind::kViewpointPair;
  r.frontier_id = 40;
  r.reference.T_W_C_estimate.translation() = Vec3(1, 2, 3);
  r.other.T_W_C_estimate.translation() = Vec3(1.5, 2, 3);
  return r;
}

TEST(FlownPairTest, IsBuiltFromItsRequest) {
  exploration::ViewpointPair planned;
  planned.first.position = Vec3(1, 2, 3);
  planned.second.position = Vec3(1.5, 2, 3);
  const FlownPair p = FlownPair::sent(request(), &planned, 7.5);
  EXPECT_EQ(p.request_id, 12u);
  EXPECT_EQ(p.uav, 2);
  EXPECT_EQ(p.kind, perception::PairKind::kViewpointPair);
  EXPECT_EQ(p.frontier_id, 40);
  EXPECT_TRUE(p.pair.second.position.isApprox(Vec3(1.5, 2, 3)));
  EXPECT_DOUBLE_EQ(p.time_s, 7.5);
  EXPECT_TRUE(p.T_W_C_other.translation().isApprox(Vec3(1.5, 2, 3)));
  EXPECT_FALSE(p.depth_ready);
  EXPECT_EQ(enumName<perception::PairKind>(perception::PairKind::kTakeOff, perception::kPairKindNames), "take-off pair");
}

TEST(FlownPairTest, ItsAnswerBringsAPreviewAndTheSurfacePoints) {
  const FlownPair sent = FlownPair::sent(request(), nullptr, 7.5);
  perception::DepthResult r;
  r.request_id = 12;
  r.status = perception::DepthStatus::kOk;
  r.valid_fraction = 0.5;
  r.depth = DepthImage(16, 8, 1, 0.0f);
  for (int x = 0; x < 8; ++x) r.depth.at(x, 0) = 2.0f;                      // 8 surface pixels
  r.depth.at(9, 0) = std::numeric_limits<float>::infinity();                 // a free ray: no surface
  exploration::IntegrationTiming integration;
  integration.changed_voxels = 31;
  const FlownPair done = sent.answered(r, &integration);
  EXPECT_TRUE(done.depth_ready);
  EXPECT_TRUE(done.depth_ok);
  EXPECT_EQ(done.surface_points, 8u);
  EXPECT_EQ(done.changed_voxels, 31u);
  EXPECT_EQ(done.depth_preview.width(), 16 / done.preview_stride);
  EXPECT_EQ(done.depth_preview.at(1, 0), 2.0f);
  EXPECT_FALSE(sent.depth_ready) << "the pair as sent is not changed: published states are never modified";
}

TEST(FlownPairTest, AFailedAnswerSaysWhyAndHasNoPreview) {
  perception::DepthResult r;
  r.request_id = 12;
  r.status = perception::DepthStatus::kNoDepth;
  r.detail = "no parallax";
  const FlownPair done = FlownPair::sent(request(), nullptr, 1.0).answered(r, nullptr);
  EXPECT_TRUE(done.depth_ready);
  EXPECT_FALSE(done.depth_ok);
  EXPECT_EQ(done.detail, "no parallax");
  EXPECT_TRUE(done.depth_preview.empty());
  EXPECT_EQ(done.changed_voxels, 0u);
}

}  // namespace
}  // namespace parallax::mission
