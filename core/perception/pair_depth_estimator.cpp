#include "core/perception/pair_depth_estimator.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cstdio>
#include <exception>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <thread>

#include "core/common/stopwatch.h"
#include "core/perception/grey_image.h"

namespace parallax::perception {

void BaselineRefinementParams::visit(ParamVisitor& v) {
  v.value("enabled", enabled);
  v.value("sample_step_px", sample_step_px, ParamRange::between(1, 64));
  v.value("min_correspondences", min_correspondences, ParamRange::between(8, 10000000));
  v.value("iterations", iterations, ParamRange::between(1, 50));
  v.value("robust_px", robust_px, ParamRange::positive());
  v.value("max_correction_deg", max_correction_deg, ParamRange::between(0.0, 90.0));
  v.value("max_eigenvalue_ratio", max_eigenvalue_ratio, ParamRange::between(0.0, 1.0));
  v.value("rotation_sigma_deg", rotation_sigma_deg, ParamRange::between(0.0, 10.0));
  v.value("effective_votes", effective_votes, ParamRange::positive());
}

void BaselineRefinementParams::validate() const {}

void PairDepthParams::visit(ParamVisitor& v) {
  visitEnum(v, "preset", preset, {{"ultrafast", FlowPreset::kUltraFast}, {"fast", FlowPreset::kFast}, {"medium", FlowPreset::kMedium}});
  v.value("forward_backward_max_px", forward_backward_max_px, ParamRange::positive());
  v.value("max_reprojection_px", max_reprojection_px, ParamRange::positive());
  v.value("min_triangulation_angle_deg", min_triangulation_angle_deg, ParamRange::between(0.0, 45.0));
  v.value("min_depth_m", min_depth_m, ParamRange::positive());
  v.value("max_depth_m", max_depth_m);
  v.value("reweighting_iterations", reweighting_iterations, ParamRange::between(0, 20));
  v.value("prior_depth_m", prior_depth_m, ParamRange::positive());
  v.value("threads", threads, ParamRange::between(1, 64));
  visitGroup(v, "sky", sky);
  v.value("far_free", far_free);
  v.value("far_free_min_m", far_free_min_m, ParamRange::positive());
  v.value("far_parallax_margin_px", far_parallax_margin_px, ParamRange::positive());
  v.value("far_min_baseline_m", far_min_baseline_m, ParamRange::positive());
  v.value("far_min_gradient", far_min_gradient, ParamRange::nonNegative());
  v.value("edge_window_px", edge_window_px, ParamRange::between(0, 16));
  v.value("edge_max_relative_range", edge_max_relative_range, ParamRange::positive());
  visitGroup(v, "baseline", baseline);
}

void PairDepthParams::validate() const {
  checkThat(max_depth_m > min_depth_m, "max_depth_m", "must exceed min_depth_m");
  validateGroup("sky", sky);
  validateGroup("baseline", baseline);
}

std::optional<RefinedRelativePose> refineBaselineDirection(std::span<const Correspondence> correspondences, const Mat3& R_other_ref,
                                                           const Vec3& t_prior, double focal_px,
                                                           const BaselineRefinementParams& params) {
  const double length = t_prior.norm();
  if (static_cast<int>(correspondences.size()) < params.min_correspondences || length < 1e-9) return std::nullopt;
  // x_otherᵀ (t × R x_ref) = t · a with a = R x_ref × x_other: each correspondence asks t to be
  // perpendicular to its a. The epipolar line l = t × R x_ref turns the algebraic residual
  // into the distance of x_other from the line, |l · x_other| / |l_xy|.
  std::vector<Vec3> a(correspondences.size()), r(correspondences.size()), x_other(correspondences.size());
  for (std::size_t i = 0; i < correspondences.size(); ++i)
    x_other[i] = Vec3(correspondences[i].other.x(), correspondences[i].other.y(), 1.0);
  Mat3 R = R_other_ref;
  auto rotateRays = [&] {
    for (std::size_t i = 0; i < correspondences.size(); ++i) {
      r[i] = R * Vec3(correspondences[i].ref.x(), correspondences[i].ref.y(), 1.0);
      a[i] = r[i].cross(x_other[i]);
    }
  };
  rotateRays();
  // Huber weight over the squared line normalisation, at the current t.
  auto weight = [&](std::size_t i, const Vec3& t) {
    const Vec3 l = t.cross(r[i]);
    const double den2 = l.x() * l.x() + l.y() * l.y();
    if (den2 < 1e-18) return 0.0;
    const double distance_px = std::abs(t.dot(a[i])) / std::sqrt(den2) * focal_px;
    return (distance_px <= params.robust_px ? 1.0 : params.robust_px / distance_px) / den2;
  };
  // The rotation's prior in the residuals' units (normalised image coordinates, 1 px = 1/f),
  // against votes weighed as `effective_votes` independent ones.
  const double sigma_rad = params.rotation_sigma_deg * std::numbers::pi / 180.0;
  const double rotation_information =
      sigma_rad > 0.0 ? double(correspondences.size()) / params.effective_votes / (focal_px * focal_px * sigma_rad * sigma_rad) : 0.0;
  Vec3 rotation_correction = Vec3::Zero();  // accumulated, against the odometry's R
  const Vec3 prior = t_prior / length;
  Vec3 t = prior;
  for (int it = 0; it < params.iterations; ++it) {
    Mat3 M = Mat3::Zero();
    for (std::size_t i = 0; i < a.size(); ++i) M += weight(i, t) * a[i] * a[i].transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(M);
    if (eig.info() != Eigen::Success) return std::nullopt;
    const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
    // Without parallax every a is noise and no direction stands out.
    if (!(lambda(1) > 0.0) || lambda(0) > params.max_eigenvalue_ratio * lambda(1)) return std::nullopt;
    Vec3 next = eig.eigenvectors().col(0);
    if (next.dot(t) < 0.0) next = -next;
    t = next;
    if (sigma_rad <= 0.0) continue;
    // R ← exp([δθ]ₓ) R: the residual x_other · (t × (r + δθ × r)) = t·a + δθ · (r × (x_other × t)),
    // linear in δθ; solved with the prior pulling the total correction back to the odometry's R.
    Mat3 H = rotation_information * Mat3::Identity();
    Vec3 g = rotation_information * rotation_correction;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double w = weight(i, t);
      const Vec3 c = r[i].cross(x_other[i].cross(t));
      H += w * c * c.transpose();
      g += w * c * t.dot(a[i]);
    }
    const Vec3 delta = -H.ldlt().solve(g);
    if (!delta.allFinite()) return std::nullopt;
    rotation_correction += delta;
    R = Eigen::AngleAxisd(delta.norm(), delta.norm() > 0.0 ? Vec3(delta.normalized()) : Vec3::UnitZ()).toRotationMatrix() * R;
    rotateRays();
  }
  const double turned = std::acos(std::clamp(t.dot(prior), -1.0, 1.0));
  if (turned > params.max_correction_deg * std::numbers::pi / 180.0) return std::nullopt;
  return RefinedRelativePose{t, R};
}

