#pragma once
// The clearance the searches and the checks measure, and the start relief they share: one
// definition, so that the search never plans what the check then refuses.
//
// On estimated poses a mapped surface is where the drone's estimate was when it mapped it; the
// drone now may be off from that by the drift since. A `SurfaceMargin` gives that pose error
// for the surface nearest a point, and the clearance is measured to the surface less it: every
// threshold (the search's, the check's, the optimiser's, the safety monitor's) then keeps it
// on top of the body and the map's own error (docs/exploration.md, "Clearance on estimated
// poses"). Without a margin (the oracle's poses) the clearance is the distance itself.

#include <algorithm>

#include "core/common/pose.h"
#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"

namespace parallax::trajectory {

/// The pose error a drone may have against the mapped surface at `surface`, in metres.
class SurfaceMargin {
 public:
  virtual ~SurfaceMargin() = default;
  /// `surface`: the nearest mapped obstacle point to where the clearance is measured.
  virtual double at(const Vec3& surface) const = 0;
  /// No margin is larger: beyond the nearest surface's distance less this, none can matter.
  virtual double maximum() const = 0;
};

/// Distance to the nearest mapped obstacle or to the map box's walls and ceiling.
inline double clearanceAt(const Vec3& p, const map::OccupancyMap& map, const map::Esdf& esdf) {
  return std::min(esdf.distance(p), map.boundaryDistance(p));
}

/// The same, less the margin of the nearest surface (found along the ESDF's gradient) when
/// `margin` is given.
inline double clearanceAt(const Vec3& p, const map::OccupancyMap& map, const map::Esdf& esdf, const SurfaceMargin* margin) {
  if (!margin) return clearanceAt(p, map, esdf);
  Vec3 gradient;
  const double d = esdf.distanceAndGradient(p, gradient);
  const double boundary = map.boundaryDistance(p);
  // Far from every surface the margin cannot decide: the ESDF is clamped there anyway.
  if (d >= esdf.params().max_distance_m - 1e-6) return std::min(d - margin->maximum(), boundary);
  const double g = gradient.norm();
  const Vec3 surface = g > 1e-9 ? Vec3(p - gradient * (d / g)) : p;
  return std::min(d - margin->at(surface), boundary);
}

/// The clearance required near a start whose own clearance is `start_clearance`: that less
/// `tolerance`, never below `floor` (the body and a margin) nor above `full` (the normal
/// requirement). A drone hovering too close can then leave, but not by going closer.
inline double startReliefClearance(double start_clearance, double tolerance, double floor, double full) {
  return std::clamp(start_clearance - tolerance, floor, full);
}

}  // namespace parallax::trajectory
