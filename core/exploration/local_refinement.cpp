#include "core/exploration/local_refinement.h"

#include <limits>

#include "core/common/check.h"

namespace parallax::exploration {

RefinementResult refineWindow(const RefinementStart& start, const std::vector<std::vector<ViewpointPair>>& frontier_pairs,
                              const TourCostParams& cost, const PathLength& length) {
  PARALLAX_CHECK(!frontier_pairs.empty());
  const std::size_t refined = frontier_pairs.size() == 1 ? 1 : frontier_pairs.size() - 1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto edge = [&](const Vec3& a, double ya, const Vec3& b, double yb) {
    return connectionCost(a, ya, b, yb, length(a, b), cost);
  };
  // Layer states: (pair, direction). best[k][s] = cheapest cost to leave frontier k in state s.
  struct State {
    RefinedVisit visit;
    double cost;
    int from;
  };
  std::vector<std::vector<State>> layers(refined);
  for (std::size_t k = 0; k < refined; ++k) {
    const auto& pairs = frontier_pairs[k];
    PARALLAX_CHECK(!pairs.empty());
    for (int i = 0; i < static_cast<int>(pairs.size()); ++i) {
      const bool fixed_direction = pairs[i].sampled_by == SamplingMode::kLine || pairs[i].single;
      for (bool reversed : {false, true}) {
        if (reversed && fixed_direction) continue;
        const RefinedVisit v{i, reversed};
        const Viewpoint& in = v.entry(pairs);
        const Viewpoint& out = v.exit(pairs);
        const double within = pairs[i].single ? 0.0 : edge(in.position, in.yaw_rad, out.position, out.yaw_rad);
        State best{v, kInf, -1};
        if (k == 0) {
          best.cost = edge(start.position, start.yaw_rad, in.position, in.yaw_rad) + within;
        } else {
          for (int s = 0; s < static_cast<int>(layers[k - 1].size()); ++s) {
            const State& prev = layers[k - 1][s];
            const Viewpoint& prev_out = prev.visit.exit(frontier_pairs[k - 1]);
            const double c = prev.cost + edge(prev_out.position, prev_out.yaw_rad, in.position, in.yaw_rad) + within;
            if (c < best.cost) best = State{v, c, s};
          }
        }
        layers[k].push_back(best);
      }
    }
  }
  // End at the midpoint of the last frontier's best pair (its yaw: the heading on arrival).
  int best_last = 0;
  double best_cost = kInf;
  for (int s = 0; s < static_cast<int>(layers.back().size()); ++s) {
    double c = layers.back()[s].cost;
    if (frontier_pairs.size() > 1) {
      const Viewpoint& out = layers.back()[s].visit.exit(frontier_pairs[refined - 1]);
      const Vec3 end = frontier_pairs.back().front().midpoint();
      const Vec3 d = end - out.position;
      c += connectionCost(out.position, out.yaw_rad, end, std::atan2(d.y(), d.x()), length(out.position, end), cost);
    }
    if (c < best_cost) {
      best_cost = c;
      best_last = s;
    }
  }
  RefinementResult result;
  result.cost = best_cost;
  result.visits.resize(refined);
  for (int k = static_cast<int>(refined) - 1, s = best_last; k >= 0; --k) {
    result.visits[k] = layers[k][s].visit;
    s = layers[k][s].from;
  }
  return result;
}

}  // namespace parallax::exploration
