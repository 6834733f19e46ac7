#include "core/mission/exploration_agent.h"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "core/common/stopwatch.h"
#include "core/planning/dormant_look.h"
#include "core/planning/way_home.h"
#include "core/trajectory/clearance.h"
#include "core/trajectory/trajectory_check.h"

namespace parallax::mission {

std::string_view ExplorationAgent::taskName() const {
  if (link_lost_) return "link lost: the drone brakes to a hover";
  if (paused_) return "paused: hovering";
  switch (task_) {
    case Task::kNone: return phase_ == AgentPhase::kExploring ? "planning" : phaseName(phase_);
    case Task::kToFirst: return "to the first viewpoint";
    case Task::kCaptureFirst: return "capturing the first view";
    case Task::kToSecond: return "to the second viewpoint";
    case Task::kCaptureSecond: return "capturing the second view";
    case Task::kEscape: return "backing away from the map to plan";
    case Task::kLookAround: return "looking around: a vertical pair on every side";
    case Task::kApproach: return "approaching a narrow way to see it again";
    case Task::kPassage: return "through a narrow way, slowly";
  }
  return "?";
}

ExplorationAgent::ExplorationAgent(VehicleLink& link, perception::Odometry& odometry, perception::DepthEstimator& depth,
                                   exploration::ExplorationMap& map, const geometry::CameraIntrinsics& intrinsics,
                                   const AgentParams& params,
                                   std::shared_ptr<const trajectory::FreeSpaceCostToGo> planning_tables)
    : link_(link), odometry_(odometry), map_(map), intrinsics_(intrinsics), params_(params),
      margin_(map.map(), params.pose_margin),
      planner_(map, params.planner, std::move(planning_tables), params.pose_margin.enabled ? &margin_ : nullptr),
      narrow_planner_(map, narrowPlannerParams(params), planner_.costToGo(), params.pose_margin.enabled ? &margin_ : nullptr),
      flight_(link, params.controller),
      arrival_{params.capture_position_tolerance_m, params.capture_yaw_tolerance_rad, params.capture_speed_tolerance_mps,
               params.capture_timeout_s},
      scans_(params.look_around, arrival_, [this](TimePoint t, const std::string& text) { note(t, text); },
             [this](TimePoint t, const perception::PairView& first, const perception::PairView& second) {
               submitPair(t, first, second, perception::PairKind::kLookAround);
             }),
      tracking_({.max_blind_m = params.pose_margin.max_blind_m,
                 .turn_after_s = params.blind_turn_after_s,
                 .max_wait_s = params.max_blind_wait_s,
                 .blind_growth_per_m = params.pose_margin.blind_growth_per_m,
                 .min_height_above_home_m = params.look_around.min_height_m},
                [this](TimePoint t, const std::string& text) { note(t, text); }),
      safety_(map.map(), map.esdf(), params.planner.trajectory.limits, params.safety_check_rate_hz, params.separation_yield_horizon_s),
      writer_(map, intrinsics, params.rebuild_map_on_loop_closure),
      requests_(link, odometry, depth, writer_, {params.depth_for_both_views, intrinsics.width, intrinsics.height, params.still_timeout_s}),
      frontier_counts_({.max_failures_per_frontier = params.max_failures_per_frontier,
                        .max_pairs_per_frontier = params.max_pairs_per_frontier,
                        .revisit_radius_m = params.revisit_radius_m,
                        .revisit_max_normal_angle_deg = params.revisit_max_normal_angle_deg}) {
  validateParams(params_);
  planner_.prepare();
  flight_.setNewPathCallback([this] {
    if (path_listener_) path_listener_(predictedPath());
  });
}

namespace {
std::string describe(const trajectory::Trajectory& t, bool unoptimised) {
  const trajectory::TrajectoryStats s = t.stats();
  char text[120];
  std::snprintf(text, sizeof text, "%.1f s, %.2f m, %.2f rad of yaw%s", s.duration_s, s.length_m, s.yaw_travel_rad,
                unoptimised ? " (unoptimised path)" : "");
  return text;
}
}  // namespace

void ExplorationAgent::note(TimePoint now, const std::string& text) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "[%8.2f s] ", toSeconds(now));
  record_.log.push_back(stamp + text);
}

void ExplorationAgent::pollLink(TimePoint now) {
  inbox_.clear();
  link_.poll(inbox_);
  for (const Telemetry& t : inbox_.telemetry) {
    telemetry_ = t;
    try {
      odometry_.addTelemetry(t);
    } catch (const std::exception& e) {
      odometryError(now, "a reading", e);
    }
  }
  for (const CameraFrame& f : inbox_.frames) onFrame(now, f);
  for (const VehicleEvent& e : inbox_.events) {
    if (e.kind == VehicleEvent::Kind::kCollision) {
      ++record_.collisions;
      note(now, "collision: " + e.detail);
    }
  }
  if (telemetry_ && telemetry_->mode == FlightMode::kCrashed && phase_ != AgentPhase::kDone) {
    record_.crashed = true;
    phase_ = AgentPhase::kDone;
    note(now, "the drone crashed; mission over");
    end(now, EndReason::kCrashed, "the drone crashed");
  }
}

void ExplorationAgent::odometryError(TimePoint now, std::string_view input, const std::exception& e) {
  // The step is lost, not the mission: the estimate goes on from the next input, and the
  // safety monitor and the margins judge it as they judge any estimate.
  ++record_.odometry_errors;
  note(now, "odometry failed on " + std::string(input) + ": " + e.what());
}

void ExplorationAgent::onFrame(TimePoint now, const CameraFrame& frame) {
  try {
    odometry_.addFrame(frame);
  } catch (const std::exception& e) {
    odometryError(now, "frame " + std::to_string(frame.sequence), e);
    return;
  }
  auto view = [&]() -> std::optional<perception::PairView> {
    const auto pose = odometry_.cameraPoseOfFrame(frame.sequence);
    if (!pose) return std::nullopt;
    return perception::PairView{frame, *pose};
  };
  if (capture_.wants(frame.stamp)) capture_.offer(view());
  if (phase_ == AgentPhase::kTakingOff && !takeoff_view_ && telemetry_ &&
      telemetry_->height_m >= params_.initial_pair_min_height_m) {
    takeoff_view_ = view();
  }
  if (params_.periodic_pair_spacing_m > 0.0 && phase_ == AgentPhase::kExploring) {
    const auto current = view();
    if (!current) return;
    if (!last_periodic_) {
      last_periodic_ = current;
    } else if ((current->T_W_C_estimate.translation() - last_periodic_->T_W_C_estimate.translation()).norm() >=
               params_.periodic_pair_spacing_m) {
      submitPair(frame.stamp, *last_periodic_, *current, perception::PairKind::kPeriodic);
      last_periodic_ = current;
    }
  }
}

