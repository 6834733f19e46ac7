#pragma once
// Where pairs were flown, by the frontier each was planned for.
//
// The depth of a pair changes the frontier it was flown for, and a changed frontier comes back
// with a new id: a limit on pairs per frontier id never acts on a drone that keeps flying pairs
// at one place (measured: industrial 4 flew 33 pairs in 485 s in one corner, at frontiers
// 2063–2188; docs/benchmarks.md, "Pairs at one place"). Counting pairs by place does.

#include <vector>

#include "core/common/pose.h"

namespace parallax::exploration {

/// A frontier's place: its centre and the normal towards its unknown side.
struct FrontierPlace {
  Vec3 mean = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();
};

class VisitedPlaces {
 public:
  /// Two places are the same within `radius_m` of each other and with normals at most
  /// `max_normal_angle_deg` apart (the two sides of a thin wall are different places).
  /// A radius of 0 turns the count off: no place is ever visited.
  VisitedPlaces(double radius_m, double max_normal_angle_deg);

  /// A pair was flown for a frontier at `place`.
  void add(const FrontierPlace& place);
  /// The pairs flown at the same place as `place`.
  int pairsAt(const FrontierPlace& place) const;
  std::size_t size() const { return places_.size(); }

 private:
  double radius_m_;
  double min_normal_cos_;
  std::vector<FrontierPlace> places_;
};

}  // namespace parallax::exploration
