#include "core/perception/visual_inertial_odometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>
#include <ceres/ceres.h>

#include "core/common/stopwatch.h"
#include "core/perception/pair_depth_estimator.h"

namespace parallax::perception {

void RelocalisationParams::visit(ParamVisitor& v) {
  v.value("enabled", enabled);
  v.value("search_radius_px", search_radius_px, ParamRange::positive());
  v.value("max_hamming", max_hamming, ParamRange::between(0, 256));
  v.value("ratio", ratio, ParamRange::between(0.0, 1.0));
  v.value("min_matches", min_matches, ParamRange::between(1, 1000));
  v.value("max_view_angle_deg", max_view_angle_deg, ParamRange::between(0.0, 180.0));
  v.value("max_distance_ratio", max_distance_ratio, ParamRange::between(1.0, 100.0));
  v.value("max_dormant", max_dormant, ParamRange::between(0, 1000000));
  v.value("min_dormant_parallax_deg", min_dormant_parallax_deg, ParamRange::between(0.0, 90.0));
  v.value("anchor_recovered", anchor_recovered);
}

void RelocalisationParams::validate() const {}

void LoopClosureParams::visit(ParamVisitor& v) {
  v.value("enabled", enabled);
  v.value("min_age_s", min_age_s, ParamRange::nonNegative());
  v.value("search_radius_px", search_radius_px, ParamRange::positive());
  v.value("min_inliers", min_inliers, ParamRange::between(3, 10000));
  v.value("min_inlier_share", min_inlier_share, ParamRange::between(0.0, 1.0));
  v.value("min_shift_m", min_shift_m, ParamRange::nonNegative());
  v.value("max_shift_m", max_shift_m);
  v.value("min_interval_s", min_interval_s, ParamRange::nonNegative());
}

void LoopClosureParams::validate() const {
  checkRange("max_shift_m", max_shift_m, min_shift_m, 100.0);
}

void VioParams::visit(ParamVisitor& v) {
  visitGroup(v, "tracker", tracker);
  visitGroup(v, "relocalisation", relocalisation);
  visitGroup(v, "loop_closure", loop_closure);
  v.value("window_keyframes", window_keyframes, ParamRange::between(2, 50));
  v.value("keyframe_parallax_px", keyframe_parallax_px, ParamRange::positive());
  v.value("keyframe_max_interval_s", keyframe_max_interval_s, ParamRange::positive());
  v.value("keyframe_min_interval_s", keyframe_min_interval_s);
  v.value("keyframe_min_shared_tracks", keyframe_min_shared_tracks, ParamRange::nonNegative());
  v.value("reprojection_sigma_px", reprojection_sigma_px, ParamRange::positive());
  v.value("robust_loss_px", robust_loss_px, ParamRange::positive());
  v.value("velocity_random_walk_m_per_sqrt_s", velocity_random_walk_m_per_sqrt_s, ParamRange::positive());
  v.value("velocity_bias_mps", velocity_bias_mps, ParamRange::nonNegative());
  v.value("displacement_sigma_floor_m", displacement_sigma_floor_m, ParamRange::positive());
  v.value("yaw_sigma_deg", yaw_sigma_deg, ParamRange::positive());
  v.value("height_sigma_m", height_sigma_m, ParamRange::positive());
  v.value("min_triangulation_angle_deg", min_triangulation_angle_deg, ParamRange::between(0.0, 90.0));
  v.value("min_depth_m", min_depth_m, ParamRange::positive());
  v.value("max_depth_m", max_depth_m);
  v.value("max_reprojection_px", max_reprojection_px, ParamRange::positive());
  v.value("max_iterations", max_iterations, ParamRange::between(1, 1000));
  v.value("frame_max_iterations", frame_max_iterations, ParamRange::between(1, 1000));
  v.value("good_min_landmarks", good_min_landmarks, ParamRange::nonNegative());
  v.value("degraded_min_landmarks", degraded_min_landmarks);
  v.value("lost_after_s", lost_after_s, ParamRange::positive());
  v.value("mature_observations", mature_observations, ParamRange::between(2, 1000));
  v.value("consistency_gate_sigma", consistency_gate_sigma, ParamRange::positive());
  v.value("frame_history", frame_history, ParamRange::between(16, 100000));
  v.value("keep_trace", keep_trace);
}

void VioParams::validate() const {
  validateGroup("tracker", tracker);
  validateGroup("relocalisation", relocalisation);
  validateGroup("loop_closure", loop_closure);
  checkRange("keyframe_min_interval_s", keyframe_min_interval_s, 0.0, keyframe_max_interval_s);
  checkRange("max_depth_m", max_depth_m, min_depth_m, 1e4);
  checkRange("degraded_min_landmarks", degraded_min_landmarks, 1, std::max(1, good_min_landmarks));
}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::size_t kConsensusSeeds = 24;  // 276 centre hypotheses: a few tenths of a millisecond

// ---- residuals (Ceres, automatic derivatives) ----------------------------------------------
// The state block is s = (x, y, z, ψ): the camera centre in the world and its yaw.

// Reprojection: the landmark X_W seen in the camera, X_C = R_CY · R_z(−ψ) · (X_W − p), against the
// tracked pixel, in units of the pixel noise σ_px.
struct ReprojectionError {
  ReprojectionError(const Eigen::Vector2d& uv, const Mat3& R_C_Y, const geometry::CameraIntrinsics& k, double sigma)
      : uv(uv), R(R_C_Y), fx(k.fx), fy(k.fy), cx(k.cx), cy(k.cy), inv_sigma(1.0 / sigma) {}
  template <class T>
  bool operator()(const T* s, const T* X, T* r) const {
    const T dx = X[0] - s[0], dy = X[1] - s[1], dz = X[2] - s[2];
    const T c = ceres::cos(s[3]), sn = ceres::sin(s[3]);
    const T e0 = c * dx + sn * dy, e1 = -sn * dx + c * dy;
    T xc[3];
    for (int i = 0; i < 3; ++i) xc[i] = R(i, 0) * e0 + R(i, 1) * e1 + R(i, 2) * dz;
    if (xc[2] < T(1e-3)) return false;  // behind the camera: not a valid step
    r[0] = (fx * xc[0] / xc[2] + cx - uv.x()) * inv_sigma;
    r[1] = (fy * xc[1] / xc[2] + cy - uv.y()) * inv_sigma;
    return true;
  }
  Eigen::Vector2d uv;
  Mat3 R;
  double fx, fy, cx, cy, inv_sigma;
};

// Velocity readings between two keyframes: p_j − p_i − ∫ v dt = 0 (σ grows with the interval).
struct DisplacementError {
  DisplacementError(const Vec3& d, double sigma) : d(d), inv_sigma(1.0 / sigma) {}
  template <class T>
  bool operator()(const T* si, const T* sj, T* r) const {
    for (int a = 0; a < 3; ++a) r[a] = (sj[a] - si[a] - d[a]) * inv_sigma;
    return true;
  }
  Vec3 d;
  double inv_sigma;
};

// A frame's position against its velocity-integrated prediction (motion-only solves).
struct PositionPrior {
  PositionPrior(const Vec3& p, double sigma) : p(p), inv_sigma(1.0 / sigma) {}
  template <class T>
  bool operator()(const T* s, T* r) const {
    for (int a = 0; a < 3; ++a) r[a] = (s[a] - p[a]) * inv_sigma;
    return true;
  }
  Vec3 p;
  double inv_sigma;
};

// The attitude reading's yaw and the barometer's height: r = (wrap(ψ − ψ_reading)/σ_ψ, (z − z_baro)/σ_z).
struct AttitudeHeightPrior {
  AttitudeHeightPrior(double yaw, double z, double sigma_yaw, double sigma_z)
      : yaw(yaw), z(z), inv_sigma_yaw(1.0 / sigma_yaw), inv_sigma_z(1.0 / sigma_z) {}
  template <class T>
  bool operator()(const T* s, T* r) const {
    const T d = s[3] - yaw;
    r[0] = ceres::atan2(ceres::sin(d), ceres::cos(d)) * inv_sigma_yaw;
    r[1] = (s[2] - z) * inv_sigma_z;
    return true;
  }
  double yaw, z, inv_sigma_yaw, inv_sigma_z;
};

// The camera centre closest to the lines through the landmarks X_i along the observed rays d_i
// (unit, world frame): Σ (I − d dᵀ) c = Σ (I − d dᵀ) X.
std::optional<Vec3> centreFromRays(const std::vector<Vec3>& X, const std::vector<Vec3>& d, const std::vector<std::size_t>& use) {
  Mat3 M = Mat3::Zero();
  Vec3 r = Vec3::Zero();
  for (const std::size_t i : use) {
    const Mat3 P = Mat3::Identity() - d[i] * d[i].transpose();
    M += P;
    r += P * X[i];
  }
  Eigen::LDLT<Mat3> ldlt(M);
  if (ldlt.info() != Eigen::Success || std::abs(M.determinant()) < 1e-9) return std::nullopt;
  return ldlt.solve(r);
}

// Which 3D–2D matches one camera centre explains when the orientation is known (the yaw is read,
// the gimbal level): two matches fix the centre, every pair is tried in order (deterministic),
// the largest set within `max_px` wins and the centre is refitted on it. Hypotheses come from
// the first `max_seeds` matches (the caller orders them best first).
struct Consensus {
  std::vector<std::size_t> inliers;
  Vec3 centre = Vec3::Zero();
};
Consensus consensusByCentre(const std::vector<Vec3>& X, const std::vector<Eigen::Vector2d>& uv, const Mat3& R_W_C,
                            const geometry::PinholeCamera& cam, double max_px, std::size_t max_seeds) {
  std::vector<Vec3> d;
  for (const auto& p : uv) d.push_back((R_W_C * cam.rayThrough(p.x(), p.y())).normalized());
  const Mat3 R_C_W = R_W_C.transpose();
  auto inliersOf = [&](const Vec3& c) {
    std::vector<std::size_t> in;
    for (std::size_t i = 0; i < X.size(); ++i) {
      const Vec3 Xc = R_C_W * (X[i] - c);
      if (Xc.z() <= 1e-3) continue;
      if ((*cam.project(Xc) - uv[i]).norm() <= max_px) in.push_back(i);
    }
    return in;
  };
  Consensus best;
  const std::size_t seeds = std::min(X.size(), max_seeds);
  for (std::size_t i = 0; i < seeds; ++i) {
    for (std::size_t j = i + 1; j < seeds; ++j) {
      const auto c = centreFromRays(X, d, {i, j});
      if (!c) continue;
      std::vector<std::size_t> in = inliersOf(*c);
      if (in.size() > best.inliers.size()) best = {std::move(in), *c};
    }
  }
  if (best.inliers.size() >= 2) {
    if (const auto c = centreFromRays(X, d, best.inliers)) best = {inliersOf(*c), *c};
  }
  return best;
}

ceres::Solver::Options solverOptions(int iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_SCHUR;
  o.max_num_iterations = iterations;
  o.num_threads = 1;  // deterministic, and the depth workers have the other core
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

}  // namespace

VisualInertialOdometry::VisualInertialOdometry(const geometry::CameraIntrinsics& intrinsics, double gimbal_pitch_down_rad,
                                               const VioStart& start, const VioParams& params)
    : k_(intrinsics), start_(start), params_(params), tracker_(params.tracker) {
  validateParams(params_);
  R_C_Y_ = (Eigen::AngleAxisd(gimbal_pitch_down_rad, Vec3::UnitY()).matrix() * rotationBodyFromOptical()).transpose();
}

VisualInertialOdometry::~VisualInertialOdometry() = default;

// ---- readings --------------------------------------------------------------------------

void VisualInertialOdometry::addTelemetry(const Telemetry& telemetry) {
  if (!readings_.empty() && telemetry.stamp <= readings_.back().stamp) return;  // out of order: ignored
  readings_.push_back(telemetry);
  // Keep what the window and the latest frame may still integrate over.
  TimePoint keep_from = telemetry.stamp;
  if (!window_.empty()) keep_from = std::min(keep_from, window_.front().stamp);
  if (last_frame_) keep_from = std::min(keep_from, last_frame_->stamp);
  while (readings_.size() > 2 && readings_[1].stamp < keep_from - fromSeconds(1.0)) readings_.pop_front();
}

std::deque<Telemetry>::const_iterator VisualInertialOdometry::firstReadingAfter(TimePoint t) const {
  return std::upper_bound(readings_.begin(), readings_.end(), t, [](TimePoint a, const Telemetry& r) { return a < r.stamp; });
}

Vec3 VisualInertialOdometry::displacement(TimePoint from, TimePoint to) const {
  if (readings_.empty() || to <= from) return Vec3::Zero();
  // The velocity is piecewise linear through the readings (held before the first and after the
  // last): the trapezoid rule over the breakpoints integrates it exactly.
  auto velocityAt = [&](TimePoint t) -> Vec3 {
    if (t <= readings_.front().stamp) return readings_.front().velocity_W_mps;
    if (t >= readings_.back().stamp) return readings_.back().velocity_W_mps;
    const auto it = firstReadingAfter(t);
    const Telemetry& b = *it;
    const Telemetry& a = *std::prev(it);
    const double w = toSeconds(t - a.stamp) / toSeconds(b.stamp - a.stamp);
    return (1.0 - w) * a.velocity_W_mps + w * b.velocity_W_mps;
  };
  Vec3 sum = Vec3::Zero();
  TimePoint t = from;
  Vec3 v = velocityAt(from);
  for (auto it = firstReadingAfter(from); it != readings_.end() && it->stamp < to; ++it) {
    sum += 0.5 * (v + it->velocity_W_mps) * toSeconds(it->stamp - t);
    t = it->stamp;
    v = it->velocity_W_mps;
  }
  sum += 0.5 * (v + velocityAt(to)) * toSeconds(to - t);
  return sum;
}

std::optional<Telemetry> VisualInertialOdometry::readingAt(TimePoint t) const {
  if (readings_.empty()) return std::nullopt;
  const auto it = std::lower_bound(readings_.begin(), readings_.end(), t, [](const Telemetry& r, TimePoint a) { return r.stamp < a; });
  if (it == readings_.end()) return readings_.back();
  if (it == readings_.begin()) return *it;
  const auto prev = std::prev(it);
  return (t - prev->stamp) < (it->stamp - t) ? *prev : *it;
}

double VisualInertialOdometry::yawRate() const {
  if (readings_.size() < 2) return 0.0;
  const Telemetry& a = readings_[readings_.size() - 2];
  const Telemetry& b = readings_.back();
  return angleDiff(b.yaw_rad, a.yaw_rad) / toSeconds(b.stamp - a.stamp);
}

double VisualInertialOdometry::yawAt(TimePoint t) const {
  if (readings_.empty()) return 0.0;
  if (t <= readings_.front().stamp) return readings_.front().yaw_rad;
  // A frame newer than the last reading (10 Hz readings, 15 Hz frames): at 1 rad/s holding the
  // last yaw would be 0.1 rad off, and the tight prior would push the error into the position.
  if (t >= readings_.back().stamp) return wrapAngle(readings_.back().yaw_rad + yawRate() * toSeconds(t - readings_.back().stamp));
  const auto it = firstReadingAfter(t);
  const Telemetry& a = *std::prev(it);
  const double w = toSeconds(t - a.stamp) / toSeconds(it->stamp - a.stamp);
  return wrapAngle(a.yaw_rad + w * angleDiff(it->yaw_rad, a.yaw_rad));
}

double VisualInertialOdometry::yawSigmaAt(TimePoint t) const {
  const double sigma = params_.yaw_sigma_deg * kDeg;
  if (readings_.empty() || t <= readings_.back().stamp) return sigma;
  // The rate may change within the gap: half its extrapolated change as the extra σ.
  return sigma + 0.5 * std::abs(yawRate()) * toSeconds(t - readings_.back().stamp);
}

double VisualInertialOdometry::heightPriorAt(TimePoint t) const {
  const auto r = readingAt(t);
  return start_.position_W.z() + (r ? r->height_m : 0.0);
}

VisualInertialOdometry::State VisualInertialOdometry::predict(TimePoint stamp) const {
  State s;
  Vec3 p = start_.position_W;
  if (last_frame_) p = last_frame_->state.position() + displacement(last_frame_->stamp, stamp);
  s.x[0] = p.x();
  s.x[1] = p.y();
  s.x[2] = p.z();
  // The reading's yaw, with the correction the last solve found (the readings are absolute).
  const double correction = last_frame_ ? angleDiff(last_frame_->state.x[3], yawAt(last_frame_->stamp)) : 0.0;
  s.x[3] = wrapAngle(yawAt(stamp) + correction);
  return s;
}

Pose VisualInertialOdometry::cameraPose(const State& s) const {
  Pose T = Pose::Identity();
  T.linear() = rotationFromYaw(s.x[3]) * R_C_Y_.transpose();
  T.translation() = s.position();
  return T;
}

// ---- frames ----------------------------------------------------------------------------

void VisualInertialOdometry::addFrame(const CameraFrame& frame) {
  if (readings_.empty()) return;  // no attitude yet: the first frames cannot be placed
  if (last_frame_ && frame.sequence <= last_frame_->sequence) return;
  const auto t0 = SteadyClock::now();
  State s = predict(frame.stamp);
  VioFrameTrace record;
  if (params_.keep_trace) {
    record.sequence = frame.sequence;
    record.stamp_s = toSeconds(frame.stamp.time_since_epoch());
    record.predicted = s.position();
  }
  int visible = 0;
  if (frame.rgb && frame.rgb->width() == k_.width && frame.rgb->height() == k_.height) {
    std::vector<FeatureTrack> tracks = relabel(tracker_.track(*frame.rgb));
    const auto t1 = SteadyClock::now();
    stats_.tracking_ms += msBetween(t0, t1);
    visible = visibleLandmarks(tracks);
    record.tracks = static_cast<int>(tracks.size());
    bool accepted = true;
    if (visible >= params_.degraded_min_landmarks && !refineFrame(s, frame.stamp, tracks)) {
      ++stats_.rejected_solves;
      record.rejected = true;
      accepted = false;
    }
    record.refined = s.position();
    const auto t2 = SteadyClock::now();
    stats_.frame_solve_ms += msBetween(t1, t2);
    if (wantKeyframe(s, frame.stamp, tracks)) {
      const KeyframeOutcome outcome = addKeyframe(frame.sequence, frame.stamp, s, tracks);
      stats_.window_solve_ms += msSince(t2);
      s = window_.back().state;
      visible = visibleLandmarks(tracks);
      record.keyframe = true;
      record.relocated = outcome.relocated;
      record.loop_shift_m = outcome.loop_shift_m;
      record.rejected = record.rejected || outcome.rejected;
      record.window_shift_m = outcome.window_shift_m;
      if (!outcome.rejected) rememberStructure();
    }
    if (accepted && visible >= params_.good_min_landmarks) anchor_stamp_ = frame.stamp;
  } else {
    record.refined = s.position();
  }
  if (params_.keep_trace) {
    record.estimate = s.position();
    record.yaw_rad = s.x[3];
    record.visible = visible;
    record.landmarks = static_cast<int>(landmarks_.size());
    trace_.push_back(record);
  }
  updateQuality(frame.stamp, visible);
  ++(quality_ == OdometryQuality::kGood ? stats_.good_frames
     : quality_ == OdometryQuality::kDegraded ? stats_.degraded_frames : stats_.lost_frames);
  last_frame_ = FrameRecord{frame.sequence, frame.stamp, s};
  frames_.push_back(*last_frame_);
  while (frames_.size() > static_cast<std::size_t>(params_.frame_history)) frames_.pop_front();
  ++stats_.frames;
  stats_.visible_landmarks = visible;
  stats_.landmarks = static_cast<int>(landmarks_.size());
  stats_.dormant = static_cast<int>(dormant_.size());
  stats_.last_frame_ms = msSince(t0);
  stats_.max_frame_ms = std::max(stats_.max_frame_ms, stats_.last_frame_ms);
  stats_.total_ms += stats_.last_frame_ms;
}

int VisualInertialOdometry::visibleLandmarks(const std::vector<FeatureTrack>& tracks) const {
  int n = 0;
  for (const FeatureTrack& t : tracks) n += landmarks_.contains(t.id) ? 1 : 0;
  return n;
}

bool VisualInertialOdometry::refineFrame(State& s, TimePoint stamp, const std::vector<FeatureTrack>& tracks) const {
  if (window_.empty()) return true;  // no keyframe yet, hence no landmark to solve against
  ceres::Problem problem;
  State x = s;
  problem.AddParameterBlock(x.x, 4);
  std::vector<Landmark> fixed;  // copies: the window's landmarks stay untouched here
  fixed.reserve(tracks.size());
  ceres::LossFunction* huber = new ceres::HuberLoss(params_.robust_loss_px / params_.reprojection_sigma_px);
  const Pose T_C_W = cameraPose(x).inverse();
  int used = 0;
  for (const FeatureTrack& t : tracks) {
    const auto it = landmarks_.find(t.id);
    if (it == landmarks_.end()) continue;
    const Vec3 X(it->second.X[0], it->second.X[1], it->second.X[2]);
    if ((T_C_W * X).z() < params_.min_depth_m) continue;
    fixed.push_back(it->second);
    auto* cost = new ceres::AutoDiffCostFunction<ReprojectionError, 2, 4, 3>(
        new ReprojectionError(t.pixel, R_C_Y_, k_, params_.reprojection_sigma_px));
    problem.AddResidualBlock(cost, huber, x.x, fixed.back().X);
    problem.SetParameterBlockConstant(fixed.back().X);
    ++used;
  }
  if (used < params_.degraded_min_landmarks) {
    if (fixed.empty()) delete huber;  // the problem owns it only once a block uses it
    return true;
  }
  // The prior is the last keyframe carried by the readings, not the previous frame: anchored
  // on the previous frame, a run of small corrections towards a wrong set of landmarks (each
  // within the gate) walked the pose 0.3 m off in 2 s, and the window solve that would have
  // pulled it back was refused as too large a move.
  const Keyframe& anchor_keyframe = window_.back();
  const TimePoint anchor = anchor_keyframe.stamp;
  const Vec3 expected = carriedByReadings(anchor_keyframe, stamp);
  const double sigma = readingsSigma(toSeconds(stamp - anchor));
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PositionPrior, 3, 4>(new PositionPrior(expected, sigma)), nullptr, x.x);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AttitudeHeightPrior, 2, 4>(new AttitudeHeightPrior(
                               yawAt(stamp), heightPriorAt(stamp), yawSigmaAt(stamp), params_.height_sigma_m)),
                           nullptr, x.x);
  ceres::Solver::Options options = solverOptions(params_.frame_max_iterations);
  options.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return true;
  if ((x.position() - expected).norm() > params_.consistency_gate_sigma * predictionSigma(stamp, anchor)) return false;
  s = x;
  return true;
}

