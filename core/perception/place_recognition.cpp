#include "core/perception/place_recognition.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_set>

#include <Eigen/Cholesky>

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

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::size_t kConsensusSeeds = 24;  // 276 centre hypotheses: a few tenths of a millisecond

std::unordered_set<std::uint64_t> idsOf(const std::vector<FeatureTrack>& tracks) {
  std::unordered_set<std::uint64_t> ids;
  for (const FeatureTrack& t : tracks) ids.insert(t.id);
  return ids;
}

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

}  // namespace

PlaceRecognition::PlaceRecognition(const RelocalisationParams& relocalisation, const LoopClosureParams& loop_closure,
                                   const MatchLimits& limits, const geometry::CameraIntrinsics& intrinsics, const GimbalCamera& camera)
    : relocalisation_(relocalisation), loop_closure_(loop_closure), limits_(limits), k_(intrinsics), camera_(camera) {}

std::vector<FeatureTrack> PlaceRecognition::relabel(const std::vector<FeatureTrack>& raw) {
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

std::vector<PlaceRecognition::Match> PlaceRecognition::matchLandmarks(
    const VioWindow& window, const VioLandmarks& landmarks, const std::vector<FeatureTrack>& tracks, const std::vector<std::optional<Descriptor>>& descriptors, double radius_px,
    bool windowtoo, TimePoint dormant_before) const {
  const RelocalisationParams& p = relocalisation_;
  const VioKeyframe& newest = window.back();
  const Pose T_C_W = camera_.pose(newest.state).inverse();
  const Vec3 centre = newest.state.position();
  const geometry::PinholeCamera cam(k_);
  const std::unordered_set<std::uint64_t> tracked = idsOf(tracks);
  // Young tracks with no landmark are what a landmark seen before may have become.
  std::vector<std::size_t> young;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (descriptors[i] && !landmarks.contains(tracks[i].id)) young.push_back(i);
  }
  std::vector<Match> matches;
  if (young.empty()) return matches;
  const double cos_view = std::cos(p.max_view_angle_deg * kDeg);
  auto consider = [&](std::uint64_t id, const VioLandmark& l) {
    if (!l.descriptor || tracked.contains(id)) return;
    const Vec3 X(l.X[0], l.X[1], l.X[2]);
    const Vec3 Xc = T_C_W * X;
    if (Xc.z() < limits_.min_depth_m || Xc.z() > limits_.max_depth_m) return;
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
  if (windowtoo) {
    for (const auto& [id, l] : landmarks) consider(id, l);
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

const VioLandmark& PlaceRecognition::landmarkOf(const VioLandmarks& landmarks, std::uint64_t id) const {
  const auto it = landmarks.find(id);
  return it != landmarks.end() ? it->second : dormant_.at(id);
}

std::pair<std::vector<PlaceRecognition::Match>, Vec3> PlaceRecognition::agreeOnCentre(
    const VioWindow& window, const VioLandmarks& landmarks, const std::vector<Match>& matches, const std::vector<FeatureTrack>& tracks) const {
  std::vector<Vec3> X;
  std::vector<Eigen::Vector2d> uv;
  for (const Match& m : matches) {
    const VioLandmark& l = landmarkOf(landmarks, m.landmark);
    X.emplace_back(l.X[0], l.X[1], l.X[2]);
    uv.push_back(tracks[m.track].pixel);
  }
  const Consensus consensus = consensusByCentre(X, uv, camera_.pose(window.back().state).linear(), geometry::PinholeCamera(k_),
                                                limits_.max_reprojection_px, kConsensusSeeds);
  std::vector<Match> agreed;
  for (const std::size_t i : consensus.inliers) agreed.push_back(matches[i]);
  return {std::move(agreed), consensus.centre};
}

int PlaceRecognition::relocate(VioWindow& window, VioLandmarks& landmarks, std::vector<FeatureTrack>& tracks,
                               const std::vector<FeatureTrack>& raw, const std::vector<std::optional<Descriptor>>& descriptors, double gate_m) {
  const RelocalisationParams& p = relocalisation_;
  if (!p.enabled || window.empty()) return 0;
  const std::vector<Match> accepted =
      matchLandmarks(window, landmarks, tracks, descriptors, p.search_radius_px, /*windowtoo=*/true, TimePoint::max());
  if (static_cast<int>(accepted.size()) < p.min_matches) return 0;
  // Descriptors alone are not enough: the matches must agree on one camera centre, near the
  // prediction (a wrong set agrees with the readings no better than chance).
  const VioKeyframe& newest = window.back();
  const auto [agreed, centre] = agreeOnCentre(window, landmarks, accepted, tracks);
  if (static_cast<int>(agreed.size()) < p.min_matches || (centre - newest.state.position()).norm() > gate_m) return 0;
  adopt(window, landmarks, agreed, tracks, raw);
  return static_cast<int>(agreed.size());
}

double PlaceRecognition::closeLoop(VioWindow& window, VioLandmarks& landmarks, std::vector<FeatureTrack>& tracks,
                                   const std::vector<FeatureTrack>& raw, const std::vector<std::optional<Descriptor>>& descriptors,
                                   std::optional<TimePoint> last_loop_to, const std::function<void(const LoopClosure&)>& apply) {
  const LoopClosureParams& p = loop_closure_;
  if (!p.enabled || !relocalisation_.enabled || window.empty() || dormant_.empty()) return 0.0;
  const VioKeyframe& newest = window.back();
  if (last_loop_to && toSeconds(newest.stamp - *last_loop_to) < p.min_interval_s) return 0.0;
  const std::vector<Match> matches =
      matchLandmarks(window, landmarks, tracks, descriptors, p.search_radius_px, /*windowtoo=*/false, newest.stamp - fromSeconds(p.min_age_s));
  if (static_cast<int>(matches.size()) < p.min_inliers) return 0.0;
  const auto [agreed, centre] = agreeOnCentre(window, landmarks, matches, tracks);
  if (static_cast<int>(agreed.size()) < p.min_inliers ||
      static_cast<double>(agreed.size()) < p.min_inlier_share * static_cast<double>(matches.size())) {
    return 0.0;
  }
  const Vec3 shift = centre - newest.state.position();
  if (shift.norm() > p.max_shift_m) {
    ++counts_.loops_refused;
    return 0.0;
  }
  if (shift.norm() >= p.min_shift_m) {
    // The landmarks carry the frame of when they left the window: the drift grew from there.
    std::vector<TimePoint> since;
    for (const Match& m : agreed) since.push_back(landmarkOf(landmarks, m.landmark).dormant_since);
    std::nth_element(since.begin(), since.begin() + since.size() / 2, since.end());
    LoopClosure loop;
    loop.to = window.front().stamp;  // the whole window moves with the newest keyframe
    loop.from = std::min(since[since.size() / 2], loop.to);
    loop.shift_W = shift;
    loop.inliers = static_cast<int>(agreed.size());
    apply(loop);
  }
  adopt(window, landmarks, agreed, tracks, raw);
  return shift.norm() >= p.min_shift_m ? shift.norm() : 0.0;
}

void PlaceRecognition::adopt(VioWindow& window, VioLandmarks& landmarks, const std::vector<Match>& matches, std::vector<FeatureTrack>& tracks,
                             const std::vector<FeatureTrack>& raw) {
  // `raw`: the tracker's tracks, in the same order as `tracks`.
  for (const Match& m : matches) {
    const std::uint64_t young_id = tracks[m.track].id;
    // The young track's views in the window become views of the landmark.
    for (VioKeyframe& kf : window) {
      const auto obs = kf.observations.find(young_id);
      if (obs == kf.observations.end()) continue;
      if (!kf.observations.contains(m.landmark)) kf.observations.emplace(m.landmark, obs->second);
      kf.observations.erase(obs);
    }
    alias_[raw[m.track].id] = m.landmark;
    tracks[m.track].id = m.landmark;
    if (const auto d = dormant_.find(m.landmark); d != dormant_.end()) {
      VioLandmark l = d->second;
      l.mature = true;
      l.anchored = relocalisation_.anchor_recovered;
      landmarks[m.landmark] = l;
      dormant_.erase(d);
      ++counts_.recovered;
    }
    ++counts_.relocated;
  }
}

void PlaceRecognition::rememberAppearance(const VioWindow& window, VioLandmarks& landmarks, const std::vector<FeatureTrack>& tracks,
                                          const std::vector<std::optional<Descriptor>>& descriptors) {
  if (window.empty()) return;
  const Vec3 centre = window.back().state.position();
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (!descriptors[i]) continue;
    const auto it = landmarks.find(tracks[i].id);
    if (it == landmarks.end()) continue;
    it->second.descriptor = descriptors[i];
    it->second.seen_from = centre;
  }
}

void PlaceRecognition::keepDormant(std::uint64_t id, const VioLandmark& l, const VioWindow& window) {
  const RelocalisationParams& p = relocalisation_;
  if (!p.enabled || !l.mature || !l.descriptor || p.max_dormant == 0) return;
  const Vec3 X(l.X[0], l.X[1], l.X[2]);
  const Vec3 a = X - l.first_seen_from, b = X - l.seen_from;
  const double parallax = std::atan2(a.cross(b).norm(), a.dot(b));
  if (parallax < p.min_dormant_parallax_deg * kDeg) return;
  VioLandmark& kept = dormant_[id] = l;
  kept.dormant_since = window.empty() ? TimePoint{} : window.back().stamp;
  dormant_order_.push_back(id);
  while (static_cast<int>(dormant_.size()) > p.max_dormant && !dormant_order_.empty()) {
    dormant_.erase(dormant_order_.front());
    dormant_order_.pop_front();
  }
  // Ids recovered or evicted leave stale entries behind: keep the queue bounded too.
  while (dormant_order_.size() > 2 * static_cast<std::size_t>(p.max_dormant) + 16) dormant_order_.pop_front();
}

void PlaceRecognition::shiftDormant(const LoopClosure& loop) {
  for (auto& [id, l] : dormant_) {
    const Vec3 d = loop.correctionAt(l.dormant_since);
    for (int a = 0; a < 3; ++a) l.X[a] += d[a];
  }
}

}  // namespace parallax::perception
