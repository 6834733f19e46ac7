#pragma once
// Checks a trajectory before it is flown, and the rest of the flown trajectory while the map
// grows (the safety monitor). FUEL and RACER fly their optimiser's output unchecked (RACER
// issue 47) and rely on replanning; here an invalid trajectory is never executed.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

#include "core/common/params.h"
#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"
#include "core/trajectory/predicted_path.h"
#include "core/trajectory/trajectory.h"
#include "core/trajectory/trajectory_optimizer.h"

namespace parallax::trajectory {

struct TrajectoryCheckParams {
  // ESDF distance to occupied voxel centres: body radius 0.2 m, plus one voxel (the mapped
  // surface lies up to a voxel inside the true one where rays meet it obliquely), plus 0.1 m
  // for tracking. 0.3 m let three drones touch pillars (docs/benchmarks.md).
  double min_clearance_m = 0.4;
  // Start relief: a drone already closer than min_clearance_m (viewpoint drift, a surface mapped
  // late) could otherwise plan nothing, not even the way out. Over the first start_relief_m of
  // path the clearance may stay at the start's own (less start_relief_tolerance_m), but never
  // below start_relief_floor_m: the body radius 0.2 m plus 0.05 m.
  double start_relief_m = 0.6;
  double start_relief_tolerance_m = 0.02;
  double start_relief_floor_m = 0.25;
  double unknown_clearance_m = 0.2;  // no unknown space this close (18 probes): it may hide a surface
  // ... when the flight direction is not in view (relaxed recovery plans): the body radius,
  // 0.2 m, plus the tracking error. No more than the position search keeps (the planner checks
  // it): 0.3 against the search's 0.25 refused every relaxed path and stranded a drone. The map
  // changes only at pairs, so what the camera faces in flight does not make a plan safer.
  double relaxed_unknown_clearance_m = 0.25;
  double sample_period_s = 0.05;
  double limit_tolerance = 1.05;     // soft optimisation constraints may overshoot by this factor
  double fov_min_speed_mps = 0.15;   // below, the flight direction is undefined (readings: 0.1 m/s)
  double half_fov_rad = 0.608;       // horizontal half field of view of the camera
  // From every other drone's predicted position at the same time: the fleet's 1 m minimum plus
  // the tracking error of the two drones (up to 0.1 m each in the measured missions).
  double min_separation_m = 1.25;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// The first rule a trajectory broke, named once for the logs and the planning record.
enum class CheckFailure : std::uint8_t {
  kNone,
  kEmpty,            // no trajectory to check
  kOutsideMap,       // a sample outside the map's box
  kUnknownSpace,     // a sample in unknown space
  kOccupiedSpace,    // a sample in occupied space
  kNearUnknown,      // unknown space within the margin kept from it
  kClearance,        // closer to a surface than allowed
  kSpeed,            // horizontal speed above the limit
  kVerticalSpeed,
  kAcceleration,
  kYawRate,
  kSeparation,       // too close to another drone's predicted path
  kFieldOfView,      // the flight direction outside the camera's field of view
};
inline constexpr std::array<std::pair<std::string_view, CheckFailure>, 13> kCheckFailureNames{{
    {"none", CheckFailure::kNone},
    {"empty", CheckFailure::kEmpty},
    {"outside_map", CheckFailure::kOutsideMap},
    {"unknown_space", CheckFailure::kUnknownSpace},
    {"occupied_space", CheckFailure::kOccupiedSpace},
    {"near_unknown", CheckFailure::kNearUnknown},
    {"clearance", CheckFailure::kClearance},
    {"speed", CheckFailure::kSpeed},
    {"vertical_speed", CheckFailure::kVerticalSpeed},
    {"acceleration", CheckFailure::kAcceleration},
    {"yaw_rate", CheckFailure::kYawRate},
    {"separation", CheckFailure::kSeparation},
    {"field_of_view", CheckFailure::kFieldOfView},
}};

struct TrajectoryCheck {
  CheckFailure failure = CheckFailure::kNone;  // the first rule broken
  bool ok() const { return failure == CheckFailure::kNone; }
  std::string reason;              // empty when ok: the failure with its value, time and place
  double first_failure_s = std::numeric_limits<double>::infinity();  // since the trajectory's start
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double max_speed_mps = 0.0;
  double max_yaw_rate_radps = 0.0;
  double fov_violation_s = 0.0;    // time with the horizontal velocity outside the field of view
  double min_separation_m = std::numeric_limits<double>::infinity();  // to the nearest neighbour
  int conflict_uav = -1;           // the first failure is this drone's predicted path (it moves: wait)
};

/// What to check: the safety monitor checks only the geometry (clearance and known space).
struct CheckScope {
  bool limits = true;
  bool field_of_view = true;
  bool unknown_margin = true;  // the planning margin to unknown space (the safety monitor checks the point only)
  bool heading_relaxed = false;  // planned without the in-view rule: the wider unknown margin applies
  double from_s = 0.0;
  double to_s = std::numeric_limits<double>::infinity();
  const PredictedPaths* neighbours = nullptr;  // the other drones (fleet): keep min_separation_m
  const SurfaceMargin* margin = nullptr;       // the pose error kept from mapped surfaces (clearance.h)
};

TrajectoryCheck checkTrajectory(const Trajectory& trajectory, const map::OccupancyMap& map, const map::Esdf& esdf,
                                const DynamicLimits& limits, const TrajectoryCheckParams& params, const CheckScope& scope);

}  // namespace parallax::trajectory