bool VisualInertialOdometry::wantKeyframe(const State& s, TimePoint stamp, const std::vector<FeatureTrack>& tracks) const {
  if (window_.empty()) return true;
  const Keyframe& last = window_.back();
  // Parallax is what a keyframe adds: the image motion a rotation explains is taken out, so a
  // drone turning on the spot does not flush the window's baselines with keyframes.
  const Mat3 R_cur_last = (cameraPose(s).linear().transpose() * cameraPose(last.state).linear());
  const double dt = toSeconds(stamp - last.stamp);
  if (dt < params_.keyframe_min_interval_s) return false;
  if (dt >= params_.keyframe_max_interval_s) return true;
  std::vector<double> moved;
  for (const FeatureTrack& t : tracks) {
    const auto it = last.observations.find(t.id);
    if (it == last.observations.end()) continue;
    const Vec3 ray = R_cur_last * Vec3((it->second.x() - k_.cx) / k_.fx, (it->second.y() - k_.cy) / k_.fy, 1.0);
    if (ray.z() <= 1e-3) continue;
    const Eigen::Vector2d rotated(k_.fx * ray.x() / ray.z() + k_.cx, k_.fy * ray.y() / ray.z() + k_.cy);
    moved.push_back((t.pixel - rotated).norm());
  }
  if (static_cast<int>(moved.size()) < params_.keyframe_min_shared_tracks) return true;
  std::nth_element(moved.begin(), moved.begin() + moved.size() / 2, moved.end());
  return moved[moved.size() / 2] >= params_.keyframe_parallax_px;
}