std::optional<Triangulation> triangulate(const Eigen::Vector2d& x_ref, const Eigen::Vector2d& x_other, const Pose& T_other_ref,
                                         int iterations, double focal_px) {
  // Rows of P_ref = [I | 0] and P_other = [R | t]; for view i: (x p3 - p1) X = 0, (y p3 - p2) X = 0.
  const Mat3 R = T_other_ref.linear();
  const Vec3 t = T_other_ref.translation();
  double w_ref = 1.0, w_other = 1.0;
  Vec3 X = Vec3::Zero();
  for (int it = 0; it <= iterations; ++it) {
    Eigen::Matrix<double, 4, 3> A;
    Eigen::Vector4d b;
    // Reference view: p1 = (1,0,0,0), p2 = (0,1,0,0), p3 = (0,0,1,0).
    A.row(0) << -1.0, 0.0, x_ref.x();
    A.row(1) << 0.0, -1.0, x_ref.y();
    b(0) = 0.0;
    b(1) = 0.0;
    A.row(0) /= w_ref;
    A.row(1) /= w_ref;
    // Other view: p_k = (R_k, t_k).
    A.row(2) = (x_other.x() * R.row(2) - R.row(0)) / w_other;
    A.row(3) = (x_other.y() * R.row(2) - R.row(1)) / w_other;
    b(2) = -(x_other.x() * t(2) - t(0)) / w_other;
    b(3) = -(x_other.y() * t(2) - t(1)) / w_other;
    const Mat3 N = A.transpose() * A;
    Eigen::LDLT<Mat3> ldlt(N);
    if (ldlt.info() != Eigen::Success) return std::nullopt;
    X = ldlt.solve(A.transpose() * b);
    // Projective depths of the estimate: the weights of the next round.
    w_ref = X.z();
    w_other = (R.row(2).dot(X) + t(2));
    if (w_ref <= 0.0 || w_other <= 0.0) return std::nullopt;
  }
  const Vec3 X_other = R * X + t;
  const double e_ref = (X.head<2>() / X.z() - x_ref).norm() * focal_px;
  const double e_other = (X_other.head<2>() / X_other.z() - x_other).norm() * focal_px;
  const Vec3 c_other_in_ref = -R.transpose() * t;
  const Vec3 ray_ref = X.normalized(), ray_other = (X - c_other_in_ref).normalized();
  Triangulation out;
  out.point_ref = X;
  out.reprojection_px = std::max(e_ref, e_other);
  out.angle_rad = std::acos(std::clamp(ray_ref.dot(ray_other), -1.0, 1.0));
  return out;
}