void ExplorationAgent::submitPair(TimePoint now, const perception::PairView& reference, const perception::PairView& other,
                                  perception::PairKind kind) {
  const bool at_frontier = kind == perception::PairKind::kViewpointPair || kind == perception::PairKind::kSingleView;
  requests_.send(now, reference, other, kind, at_frontier ? current_.frontier_id : -1, at_frontier ? &current_.pair : nullptr,
                 record_.flown_pairs);
}

void ExplorationAgent::followLoopClosures(TimePoint now) {
  const std::span<const perception::LoopClosure> loops = odometry_.loopClosures();
  if (loops.size() <= loops_seen_) return;
  Vec3 jump = Vec3::Zero();  // of the current estimate
  for (std::size_t i = loops_seen_; i < loops.size(); ++i) jump += loops[i].shift_W;
  record_.loop_closures += static_cast<int>(loops.size() - loops_seen_);
  loops_seen_ = loops.size();
  std::ostringstream text;
  text << "loop closure: the estimate moved " << std::fixed << std::setprecision(2) << jump.norm() << " m";
  if (const auto rebuilt = writer_.rebuild(loops)) {
    ++record_.map_rebuilds;
    record_.rebuild_ms += rebuilt->wall_ms;
    margin_.forget();  // the surfaces moved: every one is old until seen again
    text << "; map rebuilt from " << rebuilt->inputs << " inputs (" << rebuilt->timing.changed_voxels << " voxels changed, "
         << std::setprecision(0) << rebuilt->wall_ms << " ms)";
    map_changed_ = true;
    frontier_counts_.forgiveFailures();
    last_failed_step_.reset();
    target_changed_ = true;
  }
  note(now, text.str());
  last_body_mark_.reset();
  // The trajectory and the hover point were planned in the old frame, next to surfaces that the
  // rebuild moved with the drone's estimate: they move with it, so the flight goes on, and the
  // next plan and the safety check use the rebuilt map.
  flight_.shift(jump);
}

void ExplorationAgent::integrateDepth(TimePoint now) {
  const auto on_answer = [&](const perception::DepthResult& r, const exploration::MapWriter::DepthWrite* written) {
    if (!written) {
      ++record_.depth_failures[r.status];
      note(now, "depth request " + std::to_string(r.request_id) + " failed (" +
                    std::string(enumName<perception::DepthStatus>(r.status, perception::kDepthStatusNames)) + "): " + r.detail);
      return;
    }
    if (params_.pose_margin.enabled) margin_.stamp(r.depth, written->T_W_C, intrinsics_);
    record_.integration.push_back(written->timing);
    const double res = map_.map().grid().resolution();
    record_.explored_m3 += double(written->timing.newly_known) * res * res * res;
    if (depth_listener_) depth_listener_(r);
    ++record_.depth_images;
    map_changed_ = true;
    clear_body_pending_ = true;
    frontier_counts_.forgiveFailures();  // new depth may open the way
    if (current_.frontier_id >= 0) {
      const exploration::Frontier* f = map_.frontiers().find(current_.frontier_id);
      if (!f || f->dormant || map_.frontiers().isCovered(current_.frontier_id)) target_changed_ = true;
    }
  };
  requests_.sendReady(now);
  requests_.takeAnswers(on_answer, record_.flown_pairs);
}

void ExplorationAgent::updateNeighbour(const trajectory::PredictedPath& path) {
  for (trajectory::PredictedPath& p : neighbours_) {
    if (p.uav == path.uav) {
      p = path;
      return;
    }
  }
  neighbours_.push_back(path);
}

trajectory::PlanOptions ExplorationAgent::options(trajectory::PlanOptions base) const {
  base.neighbours = &neighbours_;
  return base;
}

void ExplorationAgent::tick(TimePoint now) {
  if (phase_ == AgentPhase::kDone) return;
  pollLink(now);
  if (phase_ == AgentPhase::kDone) return;
  const auto est = odometry_.predicted(now);
  if (!est) return;
  if (params_.pose_margin.enabled) margin_.update(*est);
  tracking_.observe(*est);
  followLoopClosures(now);
  integrateDepth(now);
  if (!watchLink(now, *est)) return;
  switch (phase_) {
    case AgentPhase::kWaitLink:
      if (link_.linkState().status == LinkStatus::kConnected) {
        home_ = est->position_W;
        home_yaw_ = est->yaw_rad;
        start_time_ = now;
        link_.send(VehicleAction::kTakeOff);
        phase_ = AgentPhase::kTakingOff;
        note(now, "take-off");
      }
      break;
    case AgentPhase::kTakingOff: takeOff(now, *est); break;
    case AgentPhase::kExploring:
      if (!waitForTracking(now, *est)) explore(now, *est);
      break;
    case AgentPhase::kReturning:
      if (waitForTracking(now, *est)) break;
      if (return_retry_ && now >= *return_retry_) startReturn(now, *est);
      if (flight_.following() && flight_.arrived(now, *est, arrival_) && return_staged_) {
        // Up to where the way home was too narrow for old surfaces: seen again, plan it again.
        return_staged_ = false;
        flight_.hover(*est);
        startReturn(now, *est);
      } else if (flight_.following() && flight_.arrived(now, *est, arrival_)) {
        link_.send(VehicleAction::kLand);
        flight_.stopFollowing();
        record_.returned_home = true;
        phase_ = AgentPhase::kLanding;
        note(now, "home: landing");
      }
      break;
    case AgentPhase::kLanding:
      if (telemetry_ && telemetry_->mode == FlightMode::kLanded) {
        record_.landed = true;
        phase_ = AgentPhase::kDone;
        note(now, "landed");
      }
      break;
    case AgentPhase::kDone: break;
  }
  if (phase_ == AgentPhase::kExploring || phase_ == AgentPhase::kReturning) {
    markBodySpace(*est);
    safetyCheck(now, *est);
    flight_.control(now, *est, paused_, telemetry_ ? telemetry_->velocity_W_mps : Vec3::Zero(), record_.commanded);
    record_.estimated.push_back({toSeconds(now), poseFromXyzYaw(est->position_W, est->yaw_rad)});
  }
}