VisualInertialOdometry::KeyframeOutcome VisualInertialOdometry::addKeyframe(std::uint64_t sequence, TimePoint stamp,
                                                                           const State& s, std::vector<FeatureTrack>& tracks) {
  KeyframeOutcome outcome;
  Keyframe kf{sequence, stamp, s, {}};
  for (const FeatureTrack& t : tracks) kf.observations.emplace(t.id, t.pixel);
  window_.push_back(std::move(kf));
  ++stats_.keyframes;
  const std::vector<std::optional<Descriptor>> descriptors =
      params_.relocalisation.enabled ? tracker_.describe() : std::vector<std::optional<Descriptor>>(tracks.size());
  outcome.relocated = relocate(tracks, descriptors);
  if (outcome.relocated == 0) outcome.loop_shift_m = closeLoop(tracks, descriptors);
  triangulateNew();
  solveWindow(outcome);
  const std::unordered_set<std::uint64_t> alive = idsOf(tracks);
  pruneOutliers(alive);
  slideWindow(alive);
  rememberAppearance(tracks, descriptors);
  // The solve moved the keyframes: the frames they are keep the new poses.
  for (const Keyframe& w : window_) {
    const auto it = std::lower_bound(frames_.begin(), frames_.end(), w.sequence,
                                     [](const FrameRecord& f, std::uint64_t q) { return f.sequence < q; });
    if (it != frames_.end() && it->sequence == w.sequence) it->state = w.state;
  }
  return outcome;
}

