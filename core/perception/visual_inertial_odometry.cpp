#include "core/perception/visual_inertial_odometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>
#include <ceres/ceres.h>

#include "core/common/stopwatch.h"
#include "core/perception/pair_depth_estimator.h"

namespace parallax::perception {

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

GimbalCamera gimbalCamera(double pitch_down_rad) {
  return {(Eigen::AngleAxisd(pitch_down_rad, Vec3::UnitY()).matrix() * rotationBodyFromOptical()).transpose()};
}

std::unordered_set<std::uint64_t> idsOf(const std::vector<FeatureTrack>& tracks) {
  std::unordered_set<std::uint64_t> ids;
  for (const FeatureTrack& t : tracks) ids.insert(t.id);
  return ids;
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
    : k_(intrinsics), camera_(gimbalCamera(gimbal_pitch_down_rad)), start_(start), params_(params), tracker_(params.tracker),
      readings_({params.velocity_random_walk_m_per_sqrt_s, params.velocity_bias_mps, params.displacement_sigma_floor_m,
                 params.yaw_sigma_deg * kDeg}),
      places_(params.relocalisation, params.loop_closure, {params.min_depth_m, params.max_depth_m, params.max_reprojection_px},
              intrinsics, camera_) {
  validateParams(params_);
}

// ---- readings --------------------------------------------------------------------------

void VisualInertialOdometry::addTelemetry(const Telemetry& telemetry) {
  // Keep what the window and the latest frame may still integrate over; out of order: ignored.
  TimePoint keep_from = telemetry.stamp;
  if (!window_.empty()) keep_from = std::min(keep_from, window_.front().stamp);
  if (last_frame_) keep_from = std::min(keep_from, last_frame_->stamp);
  readings_.add(telemetry, keep_from);
}

VisualInertialOdometry::State VisualInertialOdometry::predict(TimePoint stamp) const {
  State s;
  Vec3 p = start_.position_W;
  if (last_frame_) p = last_frame_->state.position() + readings_.displacement(last_frame_->stamp, stamp);
  s.x[0] = p.x();
  s.x[1] = p.y();
  s.x[2] = p.z();
  // The reading's yaw, with the correction the last solve found (the readings are absolute).
  const double correction = last_frame_ ? angleDiff(last_frame_->state.x[3], readings_.yawAt(last_frame_->stamp)) : 0.0;
  s.x[3] = wrapAngle(readings_.yawAt(stamp) + correction);
  return s;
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
    std::vector<FeatureTrack> tracks = places_.relabel(tracker_.track(*frame.rgb));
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
  stats_.dormant = places_.dormantCount();
  stats_.relocated = places_.counts().relocated;
  stats_.recovered = places_.counts().recovered;
  stats_.loops_refused = places_.counts().loops_refused;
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
  const Pose T_C_W = camera_.pose(x).inverse();
  int used = 0;
  for (const FeatureTrack& t : tracks) {
    const auto it = landmarks_.find(t.id);
    if (it == landmarks_.end()) continue;
    const Vec3 X(it->second.X[0], it->second.X[1], it->second.X[2]);
    if ((T_C_W * X).z() < params_.min_depth_m) continue;
    fixed.push_back(it->second);
    auto* cost = new ceres::AutoDiffCostFunction<ReprojectionError, 2, 4, 3>(
        new ReprojectionError(t.pixel, camera_.R_C_Y, k_, params_.reprojection_sigma_px));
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
  const Vec3 expected = anchor_keyframe.state.position() + readings_.displacement(anchor_keyframe.stamp, stamp);
  const double sigma = readings_.displacementSigma(toSeconds(stamp - anchor));
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PositionPrior, 3, 4>(new PositionPrior(expected, sigma)), nullptr, x.x);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AttitudeHeightPrior, 2, 4>(new AttitudeHeightPrior(
                               readings_.yawAt(stamp), start_.position_W.z() + readings_.heightAt(stamp), readings_.yawSigmaAt(stamp), params_.height_sigma_m)),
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
  const Mat3 R_cur_last = (camera_.pose(s).linear().transpose() * camera_.pose(last.state).linear());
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
  const VioKeyframe& newest = window_.back();
  const TimePoint reference = window_.size() >= 2 ? window_[window_.size() - 2].stamp : newest.stamp;
  const double gate_m = params_.consistency_gate_sigma * predictionSigma(newest.stamp, reference);
  outcome.relocated = places_.relocate(window_, landmarks_, tracks, tracker_.tracks(), descriptors, gate_m);
  if (outcome.relocated == 0) {
    const std::optional<TimePoint> last_loop = loops_.empty() ? std::nullopt : std::optional(loops_.back().to);
    outcome.loop_shift_m = places_.closeLoop(window_, landmarks_, tracks, tracker_.tracks(), descriptors, last_loop,
                                             [this](const LoopClosure& loop) { applyLoop(loop); });
  }
  triangulateNew();
  solveWindow(outcome);
  const std::unordered_set<std::uint64_t> alive = idsOf(tracks);
  pruneOutliers(alive);
  slideWindow(alive);
  places_.rememberAppearance(window_, landmarks_, tracks, descriptors);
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
  const Pose T_W_Cb = camera_.pose(newest.state);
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
    const Pose T_W_Ca = camera_.pose(first->state);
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
    const Pose T_C_W = camera_.pose(kf.state).inverse();
    for (const auto& [id, uv] : kf.observations) {
      const auto found = landmarks_.find(id);
      if (found == landmarks_.end()) continue;
      Landmark& l = found->second;
      // One view says nothing about a new landmark; a mature one is a fixed point.
      if (seen[id] < 2 && !l.mature) continue;
      if ((T_C_W * Vec3(l.X[0], l.X[1], l.X[2])).z() < params_.min_depth_m) continue;
      auto* cost = new ceres::AutoDiffCostFunction<ReprojectionError, 2, 4, 3>(
          new ReprojectionError(uv, camera_.R_C_Y, k_, params_.reprojection_sigma_px));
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
      const double sigma = readings_.displacementSigma(dt);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DisplacementError, 3, 4, 4>(
                                   new DisplacementError(readings_.displacement(prev.stamp, kf.stamp), sigma)),
                               nullptr, window_[i - 1].state.x, kf.state.x);
    }
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AttitudeHeightPrior, 2, 4>(new AttitudeHeightPrior(
                                 readings_.yawAt(kf.stamp), start_.position_W.z() + readings_.heightAt(kf.stamp), readings_.yawSigmaAt(kf.stamp), params_.height_sigma_m)),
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
  const Vec3 expected = previous.state.position() + readings_.displacement(previous.stamp, newest.stamp);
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
    const Pose T_C_W = camera_.pose(kf.state).inverse();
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

double VisualInertialOdometry::predictionSigma(TimePoint stamp, TimePoint keyframe) const {
  TimePoint since = keyframe;
  if (anchor_stamp_) {
    since = std::min(since, *anchor_stamp_);
  } else if (!window_.empty()) {
    since = std::min(since, window_.front().stamp);
  }
  return readings_.displacementSigma(toSeconds(stamp - since));
}

void VisualInertialOdometry::applyLoop(const LoopClosure& loop) {
  auto move = [](double* x, const Vec3& d) {
    for (int a = 0; a < 3; ++a) x[a] += d[a];
  };
  for (Keyframe& kf : window_) move(kf.state.x, loop.shift_W);
  for (auto& [id, l] : landmarks_) move(l.X, loop.shift_W);
  places_.shiftDormant(loop);
  for (FrameRecord& f : frames_) move(f.state.x, loop.correctionAt(f.stamp));
  if (last_frame_) move(last_frame_->state.x, loop.correctionAt(last_frame_->stamp));
  structure_.reset();  // in the old frame
  loops_.push_back(loop);
  ++stats_.loop_closures;
  stats_.max_loop_shift_m = std::max(stats_.max_loop_shift_m, loop.shift_W.norm());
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
    if (!keep) places_.keepDormant(it->first, it->second, window_);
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
  const Telemetry& r = readings_.newest();
  OdometryEstimate e;
  e.velocity_W = r.velocity_W_mps;
  e.quality = quality_;
  if (!last_frame_) {
    e.stamp = r.stamp;
    e.position_W = start_.position_W + readings_.displacement(readings_.oldest().stamp, r.stamp);
    e.yaw_rad = r.yaw_rad;
    return e;
  }
  const TimePoint t = std::max(r.stamp, last_frame_->stamp);
  e.stamp = t;
  e.position_W = last_frame_->state.position() + readings_.displacement(last_frame_->stamp, t);
  e.yaw_rad = wrapAngle(readings_.yawAt(t) + angleDiff(last_frame_->state.x[3], readings_.yawAt(last_frame_->stamp)));
  return e;
}

std::optional<OdometryEstimate> VisualInertialOdometry::predicted(TimePoint now) const {
  auto e = latest();
  if (!e || now <= e->stamp) return e;
  const double dt = toSeconds(now - e->stamp);
  e->position_W += dt * e->velocity_W;
  e->yaw_rad = wrapAngle(e->yaw_rad + dt * readings_.yawRate());
  e->stamp = now;
  return e;
}

std::optional<Pose> VisualInertialOdometry::cameraPoseOfFrame(std::uint64_t sequence) const {
  const auto it = std::lower_bound(frames_.begin(), frames_.end(), sequence,
                                   [](const FrameRecord& f, std::uint64_t q) { return f.sequence < q; });
  if (it == frames_.end() || it->sequence != sequence) return std::nullopt;
  return camera_.pose(it->state);
}

}  // namespace parallax::perception