bool ExplorationAgent::watchLink(TimePoint now, const perception::OdometryEstimate& est) {
  const bool flying = phase_ == AgentPhase::kExploring || phase_ == AgentPhase::kReturning;
  const bool lost = link_.linkState().status == LinkStatus::kLost;
  if (lost && flying && !link_lost_) {
    // Commands no longer arrive: the drone brakes on its own command timeout. Planning on
    // would only make trajectories nobody flies; the base node hands the cells over.
    link_lost_ = true;
    flight_.hover(est);
    note(now, "link lost: the drone brakes to a hover on its command timeout");
  } else if (!lost && link_lost_) {
    link_lost_ = false;
    flight_.hover(est);  // where it stopped, not where the link went
    replanAfterStop(now);
    note(now, "link back: replanning from where the drone stopped");
    if (phase_ == AgentPhase::kReturning) {
      return_attempts_ = 0;
      startReturn(now, est);
    }
  }
  return !link_lost_;
}

void ExplorationAgent::takeOff(TimePoint now, const perception::OdometryEstimate& est) {
  if (!telemetry_ || telemetry_->mode != FlightMode::kFlying) return;
  if (!capture_.waiting() && !capture_.ready()) {
    capture_.captureFrom(now);  // the top of the climb: the second view of the vertical pair
    return;
  }
  const std::optional<perception::PairView> top = capture_.take();
  if (!top) return;
  // The column the drone climbed through is free, though no camera looked at it.
  // The take-off volume, which the operator checks is clear: a capsule of the traversed radius
  // from the ground up to that radius above the flight height.
  record_.integration.push_back(
      writer_.writeTraversed(home_, est.position_W + Vec3(0, 0, params_.traversed_radius_m), params_.traversed_radius_m, est.stamp,
                             odometry_.loopClosures()));
  flight_height_ = est.position_W.z();
  if (takeoff_view_) {
    submitPair(now, *top, *takeoff_view_, perception::PairKind::kTakeOff);
    note(now, "airborne; take-off pair submitted");
  } else {
    note(now, "airborne; no take-off pair (the climb was too short)");
  }
  flight_.hover(est);
  phase_ = AgentPhase::kExploring;
  need_plan_ = true;
  next_plan_ = now;
  if (params_.look_around.at_take_off) startLookAround(now, est, takeoff_view_.has_value(), "after the take-off pair");
}

bool ExplorationAgent::startLookAround(TimePoint now, const perception::OdometryEstimate& est, bool skip_first,
                                       std::string_view why) {
  if (!scans_.start(now, est, skip_first, home_.z(), why, flight_)) return false;
  record_.look_arounds = scans_.scans();
  task_ = Task::kLookAround;
  need_plan_ = false;
  return true;
}

void ExplorationAgent::lookAround(TimePoint now, const perception::OdometryEstimate& est) {
  const LookAroundFlight::Step step = scans_.step(now, est, need_plan_, flight_, capture_, planner_, neighbours_);
  record_.look_around_pairs = scans_.pairs();
  if (step.stop_handled) need_plan_ = false;
  if (step.done) {
    task_ = Task::kNone;
    need_plan_ = true;
    next_plan_ = now;
  }
}

void ExplorationAgent::explore(TimePoint now, const perception::OdometryEstimate& est) {
  if (paused_) return;
  switch (task_) {
    case Task::kNone:
      if (need_plan_ && now >= next_plan_) planNext(now, est);
      break;
    case Task::kToFirst:
      // Periodic replanning only matters once the map has changed since the last plan.
      if (need_plan_ || target_changed_ || (map_changed_ && toSeconds(now - plan_time_) >= params_.replan_period_s)) {
        if (!flight_.arrived(now, est, arrival_)) {
          planNext(now, est);
          break;
        }
      }
      if (flight_.following() && flight_.arrived(now, est, arrival_)) {
        capture_.captureFrom(now);
        task_ = Task::kCaptureFirst;
        left_in_flight_.clear();
      }
      break;
    case Task::kCaptureFirst: {
      if (!capture_.ready()) break;
      first_view_ = capture_.take();
      if (current_.pair.single) {
        submitPair(now, *first_view_, *first_view_, perception::PairKind::kSingleView);
        ++record_.pairs_completed;
        // With estimated depth a single view brings none (the none ablation's depth comes from
        // the periodic pairs): counted, the drone moves on instead of capturing it forever.
        countVisit(now);
        task_ = Task::kNone;
        need_plan_ = true;
        break;
      }
      const Hop hop = planHop(now, est);
      const planning::CheckedTrajectory& t = hop.way;
      if (!t.ok()) {
        char text[200];
        std::snprintf(text, sizeof text, "no way to the second viewpoint of a %s pair (baseline %.2f m, yaw %.2f -> %.2f): %s",
                      current_.pair.sampled_by == exploration::SamplingMode::kLine ? "line" : "uniform",
                      (current_.exit().position - current_.entry().position).norm(), current_.entry().yaw_rad,
                      current_.exit().yaw_rad, t.detail.c_str());
        map_.frontiers().removePair(current_.frontier_id, current_.pair);  // the other pairs remain
        failFrontier(current_.frontier_id, now, text);
        break;
      }
      note(now, std::string(hop.narrow ? "hop (narrow): " : "hop: ") + describe(t.plan.trajectory, t.used_unoptimised));
      followHop(hop);
      task_ = Task::kToSecond;
      break;
    }
    case Task::kToSecond:
      if (need_plan_) {  // stopped by the safety monitor: a new way to the same viewpoint
        const Hop hop = planHop(now, est);
        need_plan_ = false;
        if (!hop.way.ok()) {
          failFrontier(current_.frontier_id, now, "lost the way to the second viewpoint: " + hop.way.detail);
          break;
        }
        followHop(hop);
      }
      if (flight_.following() && flight_.arrived(now, est, arrival_)) {
        capture_.captureFrom(now);
        task_ = Task::kCaptureSecond;
      }
      break;
    case Task::kLookAround: lookAround(now, est); break;
    case Task::kApproach:
    case Task::kPassage:
      // A narrow way to a pair's first viewpoint: the pair is flown from there, as the normal
      // planner could not plan it.
      if (narrow_pair_ && flight_.following() && flight_.arrived(now, est, arrival_)) {
        capture_.captureFrom(now);
        task_ = Task::kCaptureFirst;
        left_in_flight_.clear();
        break;
      }
      // There (or stopped by the monitor): the way was seen on the approach, or flown; plan again.
      if (!flight_.following() || flight_.arrived(now, est, arrival_)) {
        narrow_pair_ = false;
        flight_.hover(est);
        task_ = Task::kNone;
        need_plan_ = true;
        next_plan_ = now;
      }
      break;
    case Task::kEscape:
      // Out (or stopped by the monitor): plan from where the drone is now.
      if (!flight_.following() || now >= flight_.trajectory().end()) {
        task_ = Task::kNone;
        need_plan_ = true;
        next_plan_ = now;
      }
      break;
    case Task::kCaptureSecond:
      if (!capture_.ready()) break;
      submitPair(now, *first_view_, *capture_.take(), perception::PairKind::kViewpointPair);
      ++record_.pairs_completed;
      note(now, "pair completed at frontier " + std::to_string(current_.frontier_id));
      countVisit(now);
      first_view_.reset();
      narrow_pair_ = false;
      task_ = Task::kNone;
      need_plan_ = true;
      next_plan_ = now;
      break;
  }
}