void VisualInertialOdometry::rememberStructure() {
  const Keyframe& newest = window_.back();
  TrackedStructure st;
  st.keyframe_sequence = newest.sequence;
  st.stamp = newest.stamp;
  st.camera_centre_W = newest.state.position();
  for (const auto& [id, uv] : newest.observations) {
    const auto found = landmarks_.find(id);
    if (found == landmarks_.end()) continue;
    const Landmark& l = found->second;
    // A landmark the solve refined from several views, or one that carries an older pose:
    // a point fresh from two views has its depth error still in it.
    int views = 0;
    for (const Keyframe& kf : window_) views += kf.observations.contains(id) ? 1 : 0;
    if (!l.mature && !l.anchored && views < params_.mature_observations) continue;
    st.points_W.emplace_back(l.X[0], l.X[1], l.X[2]);
  }
  structure_ = std::move(st);
}

void VisualInertialOdometry::triangulateNew() {
  fresh_.clear();
  if (window_.size() < 2) return;
  const Keyframe& newest = window_.back();
  const Pose T_W_Cb = cameraPose(newest.state);
  const double focal = 0.5 * (k_.fx + k_.fy);
  for (const auto& [id, uv_b] : newest.observations) {
    if (landmarks_.contains(id)) continue;
    // The oldest keyframe that saw it: the widest baseline in the window.
    const Keyframe* first = nullptr;
    for (const Keyframe& kf : window_) {
      if (&kf != &newest && kf.observations.contains(id)) {
        first = &kf;
        break;
      }
    }
    if (!first) continue;
    const Eigen::Vector2d& uv_a = first->observations.at(id);
    const Pose T_W_Ca = cameraPose(first->state);
    const Pose T_b_a = T_W_Cb.inverse() * T_W_Ca;
    const Eigen::Vector2d xa((uv_a.x() - k_.cx) / k_.fx, (uv_a.y() - k_.cy) / k_.fy);
    const Eigen::Vector2d xb((uv_b.x() - k_.cx) / k_.fx, (uv_b.y() - k_.cy) / k_.fy);
    const auto tri = triangulate(xa, xb, T_b_a, 3, focal);
    if (!tri || tri->angle_rad < params_.min_triangulation_angle_deg * kDeg) continue;
    if (tri->point_ref.z() < params_.min_depth_m || tri->point_ref.z() > params_.max_depth_m) continue;
    if (tri->reprojection_px > params_.max_reprojection_px) continue;
    const Vec3 X = T_W_Ca * tri->point_ref;
    Landmark l;
    std::copy_n(X.data(), 3, l.X);
    l.first_seen_from = first->state.position();
    landmarks_[id] = l;
    fresh_.push_back(id);
  }
}

