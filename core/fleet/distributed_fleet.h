#pragma once
// The fully distributed baseline (RACER-like), selectable with `--fleet racer`:
//   - every drone keeps its own map (an ExplorationMap per drone), fed by its own depth and by
//     the depth the others share over the simulated channel (sim_channel.h) — RACER exchanges
//     map chunks; here the depth images behind them are sent (size of the valid pixels), so
//     latency, bandwidth and loss shape how far the maps diverge;
//   - trajectories are broadcast over the same channel; each drone plans around the paths it
//     has received (late or missing ones are the baseline's risk, the safety monitor the
//     backstop);
//   - hgrid cells are redistributed by pairwise interactions: every `interaction_period_s` a
//     drone takes the partner it has not spoken with for longest, solves the two-vehicle
//     capacitated routing problem over the cells either owns (on its own map, with the
//     partner's last known position), and sends the result; the partner applies it to the
//     cells whose ownership it has not updated since.
// What it lacks against the base node, as in the paper: no global map, no all-drone
// assignment, no handover of a paused or silent drone's cells.
//
// Thread contract: thread-compatible; runs on the mission thread with the agents it steers.

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "core/common/component.h"
#include "core/common/params.h"
#include "core/exploration/exploration_map.h"
#include "core/fleet/cell_assignment.h"
#include "core/fleet/sim_channel.h"
#include "core/geometry/camera_model.h"
#include "core/fleet/fleet_member.h"

namespace parallax::fleet {

struct DistributedParams {
  double interaction_period_s = 2.0;   // RACER: pairwise CVRP at most every few seconds
  double path_share_period_s = 0.5;    // trajectory broadcast (also sent at every new trajectory)
  double cell_speed_mps = 1.0;
  double min_cell_demand_m3 = 0.5;
  AssignmentParams assignment;
  ChannelParams channel;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// One drone of the distributed fleet: its agent and the map it alone writes.
struct DistributedMember {
  std::reference_wrapper<FleetMember> agent;
  std::reference_wrapper<exploration::ExplorationMap> map;
};

class DistributedFleet final : public Component {
 public:
  /// Members are not owned and must outlive the fleet. `on_depth` sees every depth image a
  /// drone produced (the mission's evaluation map, which no drone reads).
  DistributedFleet(std::vector<DistributedMember> members, const geometry::CameraIntrinsics& intrinsics,
                   const DistributedParams& params, std::function<void(const perception::DepthResult&)> on_depth = {});

  std::string_view name() const override { return "distributed-fleet"; }
  void tick(TimePoint now) override;

  /// Drone 0's belief of who owns each hgrid cell (-1: nobody), for display.
  const std::vector<int>& cellOwner() const { return beliefs_.front().owner; }
  const ChannelStats& channelStats() const { return channel_.stats(); }
  int interactions() const { return interactions_; }
  const std::vector<double>& solveTimesMs() const { return solve_ms_; }

 private:
  struct DepthShare {
    perception::DepthResult result;
  };
  struct PathShare {
    trajectory::PredictedPath path;
  };
  struct CellsShare {  // the outcome of a pairwise interaction
    std::vector<int> cells;
    std::vector<int> owners;  // drone id per cell
    TimePoint decided;
  };
  using Message = std::variant<DepthShare, PathShare, CellsShare>;

  struct Belief {
    std::vector<int> owner;               // per hgrid cell id
    std::vector<TimePoint> decided;       // when that ownership was decided
    std::vector<TimePoint> last_contact;  // per partner: last interaction
    std::vector<std::optional<Vec3>> partner_position;
    TimePoint next_interaction{};
    TimePoint next_path_share{};
  };

  void deliver(TimePoint now, std::size_t k);
  void interact(TimePoint now, std::size_t k);
  void updateAssigned(std::size_t k);
  void broadcastPath(TimePoint now, std::size_t k);

  std::vector<DistributedMember> members_;
  geometry::CameraIntrinsics intrinsics_;
  DistributedParams params_;
  std::function<void(const perception::DepthResult&)> on_depth_;
  SimChannel<Message> channel_;
  std::vector<Belief> beliefs_;
  int interactions_ = 0;
  std::vector<double> solve_ms_;
  TimePoint now_{};                   // the last tick (agents' listeners send at it)
  bool initialised_ = false;
  std::set<std::size_t> pending_path_;  // drones with a new trajectory to broadcast
};

}  // namespace parallax::fleet