ExplorationAgent::Hop ExplorationAgent::planHop(TimePoint now, const perception::OdometryEstimate& est) {
  const trajectory::PoseWaypoint exit{current_.exit().position, current_.exit().yaw_rad};
  planning::CheckedTrajectory t = planner_.planTo(now, flight_.startState(now, est), exit, options());
  if (t.ok()) return {t};
  // The hop between the two views of a uniform pair is sideways to both: in narrow known space
  // no in-view path may exist. The short hop through known free space is then planned without
  // the in-view rule in the search (the joint optimisation still pulls the yaw to the flight
  // direction); it is logged and counted, and the FoV metric shows its cost.
  t = planner_.planTo(now, flight_.startState(now, est), exit, options({.relax_heading = true}));
  if (t.ok()) {
    ++record_.relaxed_hops;
    note(now, "hop to the second viewpoint planned without the in-view rule");
    return {t};
  }
  if (!narrow_pair_) return {t};
  // Where a narrow way led, the hop is as narrow.
  const planning::CheckedTrajectory narrow = narrow_planner_.planTo(now, flight_.startState(now, est), exit, options({.relax_heading = true}));
  if (!narrow.ok()) return {t};
  return {narrow, true};
}

void ExplorationAgent::followHop(const Hop& hop) {
  // A narrow hop: the safety monitor holds it to the check it passed.
  flight_.follow(hop.way.plan.trajectory, hop.narrow ? std::optional(narrow_planner_.params().check) : std::nullopt);
}

void ExplorationAgent::failFrontier(int id, TimePoint now, const std::string& why) {
  ++record_.plan_failures;
  narrow_pair_ = false;
  frontier_counts_.countFailure(id);
  note(now, why);
  task_ = Task::kNone;
  need_plan_ = true;
  next_plan_ = now + fromSeconds(params_.retry_delay_s);
}

void ExplorationAgent::countVisit(TimePoint now) {
  const planning::FrontierBookkeeping::Visit v = frontier_counts_.countVisit(current_.frontier_id, current_place_);
  const int max_pairs = params_.max_pairs_per_frontier;
  if (v.frontier_done) {
    note(now, "frontier " + std::to_string(current_.frontier_id) + " is still there after " + std::to_string(max_pairs) +
                  " pairs: no more pairs for it");
  }
  if (v.place_done) {
    char text[160];
    std::snprintf(text, sizeof text, "%d pairs flown at the frontiers around (%.2f, %.2f, %.2f): no more pairs there", max_pairs,
                  current_place_->mean.x(), current_place_->mean.y(), current_place_->mean.z());
    note(now, text);
  }
}

void ExplorationAgent::endExploration(TimePoint now) {
  record_.frontiers_left = frontier_counts_.left(map_, planner_.margin(), params_.planner.check.min_clearance_m);
  const ExplorationEnd judged =
      judgeExplorationEnd(record_.frontiers_left, map_.frontiers(), frontier_counts_.excluded(map_.frontiers()),
                          {.max_open_dormant_cells = params_.max_open_dormant_cells,
                           .min_clearance_m = params_.planner.check.min_clearance_m,
                           .pose_margin = params_.pose_margin.enabled,
                           .max_pairs_per_frontier = params_.max_pairs_per_frontier});
  end(now, judged.reason, judged.detail);
}

void ExplorationAgent::end(TimePoint now, EndReason reason, const std::string& detail) {
  if (record_.end_reason != EndReason::kNone && !overridesEnd(reason)) return;
  record_.end_reason = reason;
  record_.end_detail = detail;
  note(now, "end: " + std::string(enumName<EndReason>(reason, kEndReasonNames)) + ": " + detail);
}

