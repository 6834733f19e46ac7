#include "core/map/depth_alignment.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

namespace parallax::map {

void DepthAlignmentParams::visit(ParamVisitor& v) {
  v.value("enabled", enabled);
  v.value("estimate_scale", estimate_scale);
  v.value("estimate_height", estimate_height);
  v.value("estimate_yaw", estimate_yaw);
  v.value("pixel_stride", pixel_stride, ParamRange::between(1, 64));
  v.value("max_depth_m", max_depth_m, ParamRange::positive());
  v.value("match_distance_m", match_distance_m, ParamRange::positive());
  v.value("huber_m", huber_m, ParamRange::positive());
  v.value("point_sigma_m", point_sigma_m, ParamRange::positive());
  v.value("effective_points", effective_points, ParamRange::positive());
  v.value("iterations", iterations, ParamRange::between(1, 100));
  v.value("prior_position_sigma_m", prior_position_sigma_m, ParamRange::positive());
  v.value("prior_yaw_sigma_rad", prior_yaw_sigma_rad, ParamRange::positive());
  v.value("prior_scale_sigma", prior_scale_sigma, ParamRange::positive());
  v.value("min_matches", min_matches, ParamRange::between(1, 1e7));
  v.value("max_correction_m", max_correction_m, ParamRange::positive());
}

void DepthAlignmentParams::validate() const {}

namespace {

using Vec5 = Eigen::Matrix<double, 5, 1>;
constexpr double kInitialDamping = 1e-3;  // Marquardt's λ, relative to the normal equations' diagonal
constexpr double kMinDamping = 1e-6;
constexpr int kDampingAttempts = 6;
using Mat5 = Eigen::Matrix<double, 5, 5>;

// T_δ p = R_z(δψ) (1 + δs)(p − c) + c + δx.
Vec3 corrected(const Vec3& p, const Vec3& c, const Vec5& delta) {
  const double cy = std::cos(delta[3]), sy = std::sin(delta[3]);
  const Vec3 q = (1.0 + delta[4]) * (p - c);
  return Vec3(cy * q.x() - sy * q.y(), sy * q.x() + cy * q.y(), q.z()) + c + delta.head<3>();
}

struct Fit {
  double cost = 0.0;          // truncated robust cost over all points: an unmatched one costs as at the match distance
  double matched_cost = 0.0;  // of which the matched points'
  int matches = 0;
};

double huber(double a, double k) { return a <= k ? a * a : k * (2.0 * a - k); }

// The residuals r_i = d(T_δ p_i) − h of the points within the match distance; with `H` and
// `b`, also the Gauss–Newton normal equations (Huber-weighted).
Fit evaluate(const std::vector<Vec3>& points, const Vec3& c, const Vec5& delta, const VoxelGrid& grid, const Esdf& esdf,
             double h, const DepthAlignmentParams& params, Mat5* H, Vec5* b) {
  Fit fit;
  // Beyond the box the ESDF is −max (the box is a wall to the planners): a point whose
  // interpolation reaches outside would match that instead of a surface.
  const Vec3 lo = grid.origin() + Vec3::Constant(grid.resolution());
  const Vec3 hi = grid.maxCorner() - Vec3::Constant(grid.resolution());
  const double cy = std::cos(delta[3]), sy = std::sin(delta[3]);
  for (const Vec3& p : points) {
    const Vec3 q = corrected(p, c, delta);
    if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any()) {
      fit.cost += huber(params.match_distance_m, params.huber_m);
      continue;
    }
    Vec3 g;
    const double d = esdf.distanceAndGradient(q, g);
    // The ESDF is unsigned across a one-voxel surface layer (the space behind it is unknown,
    // which counts as free): d falls to 0 at the layer's centre and rises again behind it. A
    // point whose distance grows away from the camera lies behind the surface; signing its
    // residual makes r the signed distance to the surface's face along the whole layer
    // (otherwise the layer's back face attracts points pushed into the wall).
    const double side = g.dot(q - c) > 0.0 ? -1.0 : 1.0;
    const double r = side > 0.0 ? d - h : -(d + h);
    const double a = std::abs(r);
    if (a > params.match_distance_m) {
      // Truncated: moving a point away from every surface must not pay.
      fit.cost += huber(params.match_distance_m, params.huber_m);
      continue;
    }
    ++fit.matches;
    const double w = a <= params.huber_m ? 1.0 : params.huber_m / a;
    fit.cost += huber(a, params.huber_m);
    fit.matched_cost += huber(a, params.huber_m);
    if (!H) continue;
    // ∂q/∂δψ = ẑ × (q − c − δx); ∂q/∂δs = R_z(δψ)(p − c).
    const Vec3 arm = q - c - delta.head<3>();
    const Vec3 dq_dyaw(-arm.y(), arm.x(), 0.0);
    const Vec3 pc = p - c;
    const Vec3 dq_dscale(cy * pc.x() - sy * pc.y(), sy * pc.x() + cy * pc.y(), pc.z());
    Vec5 J;
    J << g.x(), g.y(), g.z(), g.dot(dq_dyaw), g.dot(dq_dscale);
    J *= side;
    *H += w * J * J.transpose();
    *b += w * J * r;
  }
  return fit;
}

// Every `pixel_stride`-th pixel's surface point in the world, within range.
std::vector<Vec3> surfacePoints(const DepthImage& depth, const Pose& T_W_C, const geometry::CameraIntrinsics& intrinsics,
                                const DepthAlignmentParams& params) {
  const geometry::PinholeCamera camera(intrinsics);
  std::vector<Vec3> points;
  for (int v = params.pixel_stride / 2; v < depth.height(); v += params.pixel_stride) {
    for (int u = params.pixel_stride / 2; u < depth.width(); u += params.pixel_stride) {
      const float z = depth.at(u, v);
      if (!(z > 0.0f) || !std::isfinite(z) || z > params.max_depth_m) continue;
      points.push_back(T_W_C * camera.backProject(u, v, z));
    }
  }
  return points;
}

// Fixed directions: their rows and columns of the normal equations become the identity's.
void holdFixed(const DepthAlignmentParams& params, Mat5& H, Vec5& b) {
  const bool fixed[5] = {false, false, !params.estimate_height, !params.estimate_yaw, !params.estimate_scale};
  for (int i = 0; i < 5; ++i) {
    if (!fixed[i]) continue;
    H.row(i).setZero();
    H.col(i).setZero();
    H(i, i) = 1.0;
    b[i] = 0.0;
  }
}

}  // namespace