namespace {


// Initial flow from `from` to `to` for a scene at the prior depth (per pixel, or a plane).
cv::Mat seedFlow(const geometry::PinholeCamera& cam, const Pose& T_to_from, const DepthImage* prior, double plane_m) {
  const auto& k = cam.intrinsics();
  cv::Mat flow(k.height, k.width, CV_32FC2);
  for (int v = 0; v < k.height; ++v) {
    auto* row = flow.ptr<cv::Vec2f>(v);
    for (int u = 0; u < k.width; ++u) {
      double z = plane_m;
      if (prior && !prior->empty()) {
        const float p = prior->at(u, v);
        if (p > 0.0f && std::isfinite(p)) z = p;
      }
      const Vec3 X = T_to_from * cam.backProject(u, v, z);
      const auto px = cam.project(X);
      row[u] = px ? cv::Vec2f(float(px->x() - u), float(px->y() - v)) : cv::Vec2f(0.0f, 0.0f);
    }
  }
  return flow;
}

// Where pixel (u, v) of the reference lands in the other view, when the backward flow from
// there comes back within `max_px` (the forward-backward check); none otherwise.
std::optional<Eigen::Vector2d> consistentMatch(const cv::Mat& forward, const cv::Mat& backward, int u, int v, double max_px) {
  const cv::Vec2f fw = forward.at<cv::Vec2f>(v, u);
  const double u2 = u + fw[0], v2 = v + fw[1];
  const int iu = static_cast<int>(std::lround(u2)), iv = static_cast<int>(std::lround(v2));
  if (iu < 0 || iv < 0 || iu >= forward.cols || iv >= forward.rows) return std::nullopt;
  const cv::Vec2f bw = backward.at<cv::Vec2f>(iv, iu);
  if (std::hypot(fw[0] + bw[0], fw[1] + bw[1]) > max_px) return std::nullopt;
  return Eigen::Vector2d(u2, v2);
}

// Correspondences on a grid of every `step`-th pixel that pass the forward-backward check.
std::vector<Correspondence> consistentSamples(const geometry::PinholeCamera& cam, const cv::Mat& forward, const cv::Mat& backward,
                                              int step, double max_px) {
  std::vector<Correspondence> out;
  for (int v = 0; v < forward.rows; v += step) {
    for (int u = 0; u < forward.cols; u += step) {
      const auto m = consistentMatch(forward, backward, u, v, max_px);
      if (m) out.push_back({cam.rayThrough(u, v).head<2>(), cam.rayThrough(m->x(), m->y()).head<2>()});
    }
  }
  return out;
}

}  // namespace

