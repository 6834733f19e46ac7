#pragma once
// Which frontiers a drone's next plan skips, and what was left when its exploration ended.
//
// Two limits keep a mission from trying one target forever:
// - failures: a frontier whose planning failed `max_failures_per_frontier` times is skipped
//   until new depth arrives (which may open a way: every frontier gets its attempts back);
// - visits: `max_pairs_per_frontier` pairs flown at one frontier that stayed as it was, or at
//   frontiers at one place (VisitedPlaces: a frontier each pair changes a little gets a new id
//   each time; measured: industrial 4 flew 33 pairs in 485 s in one corner).
//
// Thread contract: thread-compatible; the mission thread owns it.

#include <map>
#include <optional>
#include <set>
#include <vector>

#include "core/exploration/exploration_map.h"
#include "core/exploration/visited_places.h"
#include "core/trajectory/clearance.h"

namespace parallax::planning {

struct FrontierLimits {
  int max_failures_per_frontier = 3;
  int max_pairs_per_frontier = 3;
  double revisit_radius_m = 0.5;              // one place: frontiers this close ...
  double revisit_max_normal_angle_deg = 45.0;  // ... that face the same way (0 m: by id only)
};

/// The frontiers a drone left when its exploration ended, by why (cells: frontier voxels).
struct FrontiersLeft {
  int unreachable = 0, unreachable_cells = 0;  // plans found no way to them max_failures_per_frontier times
  int given_up = 0, given_up_cells = 0;        // max_pairs_per_frontier pairs flown there did not clear them
  int dormant = 0, dormant_cells = 0;          // no viewpoint pair can reconstruct them
  // ... of them, the cells where a drone could be: free with the planner's clearance (not the
  // inside of a pipe). Unknown space there may be open to a drone, seen through a gap.
  int dormant_open = 0, dormant_open_cells = 0;
  int largest_dormant_open_cells = 0;          // of one frontier
};

/// The cells of frontier `f` where a drone could be: free with `min_clearance_m` from mapped
/// surfaces (under `margin`), as FrontiersLeft counts them for dormant frontiers.
std::vector<Vec3> openCells(const exploration::Frontier& f, const exploration::ExplorationMap& map,
                            const trajectory::SurfaceMargin* margin, double min_clearance_m);

class FrontierBookkeeping {
 public:
  explicit FrontierBookkeeping(const FrontierLimits& limits);

  /// A plan for frontier `id` failed (a negative id: no frontier, nothing counted).
  void countFailure(int id);
  /// A plan for frontier `id` failed as it must fail again (the same map, the same start): it
  /// is skipped at once.
  void giveUp(int id);
  /// New depth may open a way: every frontier gets its attempts back.
  void forgiveFailures() { failures_.clear(); }
  /// Frontiers whose planning failed at least once since the last forgiveness.
  std::set<int> failed() const;
  bool hasFailed(int id) const { return failures_.contains(id); }

  /// What a pair flown at a frontier used up.
  struct Visit {
    bool frontier_done = false;  // the frontier's id reached max_pairs_per_frontier with this pair
    bool place_done = false;     // its place did
  };
  /// A pair flown for frontier `id` at `place` (as planned; nullopt: no place known).
  Visit countVisit(int id, const std::optional<exploration::FrontierPlace>& place);
  /// Frontier ids flown max_pairs_per_frontier times.
  std::set<int> flownOut() const;

  /// The frontiers the next plan skips: failed too often, or flown often enough (by id, and
  /// the active ones by place).
  std::set<int> excluded(const exploration::FrontierStructure& frontiers) const;
  /// What is left in `map`: active frontiers excluded by failures or visits, dormant ones and
  /// their cells where a drone with `min_clearance_m` (under `margin`) could be.
  FrontiersLeft left(const exploration::ExplorationMap& map, const trajectory::SurfaceMargin* margin, double min_clearance_m) const;

  const FrontierLimits& limits() const { return limits_; }

 private:
  bool placeDone(const exploration::Frontier& f) const;

  FrontierLimits limits_;
  std::map<int, int> failures_;  // failed plans per frontier id
  std::map<int, int> visits_;    // pairs completed per frontier id (an id lives while the frontier is unchanged)
  exploration::VisitedPlaces visited_places_;
};

}  // namespace parallax::planning
