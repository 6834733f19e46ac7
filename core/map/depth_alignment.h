#pragma once
// Aligning a depth image to the map before it is inserted: the correction of its camera pose
// (and, optionally, of its scale) that puts its surface points on the surfaces the map already
// holds. On estimated poses each image comes with the odometry's drift of its time and its
// pair's relative-pose error, which scales its depth; surfaces seen again are then mapped
// twice, side by side. Registering the image to the map first makes the map consistent with
// itself, which anchors it to the earliest views (the start is known) instead of the latest
// drift. A scan-to-map match, as Cartographer's scan matcher on its grid, here on the ESDF.
//
// Cost, minimised by Gauss–Newton with Huber weights:
//   E(δ) = (N_eff / N) Σ_i ρ((d(T_δ p_i) − h) / σ_p)²  +  δᵀ Σ_prior⁻¹ δ
// p_i: the image's surface points in the world at the estimated pose; d: the ESDF (distance
// to the nearest occupied voxel centre, signed by the side of the surface the point lies on as
// seen from the camera), h: half a voxel (a surface point lies on the face of
// its voxel, h from the centre), σ_p: a point's error against the map (voxels, depth noise), N the
// points that match (N_eff: as many independent ones); δ = (δx, δy, δz, δψ, δs): a translation, a yaw about the
// camera centre c and a scale about it, T_δ p = R_z(δψ) (1 + δs)(p − c) + c + δx. The camera
// hangs on a levelled gimbal and the attitude is read: roll and pitch are not corrected. The
// prior keeps directions the image does not constrain (a single wall fixes one) at the
// odometry's values.
//
// Thread contract: a pure function of its arguments.

#include <string>
#include <vector>

#include "core/common/image.h"
#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/geometry/camera_model.h"
#include "core/map/esdf.h"

namespace parallax::map {

struct DepthAlignmentParams {
  bool enabled = false;                   // off: images go in at the odometry's pose
  bool estimate_scale = true;             // δs: the pair's baseline length is the odometry's guess
  bool estimate_height = true;            // δz (off where a barometer holds the height)
  bool estimate_yaw = true;               // δψ (off where the compass holds the yaw)
  int pixel_stride = 8;                   // every 8th pixel in both directions (4800 of 640 x 480)
  double max_depth_m = 4.5;               // the map's ray length: farther points are not inserted either
  double match_distance_m = 0.3;          // a point farther from a mapped surface is new, not a match
  double huber_m = 0.05;
  double point_sigma_m = 0.05;            // σ_p: a voxel's quantisation and the depth's noise
  double effective_points = 50.0;         // N_eff: neighbouring points share voxels and errors, so the
                                          // fit weighs as this many independent ones, however many match
  int iterations = 8;
  double prior_position_sigma_m = 0.1;    // the odometry's error the match may take out
  double prior_yaw_sigma_rad = 0.01;      // the yaw is read (DJI attitude, 0.1°) and kept by the VIO
  double prior_scale_sigma = 0.03;        // a pair's baseline length error: a few per cent
  int min_matches = 400;                  // fewer matched points: too little overlap to judge
  double max_correction_m = 0.3;          // a larger move (camera centre or 4 m point) is refused

  void visit(ParamVisitor& v);
  void validate() const;
};

struct DepthAlignment {
  bool applied = false;
  std::string detail;            // why not applied
  Pose T_W_C = Pose::Identity(); // the pose to insert with (the input when not applied)
  double scale = 1.0;            // multiply the image's depths by this
  Vec3 translation_m = Vec3::Zero();
  double yaw_rad = 0.0;
  int matches = 0;               // points within match_distance_m of a mapped surface at the end
  double rms_before_m = 0.0;     // robust fit of the matched points before and after
  double rms_after_m = 0.0;
  // What the matched points alone say about the translation (the prior left out), in 1/m²:
  // (N_eff / N) Σ w_i J_i J_iᵀ / σ_p² over (δx, δy, δz). Zero rows for fixed directions.
  Mat3 translation_information = Mat3::Zero();
};

/// The correction that fits surface points seen from `viewpoint` (in the world, at the
/// estimated pose) to the map's surfaces: the same cost and gates as alignDepthToMap, for
/// points of any origin (a depth image's pixels, a visual odometry's landmarks). `T_W_C` of the
/// result is the identity moved by the correction (apply it to any pose the points hang on).
DepthAlignment alignPointsToMap(const std::vector<Vec3>& points, const Vec3& viewpoint, const OccupancyMap& map,
                                const Esdf& esdf, const DepthAlignmentParams& params);

/// The correction of `T_W_C` (and of the depth's scale) that fits `depth` to the map's
/// surfaces (`esdf` of `map`); `applied` false leaves the input pose and scale 1.
DepthAlignment alignDepthToMap(const DepthImage& depth, const Pose& T_W_C, const geometry::CameraIntrinsics& intrinsics,
                               const OccupancyMap& map, const Esdf& esdf, const DepthAlignmentParams& params);

}  // namespace parallax::map