PairDepthEstimator::PairDepthEstimator(const geometry::CameraIntrinsics& intrinsics, const PairDepthParams& params)
    : k_(intrinsics), params_(params) {
  validateParams(params_);
}

PairDepth PairDepthEstimator::estimate(const RgbImage& reference, const Pose& T_W_ref, const RgbImage& other,
                                       const Pose& T_W_other, const DepthImage* prior) const {
  PairDepth out;
  out.depth = DepthImage(k_.width, k_.height, 1, 0.0f);
  out.confidence = Image<float>(k_.width, k_.height, 1, 0.0f);
  const geometry::PinholeCamera cam(k_);
  Pose T_other_ref = T_W_other.inverse() * T_W_ref;
  Pose T_ref_other = T_other_ref.inverse();

  const auto t0 = SteadyClock::now();
  const cv::Mat g_ref = greyImage(reference), g_other = greyImage(other);
  const int preset = params_.preset == FlowPreset::kMedium ? cv::DISOpticalFlow::PRESET_MEDIUM
                     : params_.preset == FlowPreset::kFast ? cv::DISOpticalFlow::PRESET_FAST
                                                            : cv::DISOpticalFlow::PRESET_ULTRAFAST;
  // A flow of the input's size and type initialises DIS (OpenCV's use_input_flow).
  cv::Mat forward = seedFlow(cam, T_other_ref, prior, params_.prior_depth_m);
  cv::Mat backward = seedFlow(cam, T_ref_other, nullptr, params_.prior_depth_m);
  // The two directions are independent: with a second thread they run at once, each with its
  // own DIS instance (an instance keeps state between calls).
  auto flow = [&](const cv::Mat& from, const cv::Mat& to, cv::Mat& seeded) {
    cv::DISOpticalFlow::create(preset)->calc(from, to, seeded);
  };
  if (params_.threads > 1) {
    // An error on the second thread is rethrown here, after the join: it fails this pair only.
    std::exception_ptr backward_error;
    {
      std::jthread backward_flow([&] {
        try {
          flow(g_other, g_ref, backward);
        } catch (...) {
          backward_error = std::current_exception();
        }
      });
      flow(g_ref, g_other, forward);
    }
    if (backward_error) std::rethrow_exception(backward_error);
  } else {
    flow(g_ref, g_other, forward);
    flow(g_other, g_ref, backward);
  }
  out.flow_ms = msSince(t0);
  if (params_.baseline.enabled) {
    const std::vector<Correspondence> votes =
        consistentSamples(cam, forward, backward, params_.baseline.sample_step_px, params_.forward_backward_max_px);
    const Vec3 odometry_t = T_other_ref.translation();
    if (const auto refined =
            refineBaselineDirection(votes, T_other_ref.linear(), odometry_t, 0.5 * (k_.fx + k_.fy), params_.baseline)) {
      const double turned = std::acos(std::clamp(refined->direction.dot(odometry_t.normalized()), -1.0, 1.0));
      out.baseline_correction_deg = turned * 180.0 / std::numbers::pi;
      T_other_ref.linear() = refined->R_other_ref;
      T_other_ref.translation() = refined->direction * odometry_t.norm();  // the images have no scale: the odometry's length
      T_ref_other = T_other_ref.inverse();
    }
  }

  const auto t1 = SteadyClock::now();
  const double f = 0.5 * (k_.fx + k_.fy);
  const double min_angle = params_.min_triangulation_angle_deg * std::numbers::pi / 180.0;
  // Where a far verdict may be trusted: the flow there follows texture.
  const cv::Mat gradient = params_.far_free ? blurredGradientMagnitude(g_ref) : cv::Mat();
  const Mat3 R_ref_other = T_ref_other.linear();
  const Vec3 c_other = T_ref_other.translation();  // the other camera's centre in the reference frame
  // Far: the two rays are (nearly) parallel. With b the baseline across the ray r1, a point at
  // depth z tilts the other ray by α ≈ b / z towards r1 from the side away from the other
  // centre; α plus the margin bounds z from below: z ≥ b / (α + δ/f).
  auto farPixel = [&](int u, int v, double u2, double v2) {
    if (gradient.at<float>(v, u) < params_.far_min_gradient) return false;
    const Vec3 r1 = cam.rayThrough(u, v).normalized();
    const Vec3 r2 = (R_ref_other * cam.rayThrough(u2, v2)).normalized();
    const Vec3 across = c_other - c_other.dot(r1) * r1;
    const double b = across.norm();
    if (b < params_.far_min_baseline_m) return false;
    const Vec3 side = across / b;
    const Vec3 normal = r1.cross(side);  // of the epipolar plane
    if (std::abs(r2.dot(normal)) * f > params_.max_reprojection_px) return false;  // off the epipolar line
    const double alpha = (r1 - r2).dot(side);
    const double margin = params_.far_parallax_margin_px / f;
    if (alpha < -margin) return false;  // diverging rays: the flow is wrong
    return b / (std::max(alpha, 0.0) + margin) >= params_.far_free_min_m;
  };
  // Every pixel is independent: rows are split over threads; the result does not depend on
  // their number.
  auto triangulateRows = [&](int v0, int v1, std::size_t& valid, std::size_t& far) {
    for (int v = v0; v < v1; ++v) {
      for (int u = 0; u < k_.width; ++u) {
        const auto match = consistentMatch(forward, backward, u, v, params_.forward_backward_max_px);
        if (!match) continue;
        const double u2 = match->x(), v2 = match->y();
        const Vec3 r1 = cam.rayThrough(u, v), r2 = cam.rayThrough(u2, v2);
        const auto tri = triangulate(r1.head<2>(), r2.head<2>(), T_other_ref, params_.reweighting_iterations, f);
        const bool gated = !tri || tri->point_ref.z() < params_.min_depth_m || tri->point_ref.z() > params_.max_depth_m ||
                           tri->reprojection_px > params_.max_reprojection_px || tri->angle_rad < min_angle;
        if (gated) {
          if (params_.far_free && farPixel(u, v, u2, v2)) {
            out.depth.at(u, v) = std::numeric_limits<float>::infinity();
            ++far;
          }
          continue;
        }
        const double z = tri->point_ref.z();
        out.depth.at(u, v) = static_cast<float>(z);
        // Confidence: agreement of the two flows and of the triangulation, and enough parallax.
        const double agreement = 1.0 - tri->reprojection_px / params_.max_reprojection_px;
        const double parallax = std::min(1.0, tri->angle_rad / (4.0 * min_angle));
        out.confidence.at(u, v) = static_cast<float>(std::clamp(agreement * parallax, 0.0, 1.0));
        ++valid;
      }
    }
  };
  const int threads = std::clamp(params_.threads, 1, k_.height);
  std::vector<std::size_t> valid(threads, 0), far(threads, 0);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back(triangulateRows, k_.height * t / threads, k_.height * (t + 1) / threads, std::ref(valid[t]), std::ref(far[t]));
  }
  triangulateRows(0, k_.height / threads, valid[0], far[0]);
  for (auto& th : pool) th.join();
  for (std::size_t n : valid) out.valid += n;
  for (std::size_t n : far) out.far += n;
  if (params_.edge_window_px > 0) {
    out.edges = dropDepthEdges(out.depth, params_.edge_window_px, params_.edge_max_relative_range);
    out.valid -= out.edges;
    for (std::size_t i = 0; i < out.depth.size(); ++i)
      if (out.depth.data()[i] == 0.0f) out.confidence.data()[i] = 0.0f;
  }
  // The sky has no texture to match, but it is where nothing is within range: free rays.
  if (params_.sky.enabled) {
    const GrayImage sky = skyMask(reference, k_, T_W_ref.linear(), params_.sky);
    for (int v = 0; v < k_.height; ++v) {
      for (int u = 0; u < k_.width; ++u) {
        if (!sky.at(u, v)) continue;
        const float z = out.depth.at(u, v);
        if (std::isinf(z)) --out.far;
        else if (z > 0.0f) --out.valid;
        out.depth.at(u, v) = std::numeric_limits<float>::infinity();
        out.confidence.at(u, v) = 0.0f;
        ++out.sky;
      }
    }
  }
  out.triangulation_ms = msSince(t1);
  return out;
}