void VisualInertialOdometry::solveWindow(KeyframeOutcome& outcome) {
  if (window_.size() < 2) return;
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  for (Keyframe& kf : window_) problem.AddParameterBlock(kf.state.x, 4);
  problem.SetParameterBlockConstant(window_.front().state.x);  // the gauge: see the header
  ceres::LossFunction* huber = new ceres::HuberLoss(params_.robust_loss_px / params_.reprojection_sigma_px);
  bool huber_used = false;
  std::unordered_map<std::uint64_t, int> seen;
  for (const Keyframe& kf : window_)
    for (const auto& [id, uv] : kf.observations) seen[id] += landmarks_.contains(id) ? 1 : 0;
  for (Keyframe& kf : window_) {
    const Pose T_C_W = cameraPose(kf.state).inverse();
    for (const auto& [id, uv] : kf.observations) {
      const auto found = landmarks_.find(id);
      if (found == landmarks_.end()) continue;
      Landmark& l = found->second;
      // One view says nothing about a new landmark; a mature one is a fixed point.
      if (seen[id] < 2 && !l.mature) continue;
      if ((T_C_W * Vec3(l.X[0], l.X[1], l.X[2])).z() < params_.min_depth_m) continue;
      auto* cost = new ceres::AutoDiffCostFunction<ReprojectionError, 2, 4, 3>(
          new ReprojectionError(uv, R_C_Y_, k_, params_.reprojection_sigma_px));
      problem.AddResidualBlock(cost, huber, kf.state.x, l.X);
      if (seen[id] < 2 || l.anchored) problem.SetParameterBlockConstant(l.X);
      huber_used = true;
    }
  }
  if (!huber_used) delete huber;
  for (std::size_t i = 0; i < window_.size(); ++i) {
    Keyframe& kf = window_[i];
    if (i > 0) {
      const Keyframe& prev = window_[i - 1];
      const double dt = toSeconds(kf.stamp - prev.stamp);
      const double sigma = readingsSigma(dt);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DisplacementError, 3, 4, 4>(
                                   new DisplacementError(displacement(prev.stamp, kf.stamp), sigma)),
                               nullptr, window_[i - 1].state.x, kf.state.x);
    }
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AttitudeHeightPrior, 2, 4>(new AttitudeHeightPrior(
                                 yawAt(kf.stamp), heightPriorAt(kf.stamp), yawSigmaAt(kf.stamp), params_.height_sigma_m)),
                             nullptr, kf.state.x);
  }
  ceres::Solver::Summary summary;
  const std::deque<Keyframe> before = window_;
  const auto landmarks_before = landmarks_;
  ceres::Solve(solverOptions(params_.max_iterations), &problem, &summary);
  if (!summary.IsSolutionUsable()) {  // keep the prediction rather than a failed step
    window_ = before;
    landmarks_ = landmarks_before;
    return;
  }
  // The gate measures the newest keyframe against what the readings say from the one before
  // (as it was before the solve), not against its initial guess: that guess is the frames'
  // estimate, which may itself be what needs the correction.
  const Keyframe& newest = window_.back();
  const Keyframe& previous = before[before.size() - 2];
  const Vec3 expected = carriedByReadings(previous, newest.stamp);
  const double sigma = predictionSigma(newest.stamp, previous.stamp);
  if ((newest.state.position() - expected).norm() > params_.consistency_gate_sigma * sigma) {
    window_ = before;
    landmarks_ = landmarks_before;
    for (const std::uint64_t id : fresh_) landmarks_.erase(id);
    ++stats_.rejected_solves;
    outcome.rejected = true;
    return;
  }
  for (std::size_t i = 0; i < window_.size(); ++i) {
    outcome.window_shift_m = std::max(outcome.window_shift_m, (window_[i].state.position() - before[i].state.position()).norm());
  }
  for (auto& [id, l] : landmarks_) l.mature = l.mature || seen[id] >= params_.mature_observations;
}