void ExplorationAgent::planNext(TimePoint now, const perception::OdometryEstimate& est) {
  std::optional<trajectory::PoseWaypoint> flying_to;
  if (task_ == Task::kToFirst && flight_.onTrajectory()) flying_to = trajectory::PoseWaypoint{current_.entry().position, current_.entry().yaw_rad};
  if (!flying_to && escapeBlockedStart(now, est)) {
    task_ = Task::kEscape;
    need_plan_ = false;
    return;
  }
  const std::set<int> excluded = frontier_counts_.excluded(map_.frontiers());
  planning::TaskScope scope = scope_;
  scope.neighbours = &neighbours_;
  const planning::ExplorationPlan plan = planWithLatticePass(now, est, excluded, flying_to, scope);
  record_.planning.push_back({toSeconds(now), plan.timing, planning::planningOutcome(plan), plan.frontier_id});
  need_plan_ = false;
  target_changed_ = false;
  map_changed_ = false;
  plan_time_ = now;
  if (plan.status != planning::ExplorationPlan::Status::kAllTaken) waiting_for_work_ = false;
  if (plan.status == planning::ExplorationPlan::Status::kOk) {
    stranded_since_.reset();
    escapes_in_a_row_ = 0;
  }
  switch (plan.status) {
    case planning::ExplorationPlan::Status::kOk:
      if (plan.unchanged) break;  // depth arrives only at pairs: a periodic replan mostly confirms the target
      if (flying_to && plan.frontier_id != current_.frontier_id) {
        // A relaxed plan goes to the head of the tour; when the way to it keeps failing in view,
        // the drone would switch between it and a target it reaches in view at every new image
        // (measured: industrial 3 for 180 s, until a relaxed hop hit a wall). So a relaxed
        // replan may not take the drone back to a target it left in flight; the flight stands.
        if (plan.relaxed && left_in_flight_.contains(plan.frontier_id)) {
          if (kept_flight_noted_ != flight_.since()) {
            note(now, "no in-view path to any target; not switching back to frontier " +
                          std::to_string(plan.frontier_id) + " without the in-view rule");
            kept_flight_noted_ = flight_.since();
          }
          record_.planning.back().outcome = planning::PlanningOutcome::kKeptFlight;  // planned, but not taken
          break;
        }
        left_in_flight_.insert(current_.frontier_id);
      }
      if (plan.frontier_id != current_.frontier_id) {
        char text[160];
        std::snprintf(text, sizeof text, "target frontier %d (%s pair): viewpoint (%.2f, %.2f, %.2f) yaw %.2f; ", plan.frontier_id,
                      std::string(enumName<exploration::SamplingMode>(plan.pair.sampled_by, exploration::kSamplingModeNames)).c_str(),
                      plan.entry().position.x(), plan.entry().position.y(), plan.entry().position.z(), plan.entry().yaw_rad);
        note(now, text + describe(plan.trajectory, plan.used_unoptimised));
      }
      if (plan.relaxed) {
        ++record_.relaxed_hops;
        note(now, "no in-view path to any target: planned without the in-view rule");
      }
      current_ = plan;
      narrow_pair_ = false;
      // The frontier's place as planned: the stream's depth may change it, and its id, before
      // the pair is flown.
      if (const exploration::Frontier* f = map_.frontiers().find(plan.frontier_id)) {
        current_place_ = exploration::FrontierPlace{f->mean, f->normal};
      } else {
        current_place_.reset();
      }
      flight_.follow(plan.trajectory);
      task_ = Task::kToFirst;
      for (int id : plan.failed_frontiers) frontier_counts_.countFailure(id);
      break;
    case planning::ExplorationPlan::Status::kNoFrontier:
      // Only frontiers still active count: `excluded` keeps the ids of frontiers long gone.
      if (plan.excluded_left > 0 && approachToSeeAgain(now, est, {})) break;
      if (visitOpenDormantFrontier(now, est)) break;
      if (plan.excluded_left > 0 && waitForNewDepth(now, est, plan.detail)) break;
      record_.exploration_finished = true;
      record_.exploration_time_s = toSeconds(now - start_time_);
      note(now, plan.detail.empty() ? "no frontier left: exploration finished"
                                    : "no reachable frontier left (" + plan.detail + "): exploration finished");
      endExploration(now);
      startReturn(now, est);
      break;
    case planning::ExplorationPlan::Status::kAllTaken:
      if (!waiting_for_work_) note(now, "waiting for work: " + plan.detail);
      waiting_for_work_ = true;
      if (!flying_to) {
        flight_.hover(est);
        task_ = Task::kNone;
      }
      need_plan_ = true;
      next_plan_ = now + fromSeconds(params_.wait_for_work_s);
      break;
    case planning::ExplorationPlan::Status::kNoReachableTarget:
      countFailedStep(plan, est);
      if (flying_to) {  // a replan found nothing: the checked flight to the current target stands
        note(now, "replanning found no reachable target (" + plan.detail + "); keeping the current one");
        break;
      }
      if (approachToSeeAgain(now, est, excluded)) break;
      note(now, "no reachable target (" + plan.detail + "); hovering");
      flight_.hover(est);
      task_ = Task::kNone;
      need_plan_ = true;
      next_plan_ = now + fromSeconds(params_.retry_delay_s);
      break;
  }
}

bool ExplorationAgent::flyUpToMargin(TimePoint now, const perception::OdometryEstimate& est, const trajectory::Trajectory& fresh,
                                     const std::string& why) {
  // The way as it would be flown, checked under the real margin: where it first comes too
  // close, the surfaces are older than the way needs.
  trajectory::CheckScope check_scope;
  check_scope.field_of_view = false;
  check_scope.margin = planner_.margin();
  const trajectory::TrajectoryCheck c = trajectory::checkTrajectory(fresh, map_.map(), map_.esdf(), params_.planner.trajectory.limits,
                                                                    params_.planner.check, check_scope);
  const double t_stage = c.ok() ? fresh.duration() : std::max(0.0, c.first_failure_s - params_.approach_back_s);
  const trajectory::TrajectoryState stage = fresh.at(t_stage);
  if ((stage.position - est.position_W).norm() < 0.3) return false;  // as near as it gets: new depth from here did not help
  const planning::CheckedTrajectory t = planner_.planTo(now, flight_.startState(now, est), {stage.position, stage.yaw_rad}, options());
  if (!t.ok()) return false;
  char text[320];
  std::snprintf(text, sizeof text, "%s%s%s: flying to (%.2f, %.2f, %.2f)", why.c_str(), c.ok() ? "" : ", reachable only if its way is seen again: ",
                c.ok() ? "" : c.reason.c_str(), stage.position.x(), stage.position.y(), stage.position.z());
  note(now, text);
  flight_.follow(t.plan.trajectory);
  task_ = Task::kApproach;
  need_plan_ = false;
  ++record_.approaches;
  return true;
}

bool ExplorationAgent::approachToSeeAgain(TimePoint now, const perception::OdometryEstimate& est, const std::set<int>& excluded) {
  if (!params_.pose_margin.enabled || params_.approach_back_s <= 0.0 || !neighbours_.empty()) return false;
  // Frontiers flown often enough stay out; those that failed get their chance under the
  // assumption, except the ones already approached.
  std::set<int> skip = frontier_counts_.flownOut();
  for (int id : excluded)
    if (!frontier_counts_.hasFailed(id)) skip.insert(id);
  // Seen again at close range and still out of reach: slowly, closer, if the way allows it.
  std::set<int> narrow_skip = skip;
  for (const int id : frontier_counts_.failed())
    if (!approached_.contains(id)) narrow_skip.insert(id);
  if (!approached_.empty() && flyNarrowPassage(now, est, narrow_skip, "a frontier seen again from close by")) return true;
  skip.insert(approached_.begin(), approached_.end());
  planning::TaskScope scope = scope_;
  margin_.assumeFresh(true);
  const planning::ExplorationPlan fresh = planner_.planNext(now, flight_.startState(now, est), skip, std::nullopt, scope);
  margin_.assumeFresh(false);
  if (fresh.status != planning::ExplorationPlan::Status::kOk) return false;
  approached_.insert(fresh.frontier_id);
  trajectory::CheckScope check_scope;
  check_scope.field_of_view = false;
  check_scope.margin = planner_.margin();
  if (trajectory::checkTrajectory(fresh.trajectory, map_.map(), map_.esdf(), params_.planner.trajectory.limits, params_.planner.check,
                                  check_scope).ok()) {
    return false;  // not the margin: the plan failed for another reason
  }
  return flyUpToMargin(now, est, fresh.trajectory, "frontier " + std::to_string(fresh.frontier_id));
}

