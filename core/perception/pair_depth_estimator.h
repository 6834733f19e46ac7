#pragma once
// Dense depth from a viewpoint pair with known poses (paper, "Depth Estimation"): the paper
// takes correspondences from MASt3R and triangulates them with the odometry poses by iterative
// DLT. MASt3R's weights cannot be used here, so the correspondences come from the strongest
// classical equivalent (perception-and-metrics.md §1):
//   1. DIS optical flow (OpenCV) both ways, each seeded from the known relative pose and a
//      depth prior (the map's depth for the view, or a plane at the planned viewing distance),
//      so that wide baselines still match;
//   2. a forward-backward consistency check;
//   3. the direction of the baseline re-estimated from the correspondences (baseline.enabled,
//      on; the rotation and the baseline's length stay the odometry's;
//      refineBaselineDirection): the odometry's direction is 1.2° off (median) over a stream
//      pair's 0.5 m, and along a forward baseline that bends the depth by several per cent;
//   4. iteratively re-weighted linear triangulation (Hartley & Sturm 1997) per pixel;
//   5. gates: positive depth in both views, reprojection error in both views, triangulation
//      angle, depth range; a confidence per pixel;
//   6. the sky (SkyMask) and far textured pixels become free rays: no surface within range.
// A learned estimator replaces this class behind the same DepthEstimator interface.
//
// Thread contract: estimate() is const and reentrant; submit()/takeResults() from one thread.

#include <optional>
#include <span>
#include <vector>

#include "core/common/image.h"
#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/geometry/camera_model.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/sky_mask.h"

namespace parallax::perception {

enum class FlowPreset : std::uint8_t { kUltraFast, kFast, kMedium };

/// The baseline's direction from the correspondences (refineBaselineDirection).
struct BaselineRefinementParams {
  // On: the stream pairs' forward baselines make the odometry's direction error (1.2° median)
  // a depth error of several per cent; from the images, the map on one flight gains ACC
  // 0.518 -> 0.568, 0.544 -> 0.562, 0.551 -> 0.590 (industrial seeds 1-3; docs/benchmarks.md).
  bool enabled = true;
  int sample_step_px = 4;            // every n-th pixel in both directions votes
  int min_correspondences = 500;     // fewer: the odometry's direction stays
  int iterations = 5;                // re-weighting rounds
  double robust_px = 1.0;            // Huber threshold on the distance to the epipolar line
  // Larger corrections are taken for a failure (a repeated texture, a moving object), not
  // for the odometry's error: atan(0.25 m / 1 m) is four times its rms relative error.
  double max_correction_deg = 15.0;
  // The smallest eigenvalue of the normal matrix against the middle one: above this no
  // direction stands out (every point far away, or the flow is noise).
  double max_eigenvalue_ratio = 0.1;
  // The rotation between the views is read (yaw) and the gimbal levelled, but the VIO's
  // relative rotation over a pair's hop is still 0.15° off (median; up to 0.9°, industrial):
  // 1–7 px, which a direction-only fit turns into a wrong baseline. > 0: R is refined too,
  // under a prior of this σ. 0 (default): R is held; 0.5 helped on one industrial shadow
  // flight and hurt on another (docs/benchmarks.md).
  double rotation_sigma_deg = 0.0;
  double effective_votes = 200.0;    // the votes weigh as this many independent ones against that prior