void VisualInertialOdometry::pruneOutliers(const std::unordered_set<std::uint64_t>& alive) {
  std::unordered_map<std::uint64_t, int> remaining;
  for (Keyframe& kf : window_) {
    const Pose T_C_W = cameraPose(kf.state).inverse();
    for (auto it = kf.observations.begin(); it != kf.observations.end();) {
      const auto l = landmarks_.find(it->first);
      if (l == landmarks_.end()) {
        ++it;
        continue;
      }
      const Vec3 Xc = T_C_W * Vec3(l->second.X[0], l->second.X[1], l->second.X[2]);
      const bool bad = Xc.z() < params_.min_depth_m ||
                       (Eigen::Vector2d(k_.fx * Xc.x() / Xc.z() + k_.cx, k_.fy * Xc.y() / Xc.z() + k_.cy) - it->second).norm() >
                           params_.max_reprojection_px;
      if (bad) {
        it = kf.observations.erase(it);
      } else {
        ++remaining[it->first];
        ++it;
      }
    }
  }
  for (auto it = landmarks_.begin(); it != landmarks_.end();) {
    const int left = remaining[it->first];
    const bool keep = left >= 2 || (it->second.mature && (left >= 1 || alive.contains(it->first)));
    it = keep ? std::next(it) : landmarks_.erase(it);
  }
}

std::unordered_set<std::uint64_t> VisualInertialOdometry::idsOf(const std::vector<FeatureTrack>& tracks) {
  std::unordered_set<std::uint64_t> ids;
  for (const FeatureTrack& t : tracks) ids.insert(t.id);
  return ids;
}

// ---- relocalisation --------------------------------------------------------------------

std::vector<FeatureTrack> VisualInertialOdometry::relabel(const std::vector<FeatureTrack>& raw) {
  std::vector<FeatureTrack> tracks = raw;
  std::unordered_map<std::uint64_t, std::uint64_t> alive;  // aliases of dead tracks go
  for (FeatureTrack& t : tracks) {
    const auto it = alias_.find(t.id);
    if (it == alias_.end()) continue;
    alive.emplace(it->first, it->second);
    t.id = it->second;
  }
  alias_ = std::move(alive);
  return tracks;
}

double VisualInertialOdometry::predictionSigma(TimePoint stamp, TimePoint keyframe) const {
  TimePoint since = keyframe;
  if (anchor_stamp_) {
    since = std::min(since, *anchor_stamp_);
  } else if (!window_.empty()) {
    since = std::min(since, window_.front().stamp);
  }
  return readingsSigma(toSeconds(stamp - since));
}

Vec3 VisualInertialOdometry::carriedByReadings(const Keyframe& kf, TimePoint stamp) const {
  return kf.state.position() + displacement(kf.stamp, stamp);
}

double VisualInertialOdometry::readingsSigma(double dt_s) const {
  const double dt = std::max(0.0, dt_s);
  const double random_walk = params_.velocity_random_walk_m_per_sqrt_s * std::sqrt(dt);
  const double bias = params_.velocity_bias_mps * dt;
  return std::hypot(random_walk, bias) + params_.displacement_sigma_floor_m;
}

std::vector<VisualInertialOdometry::Match> VisualInertialOdometry::matchLandmarks(
    const std::vector<FeatureTrack>& tracks, const std::vector<std::optional<Descriptor>>& descriptors, double radius_px,
    bool window_too, TimePoint dormant_before) const {
  const RelocalisationParams& p = params_.relocalisation;
  const Keyframe& newest = window_.back();
  const Pose T_C_W = cameraPose(newest.state).inverse();
  const Vec3 centre = newest.state.position();
  const geometry::PinholeCamera cam(k_);
  const std::unordered_set<std::uint64_t> tracked = idsOf(tracks);
  // Young tracks with no landmark are what a landmark seen before may have become.
  std::vector<std::size_t> young;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (descriptors[i] && !landmarks_.contains(tracks[i].id)) young.push_back(i);
  }
  std::vector<Match> matches;
  if (young.empty()) return matches;
  const double cos_view = std::cos(p.max_view_angle_deg * kDeg);
  auto consider = [&](std::uint64_t id, const Landmark& l) {
    if (!l.descriptor || tracked.contains(id)) return;
    const Vec3 X(l.X[0], l.X[1], l.X[2]);
    const Vec3 Xc = T_C_W * X;
    if (Xc.z() < params_.min_depth_m || Xc.z() > params_.max_depth_m) return;
    const Eigen::Vector2d uv = *cam.project(Xc);  // in front: the depth range is checked above
    if (uv.x() < 0 || uv.y() < 0 || uv.x() >= k_.width || uv.y() >= k_.height) return;
    // The descriptor holds for a similar view only: direction and distance close to then.
    const Vec3 now = X - centre, then = X - l.seen_from;
    const double ratio = now.norm() / std::max(then.norm(), 1e-6);
    if (now.dot(then) < cos_view * now.norm() * then.norm() || ratio > p.max_distance_ratio || ratio < 1.0 / p.max_distance_ratio) return;
    int best = 257, second = 257;
    std::size_t best_track = 0;
    for (const std::size_t i : young) {
      if ((tracks[i].pixel - uv).norm() > radius_px) continue;
      const int d = hammingDistance(*l.descriptor, *descriptors[i]);
      if (d < best) {
        second = best;
        best = d;
        best_track = i;
      } else if (d < second) {
        second = d;
      }
    }
    if (best > p.max_hamming || (second <= 256 && best >= p.ratio * second)) return;
    matches.push_back({id, best_track, best});
  };
  if (window_too) {
    for (const auto& [id, l] : landmarks_) consider(id, l);
  }
  for (const auto& [id, l] : dormant_) {
    if (l.dormant_since < dormant_before) consider(id, l);
  }
  // One landmark per track and one track per landmark, the closest descriptors first.
  std::sort(matches.begin(), matches.end(), [](const Match& a, const Match& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.landmark < b.landmark;
  });
  std::unordered_set<std::size_t> used_tracks;
  std::vector<Match> accepted;
  for (const Match& m : matches) {
    if (used_tracks.insert(m.track).second) accepted.push_back(m);
  }
  return accepted;
}

