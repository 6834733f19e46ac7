#pragma once
// The parameters of one drone's mission (ExplorationAgent): captures, replanning, recovery,
// the narrow-passage mode, and the controller's and planner's groups (`agent:` in the YAML).

#include "core/common/params.h"
#include "core/mission/look_around.h"
#include "core/mission/pose_error_margin.h"
#include "core/planning/exploration_planner.h"
#include "core/trajectory/controller.h"

namespace parallax::mission {

/// A narrow way (a 1.0 m doorway) on estimated poses: flown slowly, where tracking errors are
/// small, with the clearances that leaves (docs/exploration.md, "Narrow passages").
struct NarrowPassageParams {
  bool enabled = true;
  double max_speed_mps = 0.3;          // horizontal and vertical, for the whole way
  // Taken off the searches', the optimiser's and the checks' clearances: the tracking share of
  // the 0.4 m (body 0.2 + a voxel + 0.1 tracking at full speed).
  double clearance_reduction_m = 0.08;
  // Only the way through a passage the drone is at: longer narrow ways are refused. Measured:
  // a 14 m narrow way across an outdoor yard ended in a collision (random outdoor 1).
  double max_length_m = 3.0;

  void visit(ParamVisitor& v);
  void validate() const;
};

struct AgentParams {
  double capture_position_tolerance_m = 0.15;
  double capture_yaw_tolerance_rad = 0.1;
  double capture_speed_tolerance_mps = 0.15;
  double capture_timeout_s = 3.0;          // capture anyway after this long at the trajectory's end
  double initial_pair_min_height_m = 0.35; // first take-off frame above this height
  double traversed_radius_m = 0.5;         // the take-off column marked free (the operator checks the take-off spot is clear)
  double body_clearance_radius_m = 0.3;    // in flight, the space around the body is marked free as it goes
  double body_mark_spacing_m = 0.2;        // ... every this much flight
  // Within this radius of the body even occupied voxels become free (the drone is there: a
  // voxel a depth image put there is a stray match), after every depth image and mark; 0: off.
  // Below the body's 0.2 m so that a drifted estimate does not carve into a real wall.
  double body_solid_radius_m = 0.15;
  double replan_period_s = 1.5;            // FUEL thresh_replan3
  double safety_check_rate_hz = 10.0;
  double separation_yield_horizon_s = 2.0;  // a later path's conflict stops this drone only this soon
  int max_failures_per_frontier = 3;
  int max_pairs_per_frontier = 3;          // pairs flown at one unchanged frontier before it is given up
  // ... or at frontiers this close that face the same way (0: by frontier id only). A frontier
  // that each pair changes a little gets a new id each time and would be flown forever.
  double revisit_radius_m = 0.5;
  double revisit_max_normal_angle_deg = 45.0;
  // Ways out of a blocked start (planning::EscapeParams) flown one after another without a
  // plan in between; then the drone hovers as before (the map around it may be wrong).
  int max_escapes_in_a_row = 3;
  double retry_delay_s = 0.5;
  double retry_min_move_m = 0.2;           // a drone alone retries a failed plan only on a changed map or from a
                                           // start this far away (and not at rest); 0: always retry
  int max_return_attempts = 3;            // retried retry_delay_s apart
  double return_goal_radius_m = 0.6;       // no way home: land this close to the take-off spot instead
  int max_return_waits = 60;              // fleet: times the way home may wait for another drone (wait_for_work_s each)
  double wait_for_work_s = 2.0;            // fleet: every frontier is another drone's target; ask again after this
  double max_stranded_s = 30.0;            // every frontier left failed: wait this long for new depth before ending
  // A target no plan reaches under the pose-error margin, which one would reach were its way
  // seen again (a doorway seen from afar): the drone flies the way up to this long before the
  // first point that is too close, to see it there. 0: off.
  double approach_back_s = 2.0;
  // No way home from here (after the waits and stagings): back along the track the drone flew
  // in, by the narrow planner (slow, closer: the drone was there), up to this far along the
  // track per step, then home planned again from there. Measured: outdoor-4 of the sweep
  // explored 98.5 % and ended hovering in a corner it had reached by a narrow way. 0: off.
  double retrace_step_m = 6.0;
  // Before exploration ends, a dormant frontier with more cells than this where a drone could
  // be (free, the planner's clearance) is flown to and looked at; one left says the mission
  // is not complete (FrontiersLeft::largest_dormant_open_cells). Measured: oracle missions that
  // explored 98-99 % ended with at most 264 such cells in one frontier (most below 150); random
  // halls whose other rooms were seen only through doorways, with 243 to 933. 0: off.
  int max_open_dormant_cells = 200;
  // Flown pose_margin.max_blind_m with tracking lost: the drone hovers; after this long it
  // turns to face the mapped surfaces (texture to track), after twice this long it hops
  // vertically (parallax for new landmarks), after three times it flies back to where tracking
  // was last good; after max_blind_wait_s it goes on with the margins the blind flight widened.
  double blind_turn_after_s = 2.0;
  double max_blind_wait_s = 12.0;
  double periodic_pair_spacing_m = 0.0;    // > 0: consecutive frames this far apart also form pairs
  bool depth_for_both_views = false;       // a pair gives a depth image for each of its views
  double still_timeout_s = 5.0;            // a pair's view waits this long for its full-size still from the link
                                           // (as MASt3R's two pointmaps); false: the first only
  // A loop closure of the odometry (perception::LoopClosure) rebuilds the map from its inputs,
  // each moved by the correction of its time, so that surfaces mapped during the drift join
  // the corrected frame. The inputs are kept for it (a depth image is 1.2 MB). Only for a map
  // this drone alone writes: a fleet's maps take other drones' depth, which the agent does not
  // keep (the mission turns it off for fleets, and when its odometry makes no closures).
  bool rebuild_map_on_loop_closure = true;
  LookAroundParams look_around;
  PoseMarginParams pose_margin;
  NarrowPassageParams narrow_passage;
  trajectory::ControllerParams controller;
  planning::PlannerParams planner;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// The planner for narrow ways: every clearance from mapped surfaces less the reduction, the
/// speed at the passage's.
planning::PlannerParams narrowPlannerParams(const AgentParams& agent);

}  // namespace parallax::mission
