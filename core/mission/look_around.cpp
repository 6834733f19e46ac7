#include "core/mission/look_around.h"

#include <algorithm>
#include <numbers>

namespace parallax::mission {

void LookAroundParams::visit(ParamVisitor& v) {
  v.value("at_take_off", at_take_off);
  v.value("when_stranded", when_stranded);
  v.value("headings", headings, ParamRange::between(1, 36));
  v.value("vertical_baseline_m", vertical_baseline_m, ParamRange::between(0.1, 2.0));
  v.value("min_height_m", min_height_m, ParamRange::nonNegative());
  v.value("place_radius_m", place_radius_m, ParamRange::nonNegative());
  v.value("turn_timeout_s", turn_timeout_s, ParamRange::positive());
}

void LookAroundParams::validate() const {}

LookAround::LookAround(const Vec3& centre, double first_yaw_rad, bool skip_first, double floor_z, const LookAroundParams& params)
    : centre_(centre), first_yaw_(first_yaw_rad), floor_z_(floor_z), params_(params) {
  validateParams(params_);
  headings_ = params_.headings;
  heading_ = skip_first ? 1 : 0;
  if (heading_ >= headings_) step_ = Step::kDone;
}

double LookAround::yaw() const {
  return wrapAngle(first_yaw_ + 2.0 * std::numbers::pi * heading_ / headings_);
}

Vec3 LookAround::hopGoal(const Vec3& from) const {
  // Away from the scan's height, the hop goes back to it; at it, down as far as the baseline
  // (or at least half of it) keeps the body above the floor, else up.
  const double tolerance = 0.25 * params_.vertical_baseline_m;
  if (std::abs(from.z() - centre_.z()) > tolerance) return Vec3(from.x(), from.y(), centre_.z());
  const double down = std::min(params_.vertical_baseline_m, from.z() - (floor_z_ + params_.min_height_m));
  const double z = down >= 0.5 * params_.vertical_baseline_m ? from.z() - down : from.z() + params_.vertical_baseline_m;
  return Vec3(from.x(), from.y(), z);
}

bool LookAround::awayFromHeight(const Vec3& at) const {
  return std::abs(at.z() - centre_.z()) > 0.25 * params_.vertical_baseline_m;
}

void LookAround::next() {
  switch (step_) {
    case Step::kTurn: step_ = Step::kCaptureFirst; break;
    case Step::kCaptureFirst: step_ = Step::kHop; break;
    case Step::kHop: step_ = Step::kCaptureSecond; break;
    case Step::kCaptureSecond: skipHeading(); break;
    case Step::kBack: step_ = Step::kDone; break;
    case Step::kDone: break;
  }
}

void LookAround::skipHeading() {
  ++heading_;
  step_ = heading_ < headings_ ? Step::kTurn : Step::kDone;
}

}  // namespace parallax::mission