const VisualInertialOdometry::Landmark& VisualInertialOdometry::landmarkOf(std::uint64_t id) const {
  const auto it = landmarks_.find(id);
  return it != landmarks_.end() ? it->second : dormant_.at(id);
}

std::pair<std::vector<VisualInertialOdometry::Match>, Vec3> VisualInertialOdometry::agreeOnCentre(
    const std::vector<Match>& matches, const std::vector<FeatureTrack>& tracks) const {
  std::vector<Vec3> X;
  std::vector<Eigen::Vector2d> uv;
  for (const Match& m : matches) {
    const Landmark& l = landmarkOf(m.landmark);
    X.emplace_back(l.X[0], l.X[1], l.X[2]);
    uv.push_back(tracks[m.track].pixel);
  }
  const Consensus consensus = consensusByCentre(X, uv, cameraPose(window_.back().state).linear(), geometry::PinholeCamera(k_),
                                                params_.max_reprojection_px, kConsensusSeeds);
  std::vector<Match> agreed;
  for (const std::size_t i : consensus.inliers) agreed.push_back(matches[i]);
  return {std::move(agreed), consensus.centre};
}

int VisualInertialOdometry::relocate(std::vector<FeatureTrack>& tracks, const std::vector<std::optional<Descriptor>>& descriptors) {
  const RelocalisationParams& p = params_.relocalisation;
  if (!p.enabled || window_.empty()) return 0;
  const std::vector<Match> accepted =
      matchLandmarks(tracks, descriptors, p.search_radius_px, /*window_too=*/true, TimePoint::max());
  if (static_cast<int>(accepted.size()) < p.min_matches) return 0;
  // Descriptors alone are not enough: the matches must agree on one camera centre, near the
  // prediction (a wrong set agrees with the readings no better than chance).
  const Keyframe& newest = window_.back();
  const auto [agreed, centre] = agreeOnCentre(accepted, tracks);
  const TimePoint reference = window_.size() >= 2 ? window_[window_.size() - 2].stamp : newest.stamp;
  const double gate = params_.consistency_gate_sigma * predictionSigma(newest.stamp, reference);
  if (static_cast<int>(agreed.size()) < p.min_matches || (centre - newest.state.position()).norm() > gate) return 0;
  adopt(agreed, tracks);
  return static_cast<int>(agreed.size());
}

double VisualInertialOdometry::closeLoop(std::vector<FeatureTrack>& tracks, const std::vector<std::optional<Descriptor>>& descriptors) {
  const LoopClosureParams& p = params_.loop_closure;
  if (!p.enabled || !params_.relocalisation.enabled || window_.empty() || dormant_.empty()) return 0.0;
  const Keyframe& newest = window_.back();
  if (!loops_.empty() && toSeconds(newest.stamp - loops_.back().to) < p.min_interval_s) return 0.0;
  const std::vector<Match> matches =
      matchLandmarks(tracks, descriptors, p.search_radius_px, /*window_too=*/false, newest.stamp - fromSeconds(p.min_age_s));
  if (static_cast<int>(matches.size()) < p.min_inliers) return 0.0;
  const auto [agreed, centre] = agreeOnCentre(matches, tracks);
  if (static_cast<int>(agreed.size()) < p.min_inliers ||
      static_cast<double>(agreed.size()) < p.min_inlier_share * static_cast<double>(matches.size())) {
    return 0.0;
  }
  const Vec3 shift = centre - newest.state.position();
  if (shift.norm() > p.max_shift_m) {
    ++stats_.loops_refused;
    return 0.0;
  }
  if (shift.norm() >= p.min_shift_m) {
    // The landmarks carry the frame of when they left the window: the drift grew from there.
    std::vector<TimePoint> since;
    for (const Match& m : agreed) since.push_back(landmarkOf(m.landmark).dormant_since);
    std::nth_element(since.begin(), since.begin() + since.size() / 2, since.end());
    LoopClosure loop;
    loop.to = window_.front().stamp;  // the whole window moves with the newest keyframe
    loop.from = std::min(since[since.size() / 2], loop.to);
    loop.shift_W = shift;
    loop.inliers = static_cast<int>(agreed.size());
    applyLoop(loop);
  }
  adopt(agreed, tracks);
  return shift.norm() >= p.min_shift_m ? shift.norm() : 0.0;
}

void VisualInertialOdometry::applyLoop(const LoopClosure& loop) {
  auto move = [](double* x, const Vec3& d) {
    for (int a = 0; a < 3; ++a) x[a] += d[a];
  };
  for (Keyframe& kf : window_) move(kf.state.x, loop.shift_W);
  for (auto& [id, l] : landmarks_) move(l.X, loop.shift_W);
  for (auto& [id, l] : dormant_) move(l.X, loop.correctionAt(l.dormant_since));
  for (FrameRecord& f : frames_) move(f.state.x, loop.correctionAt(f.stamp));
  if (last_frame_) move(last_frame_->state.x, loop.correctionAt(last_frame_->stamp));
  structure_.reset();  // in the old frame
  loops_.push_back(loop);
  ++stats_.loop_closures;
  stats_.max_loop_shift_m = std::max(stats_.max_loop_shift_m, loop.shift_W.norm());
}

