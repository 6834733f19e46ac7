#pragma once
// Trajectory generation for the three modes of the paper's comparison (section "Trajectory
// Planning"), all on the same 4-D uniform cubic B-spline:
//
//   kBaseline    FUEL: geometric A* path -> position B-spline optimised for smoothness,
//                clearance and feasibility; then a separate yaw B-spline that follows FUEL's
//                look-forward yaw waypoints (heading 2 s ahead) and turns to the goal yaw in
//                the last second. Nothing keeps the flight direction in view.
//   kConstrained joint optimisation of (x, y, z, ξ) with the rotational constraints, initialised
//                with a straight line from start to goal.
//   kAStar       the same joint optimisation initialised by the yaw-aware A* path (the paper's
//                method, default).
//
// Joint cost over the control points q_i = (p_i, ξ_i) (NLopt L-BFGS, soft constraints):
//   J = w_sp Σ‖Δ³p_i / d̄‖² + w_sξ Σ(Δ³ξ_i / δξ)²                      smoothness (third differences)
//     + λ_c Σ (d_0 - d(p_i))²₊                                          ESDF clearance
//     + λ_d Σ [(‖v_i,xy‖ - v_max)²₊ + (|v_i,z| - v_z,max)²₊ + (|ξ̇_i| - ξ̇_max)²₊ + (‖a_i,xy‖ - a_max)²₊]
//     + λ_fov Σ g(‖v_i,xy‖) · wrap(ξ̄_i - atan2(v_i,y, v_i,x))²         limited-FoV constraint
//     + λ_sw Σ_i Σ_k Σ_τ (d_sw - ‖p_i - o_k(t_i + τ)‖)²₊                separation from the other drones
//                                         (fleet; RACER's swarm term, over a window τ ∈ [-T, T])
// with v_i, a_i the control-point differences (bspline.h), ξ̄_i the yaw between the two control
// points of v_i, and g(s) = s² / (s² + s_0²) fading the FoV term out near hover, where the
// heading is undefined (after Liu et al. 2018: penalise the angle between yaw and velocity).
// The first three control points carry the start state (p, v, ξ, ξ̇; zero acceleration) and the
// last three the goal at rest, so the boundary conditions hold exactly.
// After optimisation the knot span is stretched if a limit is still exceeded (time scaling
// keeps the geometry, so clearance and FoV are unchanged).
//
// Thread contract: thread-compatible; the optimiser reads the ESDF only.

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/params.h"
#include "core/map/esdf.h"
#include "core/trajectory/predicted_path.h"
#include "core/trajectory/trajectory.h"
#include "core/trajectory/yaw_aware_astar.h"

namespace parallax::trajectory {

enum class TrajectoryMode : std::uint8_t { kBaseline, kConstrained, kAStar };
inline constexpr std::array<std::pair<std::string_view, TrajectoryMode>, 3> kTrajectoryModeNames{
    {{"baseline", TrajectoryMode::kBaseline}, {"constrained", TrajectoryMode::kConstrained}, {"astar", TrajectoryMode::kAStar}}};

struct DynamicLimits {
  double max_velocity_mps = 1.0;           // horizontal; FUEL's planner limit for indoor flight
  double max_vertical_velocity_mps = 0.5;
  double max_acceleration_mps2 = 0.8;      // RACER real-world max_acc
  double max_yaw_rate_radps = 0.9;         // FUEL paper
  void visit(ParamVisitor& v);
  void validate() const;
};

struct TrajectoryOptimizerParams {
  TrajectoryMode mode = TrajectoryMode::kAStar;
  DynamicLimits limits;
  double control_point_spacing_m = 0.35;   // FUEL manager/control_points_distance
  double dense_spacing_m = 0.1;            // follow_search_path fallback: the A* grid is 0.2 m
  // A relaxed plan (no in-view search) longer than this turns on the spot to face its motion,
  // flies facing it (the heading towards the path point heading_lookahead_m ahead), and turns
  // to the goal yaw at the end. Flying metres sideways or backwards is blind flight; a turn in
  // place is the lesser evil. Shorter relaxed hops (a pair's sideways baseline) fly as searched.
  double relaxed_face_motion_min_m = 1.5;
  double heading_lookahead_m = 0.8;
  double planning_speed_fraction = 0.7;    // initial time allocation at this share of the limits
  double smoothness_position_weight = 5.0; // paper w_s,p
  double smoothness_yaw_weight = 2.5;      // paper w_s,ξ
  double clearance_weight = 10.0;          // paper λ_c
  double clearance_m = 0.6;                // d_0: clearance below which the ESDF term acts (FUEL dist0 0.7)
  double feasibility_weight = 2.0;         // paper λ_d
  double fov_weight = 10.0;                // λ_fov (paper: 10)
  double fov_speed_scale_mps = 0.2;        // s_0 of g(s)
  double separation_weight = 10.0;         // λ_sw
  double separation_m = 1.5;               // d_sw: above the checked 1 m minimum, a margin for tracking
  double separation_window_s = 2.0;        // ... from the other's positions within this many seconds
  double separation_window_step_s = 0.5;
  double yaw_waypoint_weight = 0.3;        // baseline: FUEL ld_waypt
  double look_ahead_s = 2.0;               // baseline: FUEL look-forward time
  double relax_time_s = 1.0;               // baseline: no look-forward waypoint in the last second
  int max_iterations = 600;  // cost evaluations
  // A guard against a hang only: the evaluation cap binds (reproducible runs). At 100 ms it can
  // bind on a loaded machine (optimisation p95 30-55 ms with two missions on two cores); runs
  // of the same seed under different load differed (docs/benchmarks.md), likely from this.
  double max_time_ms = 1000.0;
  // L-BFGS correction pairs kept; 0: NLopt's default, as many as evaluations, whose vector
  // products cost more than the cost function (docs/benchmarks.md, "L-BFGS memory").
  int lbfgs_memory = 20;
  YawAwareAStarParams astar;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// Where the trajectory starts: the current reference (continuity) or the estimated state.
struct StartState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
};

/// Per-request relaxations of the configured mode.
struct PlanOptions {
  bool free_goal_yaw = false;   // any arrival yaw (the way home): the search picks it
  bool relax_heading = false;   // position search without the in-view rule, still jointly optimised
  const PredictedPaths* neighbours = nullptr;  // the other drones' paths (fleet): keep d_sw away
  // A fallback: no optimisation, a B-spline with control points dense_spacing_m apart through
  // the search path, which hugs the path's clearance instead of cutting its corners.
  bool follow_search_path = false;
  int max_expansions = 0;       // > 0: at most this many A* expansions (both searches together)
};

/// The separation term's inputs: control point i is at time t0 + (i - 1) Δt.
struct SeparationTerm {
  TimePoint t0{};
  const PredictedPaths* neighbours = nullptr;
};

enum class PlanStatus : std::uint8_t { kOk, kNoPath, kStartBlocked, kGoalBlocked };

struct PlanTiming {
  double search_ms = 0.0;
  double optimise_ms = 0.0;
};

struct TrajectoryPlan {
  PlanStatus status = PlanStatus::kNoPath;
  Trajectory trajectory;
  Trajectory unoptimised;                  // the initial B-spline (time-scaled): a fallback
  std::vector<PoseWaypoint> initial_path;  // the path the optimisation started from
  int iterations = 0;
  int expansions = 0;                      // A* expansions spent, the position search included
  double cost = 0.0;
  PlanTiming timing;
  std::string detail;
};

class TrajectoryOptimizer {
 public:
  /// `shared_cost_to_go`: see YawAwareAStar.
  /// `margin` (optional): see YawAwareAStar; the clearance term keeps it too.
  TrajectoryOptimizer(const map::OccupancyMap& map, const map::Esdf& esdf, const TrajectoryOptimizerParams& params,
                      std::shared_ptr<const FreeSpaceCostToGo> shared_cost_to_go = nullptr, const SurfaceMargin* margin = nullptr);

