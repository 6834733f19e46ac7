#include "core/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace parallax::eval {
namespace {

using map::OccupancyMap;
using map::OccupancyMapParams;
using map::VoxelState;

TEST(EfficiencyTest, AStraightConstantVelocityFlightHasItsLengthSpeedAndNoEnergy) {
  std::vector<CommandSample> c;
  for (int k = 0; k <= 100; ++k) c.push_back({0.1 * k, Vec3(0.05 * k, 0, 1), Vec3::Zero()});
  for (int k = 1; k <= 20; ++k) c.push_back({10.0 + 0.1 * k, Vec3(5, 0, 1), Vec3::Zero()});  // hovering at the end
  const Efficiency e = efficiency(c);
  EXPECT_NEAR(e.path_length_m, 5.0, 1e-9);
  EXPECT_NEAR(e.flight_time_s, 10.0, 1e-9) << "the hover after the last move is not flight";
  EXPECT_NEAR(e.avg_velocity_mps, 0.5, 1e-9);
  EXPECT_EQ(e.energy, 0.0);
}

TEST(FovViolationTest, CountsOnlyMotionOutsideTheViewAboveTheSpeedFloor) {
  const double half_fov = 0.6;
  auto flight = [](double yaw, double speed) {
    std::vector<MotionSample> m;
    for (int k = 0; k <= 20; ++k) m.push_back({0.1 * k, Vec3(speed, 0, 0), yaw});
    return m;
  };
  EXPECT_NEAR(fovViolationSeconds(flight(0.0, 1.0), half_fov, 0.2), 0.0, 1e-12);
  EXPECT_NEAR(fovViolationSeconds(flight(0.5, 1.0), half_fov, 0.2), 0.0, 1e-12) << "inside the half angle";
  EXPECT_NEAR(fovViolationSeconds(flight(std::numbers::pi / 2, 1.0), half_fov, 0.2), 2.0, 1e-9) << "flying sideways";
  EXPECT_NEAR(fovViolationSeconds(flight(-3.0, 1.0), half_fov, 0.2), 2.0, 1e-9) << "flying backwards (angle wraps)";
  EXPECT_NEAR(fovViolationSeconds(flight(std::numbers::pi / 2, 0.1), half_fov, 0.2), 0.0, 1e-12) << "drifting";
}

// A 2 x 1 x 1 m map at 0.1 m: the reference is its lower half, and the map has seen the voxels
// of x < 1 m only.
struct HalfSeenMap {
  OccupancyMap map{Vec3(0, 0, 0), Vec3(2, 1, 1), OccupancyMapParams{.max_ray_length_m = 5.0}};
  std::vector<std::uint8_t> reference;
  HalfSeenMap() {
    const auto& g = map.grid();
    reference.assign(static_cast<std::size_t>(g.size()), 0);
    for (std::int64_t a = 0; a < g.size(); ++a) reference[a] = g.center(g.fromAddress(a)).z() < 0.5;
    for (double y = 0.05; y < 1.0; y += 0.1) {
      for (double z = 0.05; z < 1.0; z += 0.1) {
        map.insertPointCloud(std::vector<Vec3>{Vec3(0.95, y, z)}, Vec3(0.0, y, z));
      }
    }
  }
};

TEST(ExploredFractionTest, IsTheKnownShareOfTheReferenceAndListsWhatIsMissing) {
  HalfSeenMap f;
  const auto& g = f.map.grid();
  std::int64_t reference = 0, known = 0;
  for (std::int64_t a = 0; a < g.size(); ++a) {
    if (!f.reference[a]) continue;
    ++reference;
    known += f.map.stateAtAddress(a) != VoxelState::kUnknown;
  }
  ASSERT_GT(known, 0);
  ASSERT_LT(known, reference);
  EXPECT_NEAR(exploredFraction(f.map, f.reference), double(known) / double(reference), 1e-12);

  const std::vector<Vec3> missing = unexploredCenters(f.map, f.reference);
  EXPECT_EQ(static_cast<std::int64_t>(missing.size()), reference - known);
  for (const Vec3& p : missing) {
    EXPECT_LT(p.z(), 0.5) << "outside the reference";
    EXPECT_EQ(f.map.stateAt(p), VoxelState::kUnknown);
  }
}

TEST(ExploredFractionTest, AnEmptyReferenceIsNothingExplored) {
  HalfSeenMap f;
  std::fill(f.reference.begin(), f.reference.end(), 0);
  EXPECT_EQ(exploredFraction(f.map, f.reference), 0.0);
  EXPECT_TRUE(unexploredCenters(f.map, f.reference).empty());
}

std::vector<Vec3> planeGrid(double z) {
  std::vector<Vec3> p;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) p.push_back(Vec3(0.05 * i, 0.05 * j, z));
  }
  return p;
}