DepthAlignment alignPointsToMap(const std::vector<Vec3>& points, const Vec3& c, const OccupancyMap& map, const Esdf& esdf,
                                const DepthAlignmentParams& params) {
  const VoxelGrid& grid = map.grid();
  DepthAlignment out;
  out.T_W_C = Pose::Identity();
  const double h = 0.5 * grid.resolution();
  Vec5 delta = Vec5::Zero();
  const Fit before = evaluate(points, c, delta, grid, esdf, h, params, nullptr, nullptr);
  out.matches = before.matches;
  out.rms_before_m = before.matches > 0 ? std::sqrt(before.matched_cost / before.matches) : 0.0;
  if (before.matches < params.min_matches) {
    out.detail = std::to_string(before.matches) + " points near mapped surfaces (need " + std::to_string(params.min_matches) + ")";
    return out;
  }
  // Both terms in units of squared metres of residual summed over the points: the prior's
  // information times σ_p² N / N_eff is the data's weight N_eff / (N σ_p²) moved to its side.
  Vec5 prior_information;
  prior_information << Vec3::Constant(1.0 / (params.prior_position_sigma_m * params.prior_position_sigma_m)),
      1.0 / (params.prior_yaw_sigma_rad * params.prior_yaw_sigma_rad), 1.0 / (params.prior_scale_sigma * params.prior_scale_sigma);
  prior_information *= params.point_sigma_m * params.point_sigma_m * double(before.matches) / params.effective_points;
  Fit fit = before;
  // Levenberg–Marquardt: Gauss–Newton on a clamped, interpolated field can overshoot, so a
  // step that does not lower the whole cost is retried with more damping.
  double lambda = kInitialDamping;
  const auto objective = [&](const Fit& f, const Vec5& x) { return f.cost + x.dot(prior_information.cwiseProduct(x)); };
  for (int it = 0; it < params.iterations; ++it) {
    Mat5 H = Mat5::Zero();
    Vec5 b = Vec5::Zero();
    evaluate(points, c, delta, grid, esdf, h, params, &H, &b);
    H.diagonal() += prior_information;
    b += prior_information.cwiseProduct(delta);
    holdFixed(params, H, b);
    const double current = objective(fit, delta);
    bool accepted = false;
    Vec5 step = Vec5::Zero();
    for (int attempt = 0; attempt < kDampingAttempts && !accepted; ++attempt) {
      Mat5 A = H;
      A.diagonal() *= 1.0 + lambda;
      step = -A.ldlt().solve(b);
      if (!step.allFinite()) break;
      const Vec5 next = delta + step;
      const Fit f = evaluate(points, c, next, grid, esdf, h, params, nullptr, nullptr);
      if (f.matches >= params.min_matches && objective(f, next) < current) {
        accepted = true;
        delta = next;
        fit = f;
        lambda = std::max(kMinDamping, 0.1 * lambda);
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) break;
    if (step.head<3>().norm() < 1e-4 && std::abs(step[3]) < 1e-5 && std::abs(step[4]) < 1e-5) break;
  }
  out.matches = fit.matches;
  out.rms_after_m = fit.matches > 0 ? std::sqrt(fit.matched_cost / fit.matches) : 0.0;
  {
    Mat5 H = Mat5::Zero();
    Vec5 b = Vec5::Zero();
    evaluate(points, c, delta, grid, esdf, h, params, &H, &b);
    Mat3 info = H.topLeftCorner<3, 3>() * (params.effective_points / std::max(1, fit.matches)) /
                (params.point_sigma_m * params.point_sigma_m);
    if (!params.estimate_height) {
      info.row(2).setZero();
      info.col(2).setZero();
    }
    out.translation_information = info;
  }
  // The largest move of a point in range: the camera centre's, plus yaw and scale at the far end.
  const double move = delta.head<3>().norm() + params.max_depth_m * (std::abs(delta[3]) + std::abs(delta[4]));
  if (move > params.max_correction_m) {
    out.detail = "correction of " + std::to_string(move) + " m exceeds max_correction_m";
    return out;
  }
  if (delta.isZero()) {
    out.detail = "no better fit";
    return out;
  }
  out.applied = true;
  out.translation_m = delta.head<3>();
  out.yaw_rad = delta[3];
  out.scale = 1.0 + delta[4];
  // A pose hanging on the points, T, becomes: centre c + δx + R_z(δψ)(t − c), rotated by δψ.
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(delta[3], Vec3::UnitZ()).toRotationMatrix();
  T.translation() = c + delta.head<3>() - T.linear() * c;
  out.T_W_C = T;
  return out;
}

DepthAlignment alignDepthToMap(const DepthImage& depth, const Pose& T_W_C, const geometry::CameraIntrinsics& intrinsics,
                               const OccupancyMap& map, const Esdf& esdf, const DepthAlignmentParams& params) {
  DepthAlignment out =
      alignPointsToMap(surfacePoints(depth, T_W_C, intrinsics, params), T_W_C.translation(), map, esdf, params);
  // The scale is the depth's (applied to the image), so that the same rays meet the corrected
  // points: the camera moves with the correction of its centre, unscaled.
  out.T_W_C = out.T_W_C * T_W_C;
  return out;
}

}  // namespace parallax::map