std::size_t dropDepthEdges(DepthImage& depth, int window_px, double max_relative_range) {
  const int w = depth.width(), h = depth.height();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  // Separable running min and max over the window: no estimate is neutral in both, a free ray
  // (+inf) is the farthest depth there is.
  std::vector<float> lo(depth.size()), hi(depth.size()), row_lo(depth.size()), row_hi(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const float z = depth.data()[i];
    const bool none = !(z > 0.0f);
    lo[i] = none || std::isinf(z) ? kInf : z;
    hi[i] = none ? -kInf : z;
  }
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      float a = kInf, b = -kInf;
      for (int k = std::max(0, u - window_px); k <= std::min(w - 1, u + window_px); ++k) {
        a = std::min(a, lo[std::size_t(v) * w + k]);
        b = std::max(b, hi[std::size_t(v) * w + k]);
      }
      row_lo[std::size_t(v) * w + u] = a;
      row_hi[std::size_t(v) * w + u] = b;
    }
  std::size_t dropped = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      float& z = depth.at(u, v);
      if (!(z > 0.0f) || std::isinf(z)) continue;
      float a = kInf, b = -kInf;
      for (int k = std::max(0, v - window_px); k <= std::min(h - 1, v + window_px); ++k) {
        a = std::min(a, row_lo[std::size_t(k) * w + u]);
        b = std::max(b, row_hi[std::size_t(k) * w + u]);
      }
      if (double(b) - double(a) > max_relative_range * double(z)) {
        z = 0.0f;
        ++dropped;
      }
    }
  return dropped;
}

