#include <gtest/gtest.h>

#include "core/exploration/local_refinement.h"

namespace parallax::exploration {
namespace {

ViewpointPair pair(const Vec3& a, double ya, const Vec3& b, double yb, SamplingMode mode = SamplingMode::kUniform) {
  ViewpointPair p;
  p.first = Viewpoint{a, ya, {}};
  p.second = Viewpoint{b, yb, {}};
  p.sampled_by = mode;
  return p;
}

double straight(const Vec3& a, const Vec3& b) { return (a - b).norm(); }

TEST(LocalRefinementTest, PicksThePairAndDirectionThatShortenThePath) {
  // Frontier A has a near pair and a far pair; frontier B (the window's end) lies along +x.
  const std::vector<ViewpointPair> a = {pair(Vec3(2, 5, 1), 0, Vec3(3, 5, 1), 0),   // a detour to y = 5
                                        pair(Vec3(3, 0, 1), 0, Vec3(2, 0, 1), 0)};  // on the way, but reversed
  const std::vector<ViewpointPair> b = {pair(Vec3(8, 0, 1), 0, Vec3(9, 0, 1), 0)};
  TourCostParams cost;
  cost.intermediate_yaw = false;
  const RefinementResult r = refineWindow({Vec3(0, 0, 1), 0.0}, {a, b}, cost, straight);
  ASSERT_EQ(r.visits.size(), 1u);
  EXPECT_EQ(r.visits[0].pair_index, 1);
  EXPECT_TRUE(r.visits[0].reversed) << "enter at (2,0), leave at (3,0)";
  // 0 -> 2 -> 3 -> midpoint 8.5, at 1 m/s.
  EXPECT_NEAR(r.cost, 8.5, 1e-9);
}

TEST(LocalRefinementTest, LinePairsAreFlownInTheirSampledDirection) {
  const std::vector<ViewpointPair> a = {pair(Vec3(3, 0, 1), 0, Vec3(2, 0, 1), 0, SamplingMode::kLine)};
  const std::vector<ViewpointPair> b = {pair(Vec3(8, 0, 1), 0, Vec3(9, 0, 1), 0)};
  TourCostParams cost;
  cost.intermediate_yaw = false;
  const RefinementResult r = refineWindow({Vec3(0, 0, 1), 0.0}, {a, b}, cost, straight);
  EXPECT_FALSE(r.visits[0].reversed);
  EXPECT_NEAR(r.cost, 3.0 + 1.0 + 6.5, 1e-9);
}

TEST(LocalRefinementTest, ChoosesJointlyAcrossFrontiers) {
  // Greedy on the first frontier would pick its nearest pair; the joint optimum does not.
  const std::vector<ViewpointPair> a = {pair(Vec3(1, 0, 1), 0, Vec3(1.5, 0, 1), 0),
                                        pair(Vec3(1, 3, 1), 0, Vec3(1.5, 3, 1), 0)};
  const std::vector<ViewpointPair> b = {pair(Vec3(3, 3, 1), 0, Vec3(3.5, 3, 1), 0),
                                        pair(Vec3(3, -6, 1), 0, Vec3(3.5, -6, 1), 0)};
  const std::vector<ViewpointPair> c = {pair(Vec3(6, 3, 1), 0, Vec3(6, 3, 1), 0)};
  TourCostParams cost;
  cost.intermediate_yaw = false;
  const RefinementResult r = refineWindow({Vec3(0, 0, 1), 0.0}, {a, b, c}, cost, straight);
  ASSERT_EQ(r.visits.size(), 2u);
  EXPECT_EQ(r.visits[1].pair_index, 0);
  // Brute force over the 2 x 2 x 2 x 2 choices gives the same cost.
  double best = 1e9;
  for (int ia = 0; ia < 2; ++ia)
    for (int ra = 0; ra < 2; ++ra)
      for (int ib = 0; ib < 2; ++ib)
        for (int rb = 0; rb < 2; ++rb) {
          const Vec3 a_in = ra ? a[ia].second.position : a[ia].first.position;
          const Vec3 a_out = ra ? a[ia].first.position : a[ia].second.position;
          const Vec3 b_in = rb ? b[ib].second.position : b[ib].first.position;
          const Vec3 b_out = rb ? b[ib].first.position : b[ib].second.position;
          best = std::min(best, straight(Vec3(0, 0, 1), a_in) + straight(a_in, a_out) + straight(a_out, b_in) +
                                    straight(b_in, b_out) + straight(b_out, c[0].midpoint()));
        }
  EXPECT_NEAR(r.cost, best, 1e-9);
}

}  // namespace
}  // namespace parallax::exploration