TEST(MapQualityTest, AShiftedReconstructionIsAccurateOnlyAtThresholdsAboveTheShift) {
  const std::vector<Vec3> reference = planeGrid(0.0), reconstruction = planeGrid(0.07);
  const std::vector<double> taus{0.05, 0.1};
  const MapQuality q = mapQuality(reconstruction, reference, taus);
  EXPECT_NEAR(q.ahd_m, 0.07, 1e-9);
  ASSERT_EQ(q.at.size(), 2u);
  EXPECT_EQ(q.at[0].acc, 0.0);
  EXPECT_EQ(q.at[0].cov, 0.0);
  EXPECT_EQ(q.at[1].acc, 1.0);
  EXPECT_EQ(q.at[1].cov, 1.0);
}

TEST(MapQualityTest, HalfAReconstructionIsFullyAccurateButHalfComplete) {
  const std::vector<Vec3> reference = planeGrid(0.0);
  std::vector<Vec3> half;
  for (const Vec3& p : reference) {
    if (p.x() < 0.475) half.push_back(p);
  }
  const std::vector<double> taus{0.12};
  const MapQuality q = mapQuality(half, reference, taus);
  EXPECT_EQ(q.at[0].acc, 1.0);
  EXPECT_NEAR(q.at[0].cov, 0.5 + 2.0 / 20.0, 1e-9) << "half, plus the two columns within 0.12 m of the cut";
  EXPECT_EQ(q.mean_r_to_g_m, 0.0);
  EXPECT_GT(q.mean_g_to_r_m, 0.1);
}

TEST(MapQualityTest, AnEmptyReconstructionHasNoQuality) {
  const std::vector<double> taus{0.1};
  const MapQuality q = mapQuality({}, planeGrid(0.0), taus);
  EXPECT_TRUE(std::isinf(q.ahd_m));
  EXPECT_EQ(q.at[0].cov, 0.0);
}

std::vector<StampedPose> circle(int n) {
  std::vector<StampedPose> out;
  for (int k = 0; k < n; ++k) {
    const double a = 0.05 * k;
    out.push_back({0.05 * k, poseFromXyzYaw(Vec3(3 * std::cos(a), 3 * std::sin(a), 1.0 + 0.1 * a), a + 1.5)});
  }
  return out;
}

TEST(TrajectoryErrorTest, ARigidlyMovedEstimateHasNoErrorAfterAlignment) {
  const std::vector<StampedPose> truth = circle(200);
  const Pose offset = poseFromXyzYaw(Vec3(0.5, -0.3, 0.2), 0.3);
  std::vector<StampedPose> estimate = truth;
  for (auto& s : estimate) s.T_W_B = offset * s.T_W_B;
  const TrajectoryError e = trajectoryError(estimate, truth);
  EXPECT_EQ(e.matched, truth.size());
  EXPECT_LT(e.ate_rmse_m, 1e-9);
  EXPECT_GT(e.ate_unaligned_rmse_m, 0.3);
  EXPECT_LT(e.rpe_rmse_m, 1e-9) << "relative motion is unchanged by a rigid offset";
  EXPECT_LT(e.rpe_rot_rmse_deg, 1e-4);
  // The alignment undoes the offset, so it carries anything built on the estimate (a map)
  // back into the ground truth's frame.
  const Vec3 point_W(1.0, 2.0, 0.5);
  EXPECT_LT((e.alignment * (offset * point_W) - point_W).norm(), 1e-9);
}

TEST(TrajectoryErrorTest, AScaleDriftShowsInBothAteAndRpe) {
  const std::vector<StampedPose> truth = circle(200);
  std::vector<StampedPose> estimate = truth;
  for (auto& s : estimate) s.T_W_B.translation() *= 1.05;
  const TrajectoryError e = trajectoryError(estimate, truth);
  EXPECT_GT(e.ate_rmse_m, 0.05);
  // Over 1 m of travel a 5 % scale error is about 5 cm.
  EXPECT_NEAR(e.rpe_rmse_m, 0.05, 0.01);
}

TEST(TrajectoryErrorTest, EstimatesWithoutGroundTruthNearbyAreNotMatched) {
  const std::vector<StampedPose> truth = circle(50);
  std::vector<StampedPose> estimate = truth;
  for (auto& s : estimate) s.t_s += 0.025;  // half a sample late: 25 ms from either neighbour
  const TrajectoryError e = trajectoryError(estimate, truth);
  EXPECT_EQ(e.matched, 0u) << "the association window is 20 ms";
  EXPECT_EQ(e.ate_rmse_m, 0.0);
}

}  // namespace
}  // namespace parallax::eval