bool ExplorationAgent::flyNarrowPassage(TimePoint now, const perception::OdometryEstimate& est, const std::set<int>& skip,
                                        const std::string& why) {
  if (!params_.narrow_passage.enabled || !neighbours_.empty() || est.quality != perception::OdometryQuality::kGood) {
    return false;
  }
  planning::TaskScope scope = scope_;
  std::set<int> narrow_skip = skip;
  narrow_skip.insert(narrow_flown_.begin(), narrow_flown_.end());
  const planning::ExplorationPlan plan = narrow_planner_.planNext(now, flight_.startState(now, est), narrow_skip, std::nullopt, scope);
  if (plan.status != planning::ExplorationPlan::Status::kOk || plan.trajectory.stats().length_m > params_.narrow_passage.max_length_m) {
    return false;
  }
  narrow_flown_.insert(plan.frontier_id);
  current_ = plan;
  narrow_pair_ = true;
  if (const exploration::Frontier* f = map_.frontiers().find(plan.frontier_id)) {
    current_place_ = exploration::FrontierPlace{f->mean, f->normal};
  } else {
    current_place_.reset();
  }
  char text[240];
  std::snprintf(text, sizeof text, "%s: a narrow way to frontier %d, flown at %.1f m/s with %.2f m less clearance (%s)", why.c_str(),
                plan.frontier_id, params_.narrow_passage.max_speed_mps, params_.narrow_passage.clearance_reduction_m,
                describe(plan.trajectory, plan.used_unoptimised).c_str());
  note(now, text);
  flight_.follow(plan.trajectory, narrow_planner_.params().check);  // the safety monitor holds it to the check it passed
  task_ = Task::kPassage;
  need_plan_ = false;
  ++record_.narrow_passages;
  return true;
}

bool ExplorationAgent::visitOpenDormantFrontier(TimePoint now, const perception::OdometryEstimate& est) {
  if (params_.max_open_dormant_cells <= 0 || !neighbours_.empty()) return false;
  const std::optional<planning::DormantLook> look =
      planning::chooseDormantLook(map_, planner_.margin(), params_.planner.check.min_clearance_m, params_.max_open_dormant_cells,
                                  dormant_visited_, params_.revisit_radius_m * 2.0, narrow_planner_);
  if (!look) return false;
  dormant_visited_.push_back(look->mean);
  const double yaw = look->yaw.value_or(est.yaw_rad);
  const std::vector<Vec3>& goals = look->goals;
  char why[160];
  std::snprintf(why, sizeof why, "dormant frontier %d has %zu cells in the open (unknown space a drone could reach may lie behind it)",
                look->frontier_id, look->open_cells);
  const bool narrow_allowed = params_.narrow_passage.enabled && neighbours_.empty() && est.quality == perception::OdometryQuality::kGood;
  std::string last_failure;
  for (const Vec3& goal : goals) {
    const planning::CheckedTrajectory t = planner_.planTo(now, flight_.startState(now, est), {goal, yaw}, options({.relax_heading = true}));
    if (t.ok()) return flyUpToMargin(now, est, t.plan.trajectory, why);
    last_failure = t.detail;
    if (!params_.pose_margin.enabled) continue;
    margin_.assumeFresh(true);
    const planning::CheckedTrajectory fresh = planner_.planTo(now, flight_.startState(now, est), {goal, yaw}, options({.relax_heading = true}));
    margin_.assumeFresh(false);
    if (fresh.ok() && flyUpToMargin(now, est, fresh.plan.trajectory, why)) return true;
    last_failure = t.detail;
    if (!narrow_allowed) continue;
    // Seen from as close as the normal clearances allow: slowly and closer, where the way allows it.
    const planning::CheckedTrajectory narrow = narrow_planner_.planTo(now, flight_.startState(now, est), {goal, yaw}, options({.relax_heading = true}));
    if (!narrow.ok() || narrow.plan.trajectory.stats().length_m > params_.narrow_passage.max_length_m) {
      last_failure = narrow.ok() ? "narrow: too long a narrow way" : "narrow: " + narrow.detail;
      continue;
    }
    note(now, std::string(why) + ": a narrow way, flown slowly (" + describe(narrow.plan.trajectory, narrow.used_unoptimised) + ")");
    flight_.follow(narrow.plan.trajectory, narrow_planner_.params().check);
    task_ = Task::kPassage;
    need_plan_ = false;
    ++record_.narrow_passages;
    return true;
  }
  char from[120];
  std::snprintf(from, sizeof from, ": no way to look at it from (%.2f, %.2f, %.2f) (", goals.front().x(), goals.front().y(), goals.front().z());
  note(now, std::string(why) + from + last_failure + ")");
  return false;
}

bool ExplorationAgent::escapeBlockedStart(TimePoint now, const perception::OdometryEstimate& est) {
  if (escapes_in_a_row_ >= params_.max_escapes_in_a_row || !planner_.startBlocked(est.position_W)) return false;
  ++escapes_in_a_row_;
  const planning::CheckedTrajectory t = planner_.planEscape(now, flight_.startState(now, est), &neighbours_);
  const double clearance = trajectory::clearanceAt(est.position_W, map_.map(), map_.esdf(), planner_.margin());
  char text[200];
  if (!t.ok()) {
    std::snprintf(text, sizeof text, "too close to the map to plan from (clearance %.2f m), and no way out: %s", clearance,
                  t.detail.c_str());
    note(now, text);
    return false;
  }
  const Vec3 to = t.plan.trajectory.at(t.plan.trajectory.duration()).position;
  std::snprintf(text, sizeof text, "too close to the map to plan from (clearance %.2f m): backing away %.2f m to (%.2f, %.2f, %.2f)",
                clearance, (to - est.position_W).norm(), to.x(), to.y(), to.z());
  note(now, text);
  flight_.follow(t.plan.trajectory, planner_.escapeCheck());
  ++record_.escapes;
  return true;
}

planning::ExplorationPlan ExplorationAgent::planWithLatticePass(TimePoint now, const perception::OdometryEstimate& est,
                                                                const std::set<int>& excluded,
                                                                const std::optional<trajectory::PoseWaypoint>& flying_to,
                                                                const planning::TaskScope& scope) {
  planning::ExplorationPlan plan = planner_.planNext(now, flight_.startState(now, est), excluded, flying_to, scope);
  if (plan.status != planning::ExplorationPlan::Status::kNoFrontier) return plan;
  // Before exploration ends, the frontiers no line or ring pair could reconstruct get a second
  // chance on the sampler's lattice; the step's time includes the pass and the first attempt.
  const auto t_pass = SteadyClock::now();
  const exploration::FrontierUpdateStats pass = map_.frontiers().reviveByLattice();
  if (pass.lattice_revived == 0) return plan;
  note(now, std::to_string(pass.lattice_revived) + " frontiers without a pair got lattice pairs (of " +
                std::to_string(pass.lattice_revived + pass.dormant) + " dormant)");
  const double spent_ms = plan.timing.total_ms + msSince(t_pass);
  plan = planner_.planNext(now, flight_.startState(now, est), excluded, flying_to, scope);
  plan.timing.total_ms += spent_ms;
  return plan;
}

