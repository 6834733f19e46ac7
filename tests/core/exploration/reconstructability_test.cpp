#include <gtest/gtest.h>

#include <numbers>

#include "core/exploration/reconstructability.h"

namespace parallax::exploration {
namespace {

const ReconstructabilityParams kPaper{};

TEST(ReconstructabilityTest, ParametersAreThePapers) {
  EXPECT_EQ(kPaper.k1, 32.0);
  EXPECT_EQ(kPaper.k3, 8.0);
  EXPECT_DOUBLE_EQ(kPaper.alpha_min_rad, std::numbers::pi / 8);
  EXPECT_DOUBLE_EQ(kPaper.alpha_max_rad, std::numbers::pi / 3);
  EXPECT_EQ(kPaper.d_max_m, 3.5);
}

TEST(ReconstructabilityTest, EachFactorAtItsCharacteristicPoints) {
  EXPECT_DOUBLE_EQ(w1(std::numbers::pi / 8, kPaper), 0.5);   // sigmoid midpoint at alpha_min
  EXPECT_LT(w1(0.0, kPaper), 1e-5);                           // no parallax, no triangulation
  EXPECT_GT(w1(0.6, kPaper), 0.99);
  EXPECT_DOUBLE_EQ(w3(std::numbers::pi / 3, kPaper), 0.5);   // midpoint at alpha_max
  EXPECT_GT(w3(0.3, kPaper), 0.99);
  EXPECT_LT(w3(2.0, kPaper), 0.001);                          // too wide to match
  EXPECT_DOUBLE_EQ(w2(0.0, kPaper), 1.0);
  EXPECT_DOUBLE_EQ(w2(1.75, kPaper), 0.5);
  EXPECT_DOUBLE_EQ(w2(5.0, kPaper), 0.0);                     // beyond d_max
  EXPECT_DOUBLE_EQ(w4(0.0, std::numbers::pi / 3), 0.5);       // the worse angle counts
  EXPECT_NEAR(w4(std::numbers::pi, 0.0), 1.0, 1e-12);         // |cos|: sign does not matter
  const std::vector<std::uint16_t> a = {1, 2, 3, 4}, b = {3, 4, 5, 6}, none;
  EXPECT_DOUBLE_EQ(overlap(a, b), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(overlap(a, a), 1.0);
  EXPECT_DOUBLE_EQ(overlap(a, none), 0.0);
}

TEST(ReconstructabilityTest, ProductOfFactorsOnAHandComputedPair) {
  // Frontier at the origin facing +x; viewpoints 2 m in front of it, 1.6 m apart.
  const Viewpoint v1{Vec3(-2, -0.8, 0), 0.0, {1, 2, 3, 4}};
  const Viewpoint v2{Vec3(-2, 0.8, 0), 0.0, {3, 4, 5, 6}};
  const PairScore s = scorePair(v1, v2, Vec3::Zero(), Vec3::UnitX(), PairEvaluation::kHeuristic, kPaper);
  EXPECT_NEAR(s.alpha_rad, 0.7610128, 1e-6);
  EXPECT_NEAR(s.d_m, 2.1540659, 1e-6);
  EXPECT_NEAR(std::cos(s.theta1_rad), 0.9284767, 1e-6);
  EXPECT_NEAR(s.w1, 0.9999924, 1e-6);
  EXPECT_NEAR(s.w2, 0.3845526, 1e-6);
  EXPECT_NEAR(s.w3, 0.9080019, 1e-6);
  EXPECT_NEAR(s.w4, 0.9284767, 1e-6);
  EXPECT_NEAR(s.overlap, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.h, 0.1080660, 1e-6);
  const PairScore o = scorePair(v1, v2, Vec3::Zero(), Vec3::UnitX(), PairEvaluation::kOverlap, kPaper);
  EXPECT_NEAR(o.h, 1.0 / 3.0, 1e-12);
}

TEST(ReconstructabilityTest, MotionTowardsTheFrontierScoresBelowMotionAlongIt) {
  // Same baseline: along the frontier (parallax) versus straight at it (none).
  const Viewpoint a{Vec3(-2, -0.6, 0), 0.0, {1, 2, 3}}, b{Vec3(-2, 0.6, 0), 0.0, {1, 2, 3}};
  const Viewpoint c{Vec3(-2.6, 0, 0), 0.0, {1, 2, 3}}, d{Vec3(-1.4, 0, 0), 0.0, {1, 2, 3}};
  const double along = scorePair(a, b, Vec3::Zero(), Vec3::UnitX(), PairEvaluation::kHeuristic, kPaper).h;
  const double towards = scorePair(c, d, Vec3::Zero(), Vec3::UnitX(), PairEvaluation::kHeuristic, kPaper).h;
  EXPECT_GT(along, 100 * towards);
}

}  // namespace
}  // namespace parallax::exploration