  /// Plans from `start` (at time `t0`) to the goal pose in the configured mode.
  TrajectoryPlan plan(TimePoint t0, const StartState& start, const PoseWaypoint& goal, const PlanOptions& options = {}) const;
  /// See YawAwareAStar::canStartFrom.
  bool canStartFrom(const Vec3& p) const { return astar_.canStartFrom(p); }
  /// See YawAwareAStar::traversable: a point the search may pass, with the full clearance.
  bool traversable(const Vec3& p) const { return astar_.traversable(p); }
  /// The B-spline along the straight segment to `goal`, not optimised, with the yaw held at the
  /// start's (control points dense_spacing_m apart, timed by the limits): a short way out for a
  /// drone no search can start from. Its check is the caller's.
  TrajectoryPlan straight(TimePoint t0, const StartState& start, const PoseWaypoint& goal) const;
  /// See YawAwareAStar::prepare.
  void prepare() const { astar_.prepare(); }
  const std::shared_ptr<const FreeSpaceCostToGo>& costToGo() const { return astar_.costToGo(); }

  /// The B-spline control points sampled along `path` (initial time allocation, boundary
  /// control points from `start` and the goal at rest). Exposed for tests.
  UniformBspline initialise(const StartState& start, const std::vector<PoseWaypoint>& path, double spacing_m = 0.0) const;

  /// Optimises the inner control points; `joint` optimises yaw and position together with the
  /// FoV term, otherwise the position only. Returns the number of cost evaluations.
  int optimise(Eigen::MatrixXd& q, double dt, bool joint, const SeparationTerm& separation = {}) const;
  /// Baseline: the yaw control points after the position is fixed (look-forward waypoints).
  int optimiseYawSeparately(Eigen::MatrixXd& q, double dt) const;
  /// The joint cost and its gradient over all control points (tests check it against
  /// finite differences). `dims` selects the terms: position, yaw, or both.
  double cost(const Eigen::MatrixXd& q, double dt, bool position, bool yaw, bool fov, Eigen::MatrixXd* gradient,
              const SeparationTerm& separation = {}) const;
  /// Stretches the knot span until every limit holds.
  double feasibleKnotSpan(const Eigen::MatrixXd& q, double dt) const;

  const TrajectoryOptimizerParams& params() const { return params_; }

 private:
  double yawWaypointCost(const Eigen::MatrixXd& q, const std::vector<double>& targets, Eigen::MatrixXd* g) const;
  // The initial B-spline as flown without optimisation: its knot span stretched until every
  // limit holds (plan()'s fallback and straight()).
  Trajectory unoptimised(TimePoint t0, const UniformBspline& init) const;
  const map::OccupancyMap& map_;
  const map::Esdf& esdf_;
  const SurfaceMargin* margin_;
  TrajectoryOptimizerParams params_;
  YawAwareAStar astar_;
};

}  // namespace parallax::trajectory
