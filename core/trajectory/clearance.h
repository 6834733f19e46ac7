#pragma once
// The clearance the searches and the checks measure, and the start relief they share: one
// definition, so that the search never plans what the check then refuses.

#include <algorithm>

#include "core/common/pose.h"
#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"

namespace parallax::trajectory {

/// Distance to the nearest mapped obstacle or to the map box's walls and ceiling.
inline double clearanceAt(const Vec3& p, const map::OccupancyMap& map, const map::Esdf& esdf) {
  return std::min(esdf.distance(p), map.boundaryDistance(p));
}

/// The clearance required near a start whose own clearance is `start_clearance`: that less
/// `tolerance`, never below `floor` (the body and a margin) nor above `full` (the normal
/// requirement). A drone hovering too close can then leave, but not by going closer.
inline double startReliefClearance(double start_clearance, double tolerance, double floor, double full) {
  return std::clamp(start_clearance - tolerance, floor, full);
}

}  // namespace parallax::trajectory
