#pragma once
// Local viewpoint refinement with pairs (paper, "Trajectory Planning"): after the global tour,
// the viewpoint candidates of the next frontiers in the window are refined jointly. Changing
// one viewpoint of a pair independently of its partner could destroy the pair's
// reconstructability, so the graph connects each viewpoint only to its partner and to the
// viewpoints of the other frontiers: a frontier is entered at one viewpoint of one of its
// pairs, left at the partner, and the path ends at the midpoint of the last frontier in the
// window. The graph is layered in tour order, so the shortest path is an exact dynamic
// programme over (pair, direction) per layer.
//
// Line pairs are flown in their sampled direction (first -> second), since their yaws keep
// that direction in view; uniform pairs may be flown either way.

#include <functional>
#include <vector>

#include "core/exploration/global_tour.h"
#include "core/exploration/viewpoint_pair.h"

namespace parallax::exploration {

/// The pose the refinement starts from.
struct RefinementStart {
  Vec3 position = Vec3::Zero();
  double yaw_rad = 0.0;
};

struct RefinedVisit {
  int pair_index = 0;     // into the frontier's pair list
  bool reversed = false;  // true: second viewpoint visited first
  const Viewpoint& entry(const std::vector<ViewpointPair>& pairs) const {
    return reversed ? pairs[pair_index].second : pairs[pair_index].first;
  }
  const Viewpoint& exit(const std::vector<ViewpointPair>& pairs) const {
    return reversed ? pairs[pair_index].first : pairs[pair_index].second;
  }
};

struct RefinementResult {
  std::vector<RefinedVisit> visits;  // one per refined frontier (all but the last in the window)
  double cost = 0.0;
};

/// Path length between two positions (straight line, or a collision-free path search).
using PathLength = std::function<double(const Vec3&, const Vec3&)>;

/// `frontier_pairs[k]` are the candidate pairs of the k-th frontier of the window, in tour
/// order; the first size() - 1 are refined, the last contributes its best pair's midpoint as
/// the end point. A window with a single frontier refines that frontier and ends at its exit.
RefinementResult refineWindow(const RefinementStart& start, const std::vector<std::vector<ViewpointPair>>& frontier_pairs,
                              const TourCostParams& cost, const PathLength& length);

}  // namespace parallax::exploration