void VisualInertialOdometry::adopt(const std::vector<Match>& matches, std::vector<FeatureTrack>& tracks) {
  const std::vector<FeatureTrack>& raw = tracker_.tracks();  // same order as `tracks`
  for (const Match& m : matches) {
    const std::uint64_t young_id = tracks[m.track].id;
    // The young track's views in the window become views of the landmark.
    for (Keyframe& kf : window_) {
      const auto obs = kf.observations.find(young_id);
      if (obs == kf.observations.end()) continue;
      if (!kf.observations.contains(m.landmark)) kf.observations.emplace(m.landmark, obs->second);
      kf.observations.erase(obs);
    }
    alias_[raw[m.track].id] = m.landmark;
    tracks[m.track].id = m.landmark;
    if (const auto d = dormant_.find(m.landmark); d != dormant_.end()) {
      Landmark l = d->second;
      l.mature = true;
      l.anchored = params_.relocalisation.anchor_recovered;
      landmarks_[m.landmark] = l;
      dormant_.erase(d);
      ++stats_.recovered;
    }
    ++stats_.relocated;
  }
}

void VisualInertialOdometry::rememberAppearance(const std::vector<FeatureTrack>& tracks,
                                                const std::vector<std::optional<Descriptor>>& descriptors) {
  if (window_.empty()) return;
  const Vec3 centre = window_.back().state.position();
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (!descriptors[i]) continue;
    const auto it = landmarks_.find(tracks[i].id);
    if (it == landmarks_.end()) continue;
    it->second.descriptor = descriptors[i];
    it->second.seen_from = centre;
  }
}

void VisualInertialOdometry::makeDormant(std::uint64_t id, const Landmark& l) {
  const RelocalisationParams& p = params_.relocalisation;
  if (!p.enabled || !l.mature || !l.descriptor || p.max_dormant == 0) return;
  const Vec3 X(l.X[0], l.X[1], l.X[2]);
  const Vec3 a = X - l.first_seen_from, b = X - l.seen_from;
  const double parallax = std::atan2(a.cross(b).norm(), a.dot(b));
  if (parallax < p.min_dormant_parallax_deg * kDeg) return;
  Landmark& kept = dormant_[id] = l;
  kept.dormant_since = window_.empty() ? TimePoint{} : window_.back().stamp;
  dormant_order_.push_back(id);
  while (static_cast<int>(dormant_.size()) > p.max_dormant && !dormant_order_.empty()) {
    dormant_.erase(dormant_order_.front());
    dormant_order_.pop_front();
  }
  // Ids recovered or evicted leave stale entries behind: keep the queue bounded too.
  while (dormant_order_.size() > 2 * static_cast<std::size_t>(p.max_dormant) + 16) dormant_order_.pop_front();
}

void VisualInertialOdometry::slideWindow(const std::unordered_set<std::uint64_t>& alive) {
  while (static_cast<int>(window_.size()) > params_.window_keyframes) window_.pop_front();
  // A landmark no keyframe in the window sees is kept only while its track lives and it is
  // mature: a fixed point for the frames and keyframes that still see it.
  std::unordered_map<std::uint64_t, int> seen;
  for (const Keyframe& kf : window_)
    for (const auto& [id, uv] : kf.observations) ++seen[id];
  for (auto it = landmarks_.begin(); it != landmarks_.end();) {
    const bool keep = seen.contains(it->first) || (it->second.mature && alive.contains(it->first));
    if (!keep) makeDormant(it->first, it->second);
    it = keep ? std::next(it) : landmarks_.erase(it);
  }
}

void VisualInertialOdometry::updateQuality(TimePoint stamp, int visible) {
  if (visible >= params_.degraded_min_landmarks) last_visual_ = stamp;
  if (visible >= params_.good_min_landmarks) {
    quality_ = OdometryQuality::kGood;
  } else if (last_visual_ && toSeconds(stamp - *last_visual_) <= params_.lost_after_s) {
    quality_ = OdometryQuality::kDegraded;
  } else {
    quality_ = last_visual_ ? OdometryQuality::kLost : OdometryQuality::kDegraded;
  }
}

// ---- output ----------------------------------------------------------------------------

std::optional<OdometryEstimate> VisualInertialOdometry::latest() const {
  if (readings_.empty()) return std::nullopt;
  const Telemetry& r = readings_.back();
  OdometryEstimate e;
  e.velocity_W = r.velocity_W_mps;
  e.quality = quality_;
  if (!last_frame_) {
    e.stamp = r.stamp;
    e.position_W = start_.position_W + displacement(readings_.front().stamp, r.stamp);
    e.yaw_rad = r.yaw_rad;
    return e;
  }
  const TimePoint t = std::max(r.stamp, last_frame_->stamp);
  e.stamp = t;
  e.position_W = last_frame_->state.position() + displacement(last_frame_->stamp, t);
  e.yaw_rad = wrapAngle(yawAt(t) + angleDiff(last_frame_->state.x[3], yawAt(last_frame_->stamp)));
  return e;
}

std::optional<OdometryEstimate> VisualInertialOdometry::predicted(TimePoint now) const {
  auto e = latest();
  if (!e || now <= e->stamp) return e;
  const double dt = toSeconds(now - e->stamp);
  e->position_W += dt * e->velocity_W;
  e->yaw_rad = wrapAngle(e->yaw_rad + dt * yawRate());
  e->stamp = now;
  return e;
}

std::optional<Pose> VisualInertialOdometry::cameraPoseOfFrame(std::uint64_t sequence) const {
  const auto it = std::lower_bound(frames_.begin(), frames_.end(), sequence,
                                   [](const FrameRecord& f, std::uint64_t q) { return f.sequence < q; });
  if (it == frames_.end() || it->sequence != sequence) return std::nullopt;
  return cameraPose(it->state);
}

}  // namespace parallax::perception