void PairDepthEstimator::submit(const DepthRequest& request) {
  done_.push_back(estimateRequest(request));
}

DepthResult PairDepthEstimator::estimateRequest(const DepthRequest& request) const {
  const RgbImage* reference = request.reference.frame.rgb.get();
  const RgbImage* other = request.other.frame.rgb.get();
  if (!reference || !other) return DepthResult::failed(request, DepthStatus::kNoImage, "the pair's frames carry no image");
  if (request.reference.frame.sequence == request.other.frame.sequence) {
    return DepthResult::failed(request, DepthStatus::kSingleView, "a single view has no depth");
  }
  for (const RgbImage* view : {reference, other}) {
    if (view->width() != k_.width || view->height() != k_.height) {
      char text[160];
      std::snprintf(text, sizeof text, "views of %dx%d and %dx%d px; the camera is %dx%d", reference->width(),
                    reference->height(), other->width(), other->height(), k_.width, k_.height);
      return DepthResult::failed(request, DepthStatus::kInvalidViews, text);
    }
  }
  DepthResult r = DepthResult::failed(request, DepthStatus::kNoDepth, "");
  try {
    PairDepth d = estimate(*reference, request.reference.T_W_C_estimate, *other, request.other.T_W_C_estimate);
    r.valid_fraction = double(d.valid) / double(std::max<std::size_t>(1, d.depth.size()));
    r.depth = std::move(d.depth);
    if (d.valid > 0 || d.sky > 0 || d.far > 0) r.status = DepthStatus::kOk;
    else r.detail = "no pixel passed the gates (no parallax or no texture)";
  } catch (const std::exception& e) {  // OpenCV's and Ceres' errors: this pair's alone
    return DepthResult::failed(request, DepthStatus::kError, std::string("the estimator failed: ") + e.what());
  }
  return r;
}

std::vector<DepthResult> PairDepthEstimator::takeResults() {
  std::vector<DepthResult> out;
  out.swap(done_);
  return out;
}

}  // namespace parallax::perception