  void visit(ParamVisitor& v);
  void validate() const;
};

/// A correspondence in normalised coordinates (z = 1) of the reference and the other view.
struct Correspondence {
  Eigen::Vector2d ref = Eigen::Vector2d::Zero();
  Eigen::Vector2d other = Eigen::Vector2d::Zero();
};

/// The relative pose of a pair's two views as the images see it: the unit baseline direction
/// t/|t| of X_other = R X_ref + t and, with `rotation_sigma_deg` > 0, a small correction of R,
/// fitted to the epipolar constraint x_otherᵀ [t]ₓ R x_ref = 0 (iteratively re-weighted least
/// squares on the distance to the epipolar line, Huber-weighted, started from the odometry's R
/// and `t_prior`; R and t alternate, R under a prior of `rotation_sigma_deg`). None when there
/// are too few correspondences or the answer is ill-conditioned (no parallax: every point far
/// away) or turns by more than `max_correction_deg` from the prior.
struct RefinedRelativePose {
  Vec3 direction = Vec3::UnitX();
  Mat3 R_other_ref = Mat3::Identity();
};
std::optional<RefinedRelativePose> refineBaselineDirection(std::span<const Correspondence> correspondences, const Mat3& R_other_ref,
                                                           const Vec3& t_prior, double focal_px,
                                                           const BaselineRefinementParams& params);

struct PairDepthParams {
  FlowPreset preset = FlowPreset::kMedium;
  double forward_backward_max_px = 1.0;
  double max_reprojection_px = 1.0;
  double min_triangulation_angle_deg = 1.5;
  double min_depth_m = 0.3;
  double max_depth_m = 8.0;
  int reweighting_iterations = 3;
  double prior_depth_m = 3.0;  // the seeding plane when no depth prior is given
  int threads = 2;             // flow (both directions at once) and triangulation threads (the machine's cores)
  SkyMaskParams sky;           // sky pixels become free rays (+inf): nothing within range
  // A textured pixel whose flow fits the epipolar geometry but shows too little parallax to
  // triangulate is far: when even its depth lower bound (the parallax plus
  // `far_parallax_margin_px`) is beyond `far_free_min_m`, it becomes a free ray (+inf). Without
  // this a level camera outdoors carves no free space at its own height (docs/perception.md).
  bool far_free = true;
  double far_free_min_m = 5.0;         // at least the map's max_ray_length_m
  double far_parallax_margin_px = 1.0;
  double far_min_baseline_m = 0.1;     // across the ray
  double far_min_gradient = 2.0;       // grey levels per pixel after a 5 x 5 blur: textured
  // Depth edges: the flow blends a near surface's edge with what lies behind it, so pixels at a
  // depth discontinuity triangulate in mid-air between the two ("flying pixels"). Measured:
  // on a random hall's 1.1 m doorways (indoor-1, oracle poses) they filled the opening with
  // occupied voxels and no plan passed. A pixel whose depths within `edge_window_px` (a
  // free ray counts as infinitely far) span more than `edge_max_relative_range` of its own
  // depth gives no estimate (0: off).
  int edge_window_px = 2;
  double edge_max_relative_range = 0.1;
  BaselineRefinementParams baseline;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// One triangulated correspondence in the reference camera's frame.
struct Triangulation {
  Vec3 point_ref = Vec3::Zero();
  double reprojection_px = 0.0;  // the larger of the two views
  double angle_rad = 0.0;        // between the two viewing rays at the point
};

/// Iteratively re-weighted linear-LS triangulation of normalised image points x_ref, x_other
/// (z = 1) with X_other = T_other_ref * X_ref. None when the point is behind a camera or the
/// system is degenerate. `focal_px` converts the reprojection error to pixels.
std::optional<Triangulation> triangulate(const Eigen::Vector2d& x_ref, const Eigen::Vector2d& x_other, const Pose& T_other_ref,
                                         int iterations, double focal_px);

struct PairDepth {
  DepthImage depth;        // z-depth of the reference view, 0 = no estimate
  Image<float> confidence; // 0..1
  std::size_t valid = 0;
  std::size_t sky = 0;     // pixels masked as sky (depth +inf)
  std::size_t far = 0;     // pixels beyond far_free_min_m (depth +inf)
  std::size_t edges = 0;   // pixels dropped at depth discontinuities (edge_window_px)
  double flow_ms = 0.0;
  double triangulation_ms = 0.0;
  std::optional<double> baseline_correction_deg;  // how far the baseline's direction was turned
};

/// Sets to 0 (no estimate) every finite depth whose window of +-`window_px` spans more than
/// `max_relative_range` of it (PairDepthParams::edge_window_px); returns how many.
std::size_t dropDepthEdges(DepthImage& depth, int window_px, double max_relative_range);

class PairDepthEstimator final : public DepthEstimator {
 public:
  PairDepthEstimator(const geometry::CameraIntrinsics& intrinsics, const PairDepthParams& params);

  /// Depth of `reference` from the pair; `prior` (optional) seeds the flow.
  PairDepth estimate(const RgbImage& reference, const Pose& T_W_ref, const RgbImage& other, const Pose& T_W_other,
                     const DepthImage* prior = nullptr) const;

  std::string_view name() const override { return "pairs"; }
  bool wantsStills() const override { return true; }  // at the camera's resolution (its intrinsics)
  void submit(const DepthRequest& request) override;
  std::vector<DepthResult> takeResults() override;

 private:
  DepthResult estimateRequest(const DepthRequest& request) const;
  geometry::CameraIntrinsics k_;
  PairDepthParams params_;
  std::vector<DepthResult> done_;
};

}  // namespace parallax::perception