void ExplorationAgent::countFailedStep(const planning::ExplorationPlan& plan, const perception::OdometryEstimate& est) {
  // Planning is deterministic: the same map and nearly the same start fail the same targets
  // again. So a drone alone gives them up at once, instead of searching again, when it is at
  // rest (a retry would start where it is) or where its last failed step started. In a fleet
  // the other drones' paths change between attempts.
  const FailedStep step{map_.depthIntegrations(), est.position_W};
  const bool at_rest = est.velocity_W.norm() < params_.capture_speed_tolerance_mps;
  const bool same_start = last_failed_step_ && last_failed_step_->depth == step.depth &&
                          (last_failed_step_->start - step.start).norm() < params_.retry_min_move_m;
  const bool same_problem = params_.retry_min_move_m > 0.0 && neighbours_.empty() && (at_rest || same_start);
  last_failed_step_ = step;
  for (int id : plan.failed_frontiers) {
    if (same_problem) frontier_counts_.giveUp(id);
    else frontier_counts_.countFailure(id);
  }
  ++record_.plan_failures;
}

bool ExplorationAgent::waitForNewDepth(TimePoint now, const perception::OdometryEstimate& est, const std::string& detail) {
  const std::uint64_t depth = map_.depthIntegrations();
  if (stranded_since_ && depth != stranded_depth_) {
    // The map changed (another drone's depth, a late result): every frontier gets its attempts back.
    frontier_counts_.forgiveFailures();
    stranded_since_.reset();
    need_plan_ = true;
    next_plan_ = now;
    return true;
  }
  if (!stranded_since_) {
    // New depth from here may open a way: a scan where none was flown comes before waiting.
    if (params_.look_around.when_stranded && startLookAround(now, est, false, "before giving up (" + detail + ")")) return true;
    stranded_since_ = now;
    stranded_depth_ = depth;
    note(now, "every frontier left failed (" + detail + "): waiting for new depth");
  }
  if (toSeconds(now - *stranded_since_) >= params_.max_stranded_s) return false;
  flight_.hover(est);
  task_ = Task::kNone;
  need_plan_ = true;
  next_plan_ = now + fromSeconds(params_.wait_for_work_s);
  return true;
}

void ExplorationAgent::startReturn(TimePoint now, const perception::OdometryEstimate& est) {
  task_ = Task::kNone;
  current_ = planning::ExplorationPlan{};
  phase_ = AgentPhase::kReturning;
  return_retry_.reset();
  if (escapeBlockedStart(now, est)) {  // then the way home, from where it got out to
    return_retry_ = flight_.trajectory().end();
    return;
  }
  const std::vector<Vec3> goals = planning::homeGoals(home_, flight_height_, params_.return_goal_radius_m);
  const bool narrow_allowed = params_.narrow_passage.enabled && est.quality == perception::OdometryQuality::kGood;
  const planning::WayHome way = planning::planWayHome(now, flight_.startState(now, est), goals, home_yaw_, planner_,
                                                      narrow_allowed ? &narrow_planner_ : nullptr, &neighbours_);
  const planning::CheckedTrajectory& t = way.way;
  const std::string& home_detail = way.home_detail;
  if (t.ok() && !way.narrow) {
    if (way.relaxed) ++record_.relaxed_hops;
    flight_.follow(t.plan.trajectory);
    note(now, way.goal == 0 ? "returning to the start" : "returning to the start (a point beside it: the way to it is blocked)");
    return;
  }
  if (t.ok()) {
    flight_.follow(t.plan.trajectory, narrow_planner_.params().check);
    ++record_.narrow_passages;
    char text[200];
    std::snprintf(text, sizeof text, "returning to the start%s by a narrow way, at %.1f m/s with %.2f m less clearance (%s)",
                  way.goal == 0 ? "" : " (a point beside it)", params_.narrow_passage.max_speed_mps,
                  params_.narrow_passage.clearance_reduction_m, describe(t.plan.trajectory, t.used_unoptimised).c_str());
    note(now, text);
    return;
  }
  flight_.hover(est);
  // Another drone in the way moves on: wait for it rather than give up.
  if (way.blockedByDrone() && return_waits_ < params_.max_return_waits) {
    if (return_waits_++ == 0) note(now, "the way home passes drone " + std::to_string(t.check.conflict_uav) + ": waiting");
    return_retry_ = now + fromSeconds(params_.wait_for_work_s);
    return;
  }
  // The way home may be closed only by the margins of surfaces seen long ago: fly it up to
  // where it is too close, see it there, and plan again (once per return attempt).
  if (params_.pose_margin.enabled && params_.approach_back_s > 0.0 && return_stagings_ < params_.max_return_attempts) {
    margin_.assumeFresh(true);
    const planning::CheckedTrajectory fresh =
        planner_.planTo(now, flight_.startState(now, est), {goals.front(), home_yaw_}, options({.free_goal_yaw = true, .relax_heading = true}));
    margin_.assumeFresh(false);
    if (fresh.ok() && flyUpToMargin(now, est, fresh.plan.trajectory, "the way home")) {
      task_ = Task::kNone;  // the return phase flies it
      return_staged_ = true;
      ++return_stagings_;
      return;
    }
  }
  ++return_attempts_;
  note(now, "no way home (" + home_detail + "; the points beside it: " + t.detail + ")");
  if (return_attempts_ < params_.max_return_attempts) {
    return_retry_ = now + fromSeconds(params_.retry_delay_s);
    return;
  }
  // Landing blind where the drone is could put it on an obstacle: hover and hand over.
  phase_ = AgentPhase::kDone;
  note(now, "no way home: hovering; the operator must take over");
  end(now, EndReason::kNoWayHome, "no way home (" + home_detail + "): hovering; the operator must take over");
}

