#pragma once
// What summary.json says of a mission from its own records (docs/metrics.md): each drone's
// end, effort and counters, the odometry's own statistics, the fleet's totals, the planning
// timing and the fleet coordination. Nothing here needs the truth, so that a mission on a real
// drone has the same summary; the simulator adds the metrics against its ground truth
// (app/sim_mission.h).

#include <nlohmann/json.hpp>

#include <map>
#include <vector>

#include "core/exploration/exploration_map.h"
#include "core/mission/mission.h"
#include "core/perception/map_anchored_odometry.h"
#include "core/perception/visual_inertial_odometry.h"

namespace parallax::record {

/// {"median", "p95"} of `values` (0 for none).
nlohmann::json medianAndP95(const std::vector<double>& values);
/// The `q` quantile of `values`, linearly interpolated (0 for none).
double percentile(std::vector<double> values, double q);

/// What the alignment to the map did over a map's integrations (exploration.alignment).
nlohmann::json alignmentJson(const std::vector<exploration::IntegrationTiming>& integrations);
/// Failed depth requests by status, every status named (0 where none failed so), and the total.
nlohmann::json depthFailuresJson(const std::map<perception::DepthStatus, int>& failures);

/// Drone `uav`'s entry of "uavs": how it ended (completed, end_reason, end_detail, what was
/// left), its flight from the commands (time, path, speed, energy) and its counters.
/// `with_alignment`: the map alignment's statistics too (exploration.alignment.enabled).
nlohmann::json droneRecordJson(const mission::Mission& mission, int uav, bool with_alignment);
/// The VIO's own statistics (odometry.vio) and those of its hold to the map (odometry.map_anchor).
nlohmann::json vioJson(const perception::VioStats& stats);
nlohmann::json mapAnchorJson(const perception::MapAnchoredOdometry& anchor);

/// The fleet's totals from its drones' entries: completed (every drone), the first end that
/// was not "explored" (named by its drone in a fleet), the longest exploration time, and the
/// sums of path, energy, FoV violation and collisions with the mean speed.
nlohmann::json fleetTotalsJson(const nlohmann::json& uavs);
/// "planning_ms": every planning step's time and its stages, over all drones.
nlohmann::json planningTimingJson(const mission::Mission& mission);
/// "base_node" or "racer" (the coordination of two or more drones) into `summary`.
void addFleetCoordination(const mission::Mission& mission, nlohmann::json& summary);

}  // namespace parallax::record
