#pragma once
// Mission metrics, defined in docs/metrics.md:
//   efficiency (FUEL's traj_server definitions, from the commanded trajectory): flight time,
//     path length, average velocity, energy = Σ‖j‖²Δt;
//   field-of-view violation: time flown with the horizontal velocity direction outside the
//     camera's horizontal field of view (from ground truth);
//   explored fraction: share of the ground-truth free, reachable voxels the map knows;
//   map quality against points sampled on the scene mesh: AHD (ITK: mean of the two directed
//     mean nearest-neighbour distances), ACC = precision and COV = recall at τ;
//   trajectory quality: ATE (RMSE after SE(3) Umeyama alignment) and RPE per metre travelled.
//
// Thread contract: pure functions.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/common/pose.h"
#include "core/common/time.h"
#include "core/map/occupancy_map.h"

namespace parallax::eval {

/// One tick of the commanded trajectory.
struct CommandSample {
  double t_s = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 jerk = Vec3::Zero();
};

struct Efficiency {
  double flight_time_s = 0.0;
  double path_length_m = 0.0;
  double avg_velocity_mps = 0.0;
  double energy = 0.0;  // m^2/s^5
};

/// FUEL: flight from the first commanded sample to the last change of the commanded position;
/// length, mean velocity and energy over the ticks where the commanded position changed.
Efficiency efficiency(std::span<const CommandSample> commanded);

/// One ground-truth sample of the flown motion.
struct MotionSample {
  double t_s = 0.0;
  Vec3 velocity = Vec3::Zero();
  double yaw_rad = 0.0;
};

/// Time with horizontal speed >= min_speed and |yaw - heading| > half_fov (trapezoid in time).
double fovViolationSeconds(std::span<const MotionSample> motion, double half_fov_rad, double min_speed_mps);

/// |known ∩ reference| / |reference|, `reference` a mask over the map's voxel addresses.
double exploredFraction(const map::OccupancyMap& map, std::span<const std::uint8_t> reference_free);
/// Centres of the reference voxels the map does not know: what keeps `exploredFraction` below 1.
std::vector<Vec3> unexploredCenters(const map::OccupancyMap& map, std::span<const std::uint8_t> reference_free);

struct MapQualityAt {
  double tau_m = 0.0;
  double acc = 0.0;  // precision: reconstruction points within tau of the ground truth
  double cov = 0.0;  // recall: ground-truth points within tau of the reconstruction
};

struct MapQuality {
  double ahd_m = 0.0;           // (mean d(R -> G) + mean d(G -> R)) / 2
  double mean_r_to_g_m = 0.0;
  double mean_g_to_r_m = 0.0;
  std::vector<MapQualityAt> at;  // one per requested tau
  std::size_t reconstruction_points = 0;
  std::size_t reference_points = 0;
};

MapQuality mapQuality(std::span<const Vec3> reconstruction, std::span<const Vec3> reference, std::span<const double> taus);

/// The thresholds ACC and COV are reported at (docs/metrics.md). The paper gives no tau. The
/// headline is two voxels of the 0.1 m map: a perfect voxel map's centres already lie up to
/// half a voxel's diagonal (0.087 m) from the surface, so at 0.1 m even exact depth and poses
/// lose points to the grid alone.
inline constexpr std::array<double, 3> kMapQualityTausM{0.1, 0.2, 0.3};
inline constexpr double kHeadlineTauM = 0.2;

struct Triangle {
  Vec3 a, b, c;
};

/// Area-uniform points on triangles inside `box` (density per m^2), reproducible from the seed.
std::vector<Vec3> sampleSurface(std::span<const Triangle> triangles, const Vec3& box_min, const Vec3& box_max,
                                double points_per_m2, std::uint64_t seed);

struct StampedPose {
  double t_s = 0.0;
  Pose T_W_B = Pose::Identity();
};

struct TrajectoryError {
  double ate_rmse_m = 0.0;
  double ate_unaligned_rmse_m = 0.0;
  double rpe_rmse_m = 0.0;       // translation error over segments of `rpe_delta_m` travelled
  double rpe_rot_rmse_deg = 0.0;
  std::size_t matched = 0;
  /// The rigid transform the ATE is computed after: ground-truth frame ← estimate frame. It also
  /// carries a map built on the estimate into the ground truth's frame (`map_aligned`).
  Pose alignment = Pose::Identity();
};

/// Estimated poses associated to the nearest ground truth within `max_dt_s`.
TrajectoryError trajectoryError(std::span<const StampedPose> estimate, std::span<const StampedPose> groundtruth,
                                double rpe_delta_m = 1.0, double max_dt_s = 0.02);

/// Umeyama (1991) rigid alignment minimising Σ‖y_i - (R x_i + t)‖² (scale fixed at 1).
Pose alignRigid(std::span<const Vec3> x, std::span<const Vec3> y);

}  // namespace parallax::eval
