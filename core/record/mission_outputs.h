#pragma once
// What any mission writes beside its summary (docs/metrics.md): each drone's estimate.tum,
// planning.csv and its odometry's traces, the map (map.bt, map.ply) and the log (log.txt).
// Drone 0 keeps the single-drone names; the others get their index ("estimate_uav2.tum").
// The simulator adds what needs the truth (app/sim_mission.h).

#include <filesystem>
#include <string>
#include <vector>

#include "core/mission/mission.h"
#include "core/perception/map_anchored_odometry.h"
#include "core/perception/visual_inertial_odometry.h"

namespace parallax::record {

/// The traces a drone's odometry keeps, where it has them (the VIO's frames, its hold to the map).
struct OdometryTraces {
  const perception::VisualInertialOdometry* vio = nullptr;
  const perception::MapAnchoredOdometry* anchor = nullptr;
};

/// "" for drone 0, "_uav2" for drone 2.
std::string droneSuffix(int uav);

/// Writes the records into `dir` (which must exist), each file under a temporary name and
/// renamed when complete; `traces` has one entry per drone (or none). Throws FileError
/// naming the file that could not be written.
void writeMissionRecords(const mission::Mission& mission, const std::vector<OdometryTraces>& traces,
                         const std::filesystem::path& dir);

}  // namespace parallax::record
