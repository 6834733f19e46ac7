#pragma once
// The base node of the paper's semi-distributed fleet ("Multi-UAV Exploration Method").
// Consumer drones have no onboard compute, so coordination runs on the ground station:
//   - one global map (ExplorationMap: occupancy, ESDF, hgrid, frontiers) fed by every drone's
//     depth — the agents write into the map the node reads;
//   - every `assignment_period_s`, one iteration for all drones at once: the hgrid cells that
//     still need exploring are assigned to the available drones (cell_assignment.h), each
//     drone's scope becomes the frontiers of its cells, and each drone's planner builds its
//     tour through them (the same ground station runs every drone's planning);
//   - trajectories shared at every tick: each drone plans around the others' predicted paths
//     and its safety monitor enforces the minimum separation;
//   - reassignment when cells are explored, a drone is paused or loses its link for longer than
//     `handover_after_s`, or the operator gives a drone a region (its cells are fixed to it and
//     its frontiers closed to the others).
//
// Thread contract: thread-compatible; runs on the mission thread with the agents it steers.

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/common/component.h"
#include "core/common/params.h"
#include "core/exploration/exploration_map.h"
#include "core/fleet/cell_assignment.h"
#include "core/fleet/fleet_member.h"

namespace parallax::fleet {

struct BaseNodeParams {
  double assignment_period_s = 1.0;
  double handover_after_s = 10.0;     // a paused or disconnected drone keeps its cells this long
  double silent_after_s = 1.0;        // no telemetry (10 Hz) for this long: the link is gone
  double cell_speed_mps = 1.0;        // assignment costs: straight-line flight time at this speed
  double keep_bonus_s = 5.0;          // a drone's current cells cost this much less (no dithering)
  double min_cell_demand_m3 = 0.5;    // a cell with frontiers but little unknown volume still weighs
  AssignmentParams assignment;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// One assignment iteration, for the mission log, the GUI and the benchmarks.
struct AssignmentRecord {
  double time_s = 0.0;
  int drones = 0;
  int cells = 0;
  double solve_ms = 0.0;
  double objective = 0.0;
};

class BaseNode final : public Component {
 public:
  using MemberRef = std::reference_wrapper<FleetMember>;
  /// The drones' missions are not owned and must outlive the node.
  BaseNode(const exploration::ExplorationMap& map, std::vector<MemberRef> agents, const BaseNodeParams& params);

  std::string_view name() const override { return "base-node"; }
  void tick(TimePoint now) override;

  /// The drone each hgrid cell is assigned to (index: cell id; -1: none).
  const std::vector<int>& cellOwner() const { return cell_owner_; }
  const std::vector<AssignmentRecord>& assignments() const { return records_; }
  const std::vector<std::string>& log() const { return log_; }

 private:
  bool available(std::size_t k, TimePoint now);
  void shareTrajectories();
  void assign(TimePoint now);
  void note(TimePoint now, const std::string& text);

  const exploration::ExplorationMap& map_;
  std::vector<MemberRef> agents_;
  BaseNodeParams params_;
  std::vector<std::optional<TimePoint>> unavailable_since_;
  std::vector<bool> handed_over_;
  std::vector<int> cell_owner_;
  TimePoint next_assignment_{};
  std::vector<AssignmentRecord> records_;
  std::vector<std::string> log_;
};

}  // namespace parallax::fleet
