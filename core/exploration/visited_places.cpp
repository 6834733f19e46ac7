#include "core/exploration/visited_places.h"

#include <cmath>
#include <numbers>

#include "core/common/params.h"

namespace parallax::exploration {

VisitedPlaces::VisitedPlaces(double radius_m, double max_normal_angle_deg)
    : radius_m_(radius_m), min_normal_cos_(std::cos(max_normal_angle_deg * std::numbers::pi / 180.0)) {
  checkRange("revisit_radius_m", radius_m, 0.0, 1e3);
  checkRange("revisit_max_normal_angle_deg", max_normal_angle_deg, 0.0, 180.0);
}

void VisitedPlaces::add(const FrontierPlace& place) {
  if (radius_m_ > 0.0) places_.push_back(place);
}

int VisitedPlaces::pairsAt(const FrontierPlace& place) const {
  int n = 0;
  for (const FrontierPlace& p : places_) {
    if ((p.mean - place.mean).norm() <= radius_m_ && p.normal.dot(place.normal) >= min_normal_cos_) ++n;
  }
  return n;
}

}  // namespace parallax::exploration
