#pragma once
// How a drone's mission ended, and the judgement when its exploration ends: explored, or
// frontiers left that mean reachable space may still be unknown (and where).
//
// A mission that ends with reachable space unexplored says so: frontiers no trajectory
// reached, frontiers pairs did not clear, or dormant frontiers with many cells where a drone
// could be (unknown space seen through a gap no plan passed).

#include <array>
#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <utility>

#include "core/exploration/frontier_structure.h"
#include "core/planning/frontier_bookkeeping.h"

namespace parallax::mission {

/// How a drone's mission ended (summary.json `end_reason`), named once for the log and the GUI.
enum class EndReason : std::uint8_t {
  kNone,            // still flying
  kExplored,        // no frontier left (dormant ones, which no pair can reconstruct, aside)
  kFrontiersLeft,   // frontiers left that no trajectory reaches, or that pairs failed to clear
  kCrashed,
  kNoWayHome,       // hovering where it is: the operator must take over
  kTrackingLost,    // hovering where it is: tracking did not come back (the operator must take over)
  kOperatorReturn,  // the operator sent it home before exploration ended
  kOperatorLand,    // the operator landed it
};
inline constexpr std::array<std::pair<std::string_view, EndReason>, 8> kEndReasonNames{{
    {"running", EndReason::kNone},
    {"explored", EndReason::kExplored},
    {"frontiers_left", EndReason::kFrontiersLeft},
    {"crashed", EndReason::kCrashed},
    {"no_way_home", EndReason::kNoWayHome},
    {"tracking_lost", EndReason::kTrackingLost},
    {"operator_return", EndReason::kOperatorReturn},
    {"operator_land", EndReason::kOperatorLand},
}};

/// A crash or a drone left hovering outweighs how the exploration itself ended; any other
/// reason does not replace the first one given.
inline bool overridesEnd(EndReason r) {
  return r == EndReason::kCrashed || r == EndReason::kNoWayHome || r == EndReason::kTrackingLost;
}

/// What the judgement looks at besides the frontiers.
struct EndCriteria {
  int max_open_dormant_cells = 200;  // AgentParams::max_open_dormant_cells (0: off)
  double min_clearance_m = 0.4;      // the planner's check, for the report
  bool pose_margin = true;           // plans kept the pose-error margin, for the report
  int max_pairs_per_frontier = 3;
};

struct ExplorationEnd {
  EndReason reason = EndReason::kExplored;
  std::string detail;  // what is left and why (up to five excluded frontiers, where)
};

/// No frontier left to try: explored, or frontiers left (`excluded`: the ones the plans skip).
ExplorationEnd judgeExplorationEnd(const planning::FrontiersLeft& left, const exploration::FrontierStructure& frontiers,
                                   const std::set<int>& excluded, const EndCriteria& criteria);

}  // namespace parallax::mission