void ExplorationAgent::markBodySpace(const perception::OdometryEstimate& est) {
  // Where the drone's body is, there is no obstacle: depth from pairs carves free space only
  // along the rays of matched pixels, so the space around the drone itself may stay unknown.
  // A pair's depth may also put a stray surface where the drone now hovers (its second view
  // is in the first one's image): left there, the drone cannot plan away from it.
  if (clear_body_pending_ && params_.body_solid_radius_m > 0.0) {
    writer_.writeBodyClear(est.position_W, params_.body_solid_radius_m, est.stamp, odometry_.loopClosures());
  }
  clear_body_pending_ = false;
  if (params_.body_clearance_radius_m <= 0.0) return;
  if (last_body_mark_ && (est.position_W - *last_body_mark_).norm() < params_.body_mark_spacing_m) return;
  // Not a depth image: no timing record.
  writer_.writeTraversed(est.position_W, est.position_W, params_.body_clearance_radius_m, est.stamp, odometry_.loopClosures());
  if (params_.body_solid_radius_m > 0.0) writer_.writeBodyClear(est.position_W, params_.body_solid_radius_m, est.stamp, odometry_.loopClosures());
  last_body_mark_ = est.position_W;
}

bool ExplorationAgent::waitForTracking(TimePoint now, const perception::OdometryEstimate& est) {
  if (!params_.pose_margin.enabled) return false;
  const TrackingRecovery::Outcome outcome =
      tracking_.step(now, est, margin_.blindDistance(), flight_, planner_, neighbours_, map_.map(), home_.z());
  record_.blind_stops = tracking_.stops();
  record_.blind_hover_s = tracking_.hoverS();
  switch (outcome) {
    case TrackingRecovery::Outcome::kFlying: return false;
    case TrackingRecovery::Outcome::kStopped:
      replanAfterStop(now);
      task_ = Task::kNone;
      return true;
    case TrackingRecovery::Outcome::kWaiting: return true;
    case TrackingRecovery::Outcome::kResumed:
      replanFromHover(now, est);
      return false;
  }
  return true;
}

void ExplorationAgent::safetyCheck(TimePoint now, const perception::OdometryEstimate& est) {
  const trajectory::Trajectory& flown = flight_.trajectory();
  if (!safety_.due(now) || !flight_.following() || flown.empty() || now >= flown.end()) return;
  // Only who and since matter for the right of way: no copy of the own trajectory.
  trajectory::PredictedPath own;
  own.uav = static_cast<int>(link_.uavId());
  own.since = flight_.since();
  const trajectory::TrajectoryCheck c =
      safety_.checkRest(now, flown, own, neighbours_, flight_.heldTo() ? *flight_.heldTo() : params_.planner.check, planner_.margin());
  if (c.ok()) return;
  ++record_.safety_stops;
  note(now, "safety stop: " + c.reason);
  replanFromHover(now, est);
}

void ExplorationAgent::replanFromHover(TimePoint now, const perception::OdometryEstimate& est) {
  flight_.hover(est);
  need_plan_ = true;
  next_plan_ = now;
  if (phase_ == AgentPhase::kReturning) {
    return_attempts_ = 0;
    startReturn(now, est);
  }
}

void ExplorationAgent::returnHome(TimePoint now) {
  if (phase_ != AgentPhase::kExploring) return;
  const auto est = odometry_.predicted(now);
  if (!est) return;
  paused_ = false;
  note(now, "operator: return home");
  end(now, EndReason::kOperatorReturn, "the operator sent the drone home before exploration ended");
  startReturn(now, *est);
}

void ExplorationAgent::landNow(TimePoint now) {
  if (phase_ != AgentPhase::kExploring && phase_ != AgentPhase::kReturning) return;
  // The operator takes responsibility for the ground below: no camera has checked it.
  link_.send(VehicleAction::kLand);
  flight_.stopFollowing();
  task_ = Task::kNone;
  phase_ = AgentPhase::kLanding;
  note(now, "operator: land here");
  end(now, EndReason::kOperatorLand, "the operator landed the drone");
}

void ExplorationAgent::setRegion(TimePoint now, const std::optional<planning::GroundRegion>& region) {
  scope_.region = region;
  char text[160];
  if (region) {
    std::snprintf(text, sizeof text, "operator: region x %.1f..%.1f, y %.1f..%.1f assigned", region->min.x(), region->max.x(),
                  region->min.y(), region->max.y());
  } else {
    std::snprintf(text, sizeof text, "operator: region cleared, automatic assignment");
  }
  note(now, text);
  target_changed_ = true;  // replan towards the region now
}

void ExplorationAgent::setTaken(std::set<int> taken) {
  scope_.taken = std::move(taken);
  // Two drones chose the same frontier in one iteration: the one the base node favours keeps it.
  if (task_ == Task::kToFirst && scope_.taken.contains(current_.frontier_id)) target_changed_ = true;
}

trajectory::PredictedPath ExplorationAgent::predictedPath() const {
  trajectory::PredictedPath p;
  p.uav = static_cast<int>(link_.uavId());
  if (const auto est = odometry_.latest()) p.rest_position = est->position_W;
  if (flight_.onTrajectory() && !paused_) p.trajectory = flight_.trajectory();
  p.since = flight_.since();
  return p;
}

fleet::MemberPhase ExplorationAgent::memberPhase() const {
  switch (phase_) {
    case AgentPhase::kWaitLink: return fleet::MemberPhase::kOnGround;
    case AgentPhase::kTakingOff: return fleet::MemberPhase::kTakingOff;
    case AgentPhase::kExploring: return fleet::MemberPhase::kExploring;
    case AgentPhase::kReturning:
    case AgentPhase::kLanding:
    case AgentPhase::kDone: return fleet::MemberPhase::kLeaving;
  }
  return fleet::MemberPhase::kLeaving;
}

std::optional<TimePoint> ExplorationAgent::lastTelemetry() const {
  if (!telemetry_) return std::nullopt;
  return telemetry_->stamp;
}

std::optional<Vec3> ExplorationAgent::position() const {
  const auto est = odometry_.latest();
  if (!est) return std::nullopt;
  return est->position_W;
}

void ExplorationAgent::pause(TimePoint now) {
  if (paused_) return;
  paused_ = true;
  if (const auto est = odometry_.predicted(now)) flight_.hover(*est);
  note(now, "paused by the operator");
}

void ExplorationAgent::resume(TimePoint now) {
  if (!paused_) return;
  paused_ = false;
  replanAfterStop(now);
  note(now, "resumed by the operator");
}

void ExplorationAgent::replanAfterStop(TimePoint now) {
  need_plan_ = true;
  next_plan_ = now;
  // On the way to a first viewpoint or capturing it: the pair starts over from here. A scan
  // is left where it was (its place stays scanned).
  if (task_ == Task::kToFirst || task_ == Task::kCaptureFirst || task_ == Task::kApproach || task_ == Task::kPassage) task_ = Task::kNone;
  if (task_ == Task::kLookAround) {
    task_ = Task::kNone;
    scans_.cancel();
    first_view_.reset();
  }
}

}  // namespace parallax::mission
