#include "core/perception/map_anchored_odometry.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace parallax::perception {

map::DepthAlignmentParams MapAnchorParams::defaultFit() {
  map::DepthAlignmentParams fit;
  fit.enabled = true;
  fit.estimate_scale = false;   // the VIO's scale comes from the velocity readings
  fit.estimate_height = false;  // the barometer's
  fit.estimate_yaw = false;     // the compass's
  fit.max_depth_m = 6.0;
  fit.match_distance_m = 0.4;   // beyond the drift the filter expects to take out
  fit.huber_m = 0.1;
  fit.point_sigma_m = 0.1;      // a landmark's triangulation error at 2–6 m and the voxels
  fit.effective_points = 10.0;  // landmarks cluster on a few textured patches
  fit.prior_position_sigma_m = 0.5;  // the filter's prediction is the prior; the fit reports the data
  fit.min_matches = 12;
  fit.max_correction_m = 0.5;
  return fit;
}

void MapAnchorParams::visit(ParamVisitor& v) {
  v.value("enabled", enabled);
  v.value("drift_sigma_m_per_sqrt_s", drift_sigma_m_per_sqrt_s, ParamRange::positive());
  v.value("min_interval_s", min_interval_s, ParamRange::nonNegative());
  v.value("max_range_m", max_range_m, ParamRange::positive());
  v.value("gate_sigma", gate_sigma, ParamRange::positive());
  v.value("max_step_m", max_step_m, ParamRange::positive());
  v.value("keep_trace", keep_trace);
  visitGroup(v, "fit", fit);
}

void MapAnchorParams::validate() const {
  validateGroup("fit", fit);
}

MapAnchoredOdometry::MapAnchoredOdometry(std::unique_ptr<perception::Odometry> inner, const map::OccupancyMap& map,
                                         const map::Esdf& esdf, const MapAnchorParams& params)
    : inner_(std::move(inner)), map_(map), esdf_(esdf), params_(params) {
  validateParams(params_);
}

void MapAnchoredOdometry::addFrame(const CameraFrame& frame) {
  inner_->addFrame(frame);
  if (!params_.enabled) return;
  if (!last_predict_) last_predict_ = frame.stamp;  // the start is known: the drift grows from here
  const auto structure = inner_->trackedStructure();
  if (!structure || structure->keyframe_sequence == last_keyframe_) return;
  last_keyframe_ = structure->keyframe_sequence;
  if (last_registration_ && toSeconds(structure->stamp - *last_registration_) < params_.min_interval_s) return;
  last_registration_ = structure->stamp;
  registerToMap(*structure);
}

void MapAnchoredOdometry::registerToMap(const perception::TrackedStructure& structure) {
  // Predict: the drift since the last registration (or the start) may have moved the offset.
  const double dt = std::max(0.0, toSeconds(structure.stamp - *last_predict_));
  covariance_ += params_.drift_sigma_m_per_sqrt_s * params_.drift_sigma_m_per_sqrt_s * dt * Eigen::Matrix2d::Identity();
  last_predict_ = structure.stamp;

  const Vec3 shift = offset();
  const Vec3 centre = structure.camera_centre_W + shift;
  std::vector<Vec3> points;
  points.reserve(structure.points_W.size());
  for (const Vec3& p : structure.points_W) {
    const Vec3 q = p + shift;
    if ((q - centre).norm() <= params_.max_range_m) points.push_back(q);
  }
  ++stats_.registrations;
  const map::DepthAlignment fit = map::alignPointsToMap(points, centre, map_, esdf_, params_.fit);
  stats_.points += static_cast<long>(points.size());
  stats_.matched += fit.matches;
  MapAnchorRecord record;
  record.stamp_s = toSeconds(structure.stamp.time_since_epoch());
  record.points = static_cast<int>(points.size());
  record.matches = fit.matches;
  record.fit = fit.translation_m.head<2>();
  record.sigma_m = std::sqrt(covariance_.trace());
  record.applied = fit.applied && update(fit);
  if (!fit.applied) ++(fit.matches < params_.fit.min_matches ? stats_.too_few : stats_.gated);
  record.offset = offset_;
  if (params_.keep_trace) trace_.push_back(record);
}

bool MapAnchoredOdometry::update(const map::DepthAlignment& fit) {
  // The fit's translation is the innovation, its points' information the measurement's.
  const Eigen::Vector2d innovation = fit.translation_m.head<2>();
  const Eigen::Matrix2d information = fit.translation_information.topLeftCorner<2, 2>();
  // A direction the points do not see (one wall) gets no information: R is regularised to
  // a large σ there rather than inverted.
  constexpr double kUnobservedSigmaM = 10.0;
  const Eigen::Matrix2d R =
      (information + Eigen::Matrix2d::Identity() / (kUnobservedSigmaM * kUnobservedSigmaM)).inverse();
  const Eigen::Matrix2d S = covariance_ + R;
  const double mahalanobis_sq = innovation.dot(S.ldlt().solve(innovation));
  if (mahalanobis_sq > params_.gate_sigma * params_.gate_sigma) {
    ++stats_.gated;
    return false;
  }
  const Eigen::Matrix2d K = covariance_ * S.inverse();
  Eigen::Vector2d step = K * innovation;
  if (step.norm() > params_.max_step_m) step *= params_.max_step_m / step.norm();
  offset_ += step;
  covariance_ = (Eigen::Matrix2d::Identity() - K) * covariance_;
  ++stats_.applied;
  stats_.max_offset_m = std::max(stats_.max_offset_m, offset_.norm());
  return true;
}

std::optional<perception::OdometryEstimate> MapAnchoredOdometry::latest() const {
  auto e = inner_->latest();
  if (e) e->position_W += offset();
  return e;
}

std::optional<perception::OdometryEstimate> MapAnchoredOdometry::predicted(TimePoint now) const {
  auto e = inner_->predicted(now);
  if (e) e->position_W += offset();
  return e;
}

std::optional<Pose> MapAnchoredOdometry::cameraPoseOfFrame(std::uint64_t sequence) const {
  auto T = inner_->cameraPoseOfFrame(sequence);
  if (T) T->translation() += offset();
  return T;
}

std::optional<perception::TrackedStructure> MapAnchoredOdometry::trackedStructure() const {
  auto s = inner_->trackedStructure();
  if (!s) return s;
  s->camera_centre_W += offset();
  for (Vec3& p : s->points_W) p += offset();
  return s;
}

}  // namespace parallax::perception
