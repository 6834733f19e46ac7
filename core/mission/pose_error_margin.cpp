#include "core/mission/pose_error_margin.h"

#include <algorithm>

namespace parallax::mission {

void PoseMarginParams::visit(ParamVisitor& v) {
  v.value("enabled", enabled);
  v.value("fresh_m", fresh_m, ParamRange::between(0.0, 1.0));
  v.value("growth_per_m", growth_per_m, ParamRange::between(0.0, 1.0));
  v.value("growth_per_s", growth_per_s, ParamRange::between(0.0, 1.0));
  v.value("max_m", max_m);
  v.value("blind_growth_per_m", blind_growth_per_m, ParamRange::between(0.0, 10.0));
  v.value("max_blind_m", max_blind_m, ParamRange::positive());
}

void PoseMarginParams::validate() const {
  checkRange("max_m", max_m, fresh_m, 2.0);
}

PoseErrorMargin::PoseErrorMargin(const map::OccupancyMap& map, const PoseMarginParams& params)
    : params_(params), stamps_(map) {
  validateParams(params_);
}

void PoseErrorMargin::update(const perception::OdometryEstimate& estimate) {
  if (last_ && estimate.stamp > last_->stamp) {
    const double moved = (estimate.position_W - last_->position_W).norm();
    drift_m_ += params_.growth_per_m * moved + params_.growth_per_s * toSeconds(estimate.stamp - last_->stamp);
    // Degraded tracking still corrects the estimate from the images; lost is dead reckoning.
    if (estimate.quality == perception::OdometryQuality::kGood) blind_m_ = 0.0;
    else if (estimate.quality == perception::OdometryQuality::kLost) blind_m_ += moved;
  }
  last_ = estimate;
}

void PoseErrorMargin::stamp(const DepthImage& depth, const Pose& T_W_C, const geometry::CameraIntrinsics& intrinsics) {
  stamps_.stampDepth(depth, T_W_C, intrinsics, drift_m_);
}

double PoseErrorMargin::at(const Vec3& surface) const {
  if (assume_fresh_) return params_.fresh_m + blindTerm();
  const std::optional<double> seen = stamps_.latestNear(surface);
  const double drifted = seen ? std::min(params_.max_m, params_.fresh_m + std::max(0.0, drift_m_ - *seen)) : params_.max_m;
  return drifted + blindTerm();
}

double PoseErrorMargin::maximum() const { return params_.max_m + blindTerm(); }

}  // namespace parallax::mission
