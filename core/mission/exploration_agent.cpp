#include "core/mission/exploration_agent.h"

#include <cstdio>

namespace parallax::mission {

ExplorationAgent::ExplorationAgent(VehicleLink& link, perception::Odometry& odometry, perception::DepthEstimator& depth,
                                   exploration::ExplorationMap& map, const geometry::CameraIntrinsics& intrinsics,
                                   const AgentParams& params,
                                   std::shared_ptr<const trajectory::FreeSpaceCostToGo> planning_tables)
    : link_(link), odometry_(odometry),
      ws_(link, map, params, std::move(planning_tables)),
      intake_(link, odometry, ws_),
      mapping_(link, odometry, depth, intrinsics, ws_),
      pairs_(ws_, mapping_),
      recoveries_(ws_),
      returning_(link, ws_, recoveries_),
      targets_(ws_, recoveries_, returning_,
               [this](TimePoint t, const perception::OdometryEstimate& est, std::string_view why) {
                 return startLookAround(t, est, false, why);
               }),
      scans_(params.look_around, ws_.arrival, [this](TimePoint t, const std::string& text) { ws_.note(t, text); },
             [this](TimePoint t, const perception::PairView& first, const perception::PairView& second) {
               mapping_.send(t, first, second, perception::PairKind::kLookAround);
             }),
      tracking_({.max_blind_m = params.pose_margin.max_blind_m,
                 .turn_after_s = params.blind_turn_after_s,
                 .max_wait_s = params.max_blind_wait_s,
                 .blind_growth_per_m = params.pose_margin.blind_growth_per_m,
                 .min_height_above_home_m = params.look_around.min_height_m},
                [this](TimePoint t, const std::string& text) { ws_.note(t, text); }),
      safety_(map.map(), map.esdf(), params.planner.trajectory.limits, params.safety_check_rate_hz, params.separation_yield_horizon_s),
      fleet_member_(link, odometry, intake_, mapping_, ws_) {
  ws_.planner.prepare();
}

void ExplorationAgent::onFrame(const CameraFrame& frame) {
  auto view = [&]() -> std::optional<perception::PairView> {
    const auto pose = odometry_.cameraPoseOfFrame(frame.sequence);
    if (!pose) return std::nullopt;
    return perception::PairView{frame, *pose};
  };
  if (ws_.capture.wants(frame.stamp)) ws_.capture.offer(view());
  const std::optional<Telemetry>& telemetry = intake_.telemetry();
  if (ws_.status.phase == AgentPhase::kTakingOff && !takeoff_view_ && telemetry &&
      telemetry->height_m >= ws_.params.initial_pair_min_height_m) {
    takeoff_view_ = view();
  }
  if (ws_.params.periodic_pair_spacing_m > 0.0 && ws_.status.phase == AgentPhase::kExploring) {
    const auto current = view();
    if (!current) return;
    if (!last_periodic_) {
      last_periodic_ = current;
    } else if ((current->T_W_C_estimate.translation() - last_periodic_->T_W_C_estimate.translation()).norm() >=
               ws_.params.periodic_pair_spacing_m) {
      mapping_.send(frame.stamp, *last_periodic_, *current, perception::PairKind::kPeriodic);
      last_periodic_ = current;
    }
  }
}

void ExplorationAgent::tick(TimePoint now) {
  AgentStatus& status = ws_.status;
  if (status.done()) return;
  const bool crashed = intake_.poll(now, [&](const CameraFrame& f) { onFrame(f); });
  if (crashed) {
    ws_.record.crashed = true;
    status.phase = AgentPhase::kDone;
    ws_.note(now, "the drone crashed; mission over");
    ws_.end(now, EndReason::kCrashed, "the drone crashed");
  }
  if (status.done()) return;
  const auto est = odometry_.predicted(now);
  if (!est) return;
  if (ws_.params.pose_margin.enabled) ws_.margin.update(*est);
  tracking_.observe(*est);
  if (mapping_.followLoopClosures(now)) targets_.forgetFailedStep();
  mapping_.integrate(now);
  if (!watchLink(now, *est)) return;
  switch (status.phase) {
    case AgentPhase::kWaitLink:
      if (link_.linkState().status == LinkStatus::kConnected) {
        ws_.home.position = est->position_W;
        ws_.home.yaw_rad = est->yaw_rad;
        ws_.home.take_off = now;
        link_.send(VehicleAction::kTakeOff);
        status.phase = AgentPhase::kTakingOff;
        ws_.note(now, "take-off");
      }
      break;
    case AgentPhase::kTakingOff: takeOff(now, *est); break;
    case AgentPhase::kExploring:
      if (!waitForTracking(now, *est)) explore(now, *est);
      break;
    case AgentPhase::kReturning:
      if (!waitForTracking(now, *est)) returning_.step(now, *est);
      break;
    case AgentPhase::kLanding:
      if (intake_.telemetry() && intake_.telemetry()->mode == FlightMode::kLanded) {
        ws_.record.landed = true;
        status.phase = AgentPhase::kDone;
        ws_.note(now, "landed");
      }
      break;
    case AgentPhase::kDone: break;
  }
  if (status.phase == AgentPhase::kExploring || status.phase == AgentPhase::kReturning) {
    mapping_.markBodySpace(*est);
    safetyCheck(now, *est);
    const std::optional<Telemetry>& telemetry = intake_.telemetry();
    ws_.flight.control(now, *est, status.paused, telemetry ? telemetry->velocity_W_mps : Vec3::Zero(), ws_.record.commanded);
    ws_.record.estimated.push_back({toSeconds(now), poseFromXyzYaw(est->position_W, est->yaw_rad)});
  }
}

bool ExplorationAgent::watchLink(TimePoint now, const perception::OdometryEstimate& est) {
  AgentStatus& status = ws_.status;
  const bool flying = status.phase == AgentPhase::kExploring || status.phase == AgentPhase::kReturning;
  const bool lost = link_.linkState().status == LinkStatus::kLost;
  if (lost && flying && !status.link_lost) {
    // Commands no longer arrive: the drone brakes on its own command timeout. Planning on
    // would only make trajectories nobody flies; the base node hands the cells over.
    status.link_lost = true;
    ws_.flight.hover(est);
    ws_.note(now, "link lost: the drone brakes to a hover on its command timeout");
  } else if (!lost && status.link_lost) {
    status.link_lost = false;
    ws_.flight.hover(est);  // where it stopped, not where the link went
    replanAfterStop(now);
    ws_.note(now, "link back: replanning from where the drone stopped");
    if (status.phase == AgentPhase::kReturning) returning_.restart(now, est);
  }
  return !status.link_lost;
}

void ExplorationAgent::takeOff(TimePoint now, const perception::OdometryEstimate& est) {
  const std::optional<Telemetry>& telemetry = intake_.telemetry();
  if (!telemetry || telemetry->mode != FlightMode::kFlying) return;
  if (!ws_.capture.waiting() && !ws_.capture.ready()) {
    ws_.capture.captureFrom(now);  // the top of the climb: the second view of the vertical pair
    return;
  }
  const std::optional<perception::PairView> top = ws_.capture.take();
  if (!top) return;
  mapping_.writeClimb(ws_.home.position, est.position_W, est.stamp);
  ws_.home.flight_height_m = est.position_W.z();
  if (takeoff_view_) {
    mapping_.send(now, *top, *takeoff_view_, perception::PairKind::kTakeOff);
    ws_.note(now, "airborne; take-off pair submitted");
  } else {
    ws_.note(now, "airborne; no take-off pair (the climb was too short)");
  }
  ws_.flight.hover(est);
  ws_.status.phase = AgentPhase::kExploring;
  ws_.replan.planAt(now);
  if (ws_.params.look_around.at_take_off) startLookAround(now, est, takeoff_view_.has_value(), "after the take-off pair");
}

bool ExplorationAgent::startLookAround(TimePoint now, const perception::OdometryEstimate& est, bool skip_first,
                                       std::string_view why) {
  if (!scans_.start(now, est, skip_first, ws_.home.position.z(), why, ws_.flight)) return false;
  ws_.record.look_arounds = scans_.scans();
  ws_.status.task = AgentTask::kLookAround;
  ws_.replan.need_plan = false;
  return true;
}

void ExplorationAgent::lookAround(TimePoint now, const perception::OdometryEstimate& est) {
  const LookAroundFlight::Step step = scans_.step(now, est, ws_.replan.need_plan, ws_.flight, ws_.capture, ws_.planner, ws_.neighbours);
  ws_.record.look_around_pairs = scans_.pairs();
  if (step.stop_handled) ws_.replan.need_plan = false;
  if (step.done) ws_.taskDone(now);
}

void ExplorationAgent::explore(TimePoint now, const perception::OdometryEstimate& est) {
  if (ws_.status.paused) return;
  const ReplanTriggers& replan = ws_.replan;
  switch (ws_.status.task) {
    case AgentTask::kNone:
      if (replan.need_plan && now >= replan.next_plan) targets_.planNext(now, est);
      break;
    case AgentTask::kToFirst:
      // Periodic replanning only matters once the map has changed since the last plan.
      if ((replan.need_plan || replan.target_changed ||
           (replan.map_changed && toSeconds(now - replan.plan_time) >= ws_.params.replan_period_s)) &&
          !ws_.flight.arrived(now, est, ws_.arrival)) {
        targets_.planNext(now, est);
        break;
      }
      pairs_.step(now, est);
      break;
    case AgentTask::kCaptureFirst:
    case AgentTask::kToSecond:
    case AgentTask::kCaptureSecond: pairs_.step(now, est); break;
    case AgentTask::kLookAround: lookAround(now, est); break;
    case AgentTask::kApproach:
    case AgentTask::kPassage:
      // A narrow way to a pair's first viewpoint: the pair is flown from there, as the normal
      // planner could not plan it.
      if (ws_.target.narrow && ws_.flight.following() && ws_.flight.arrived(now, est, ws_.arrival)) {
        pairs_.arrivedAtFirst(now);
        break;
      }
      recoveries_.step(now, est);
      break;
    case AgentTask::kEscape: recoveries_.step(now, est); break;
  }
}

bool ExplorationAgent::waitForTracking(TimePoint now, const perception::OdometryEstimate& est) {
  if (!ws_.params.pose_margin.enabled) return false;
  const TrackingRecovery::Outcome outcome =
      tracking_.step(now, est, ws_.margin.blindDistance(), ws_.flight, ws_.planner, ws_.neighbours, ws_.map.map(), ws_.home.position.z());
  ws_.record.blind_stops = tracking_.stops();
  ws_.record.blind_hover_s = tracking_.hoverS();
  switch (outcome) {
    case TrackingRecovery::Outcome::kFlying: return false;
    case TrackingRecovery::Outcome::kStopped:
      replanAfterStop(now);
      ws_.status.task = AgentTask::kNone;
      return true;
    case TrackingRecovery::Outcome::kWaiting: return true;
    case TrackingRecovery::Outcome::kResumed:
      replanFromHover(now, est);
      return false;
  }
  return true;
}

void ExplorationAgent::safetyCheck(TimePoint now, const perception::OdometryEstimate& est) {
  const Flight& flight = ws_.flight;
  const trajectory::Trajectory& flown = flight.trajectory();
  if (!safety_.due(now) || !flight.following() || flown.empty() || now >= flown.end()) return;
  // Only who and since matter for the right of way: no copy of the own trajectory.
  trajectory::PredictedPath own;
  own.uav = static_cast<int>(link_.uavId());
  own.since = flight.since();
  const trajectory::TrajectoryCheck c = safety_.checkRest(now, flown, own, ws_.neighbours,
                                                          flight.heldTo() ? *flight.heldTo() : ws_.params.planner.check,
                                                          ws_.planner.margin());
  if (c.ok()) return;
  ++ws_.record.safety_stops;
  ws_.note(now, "safety stop: " + c.reason);
  replanFromHover(now, est);
}

void ExplorationAgent::replanFromHover(TimePoint now, const perception::OdometryEstimate& est) {
  ws_.flight.hover(est);
  ws_.replan.planAt(now);
  if (ws_.status.phase == AgentPhase::kReturning) returning_.restart(now, est);
}

void ExplorationAgent::replanAfterStop(TimePoint now) {
  ws_.replan.planAt(now);
  // On the way to a first viewpoint or capturing it: the pair starts over from here. A scan
  // is left where it was (its place stays scanned).
  AgentTask& task = ws_.status.task;
  if (task == AgentTask::kToFirst || task == AgentTask::kCaptureFirst || task == AgentTask::kApproach || task == AgentTask::kPassage) {
    task = AgentTask::kNone;
  }
  if (task == AgentTask::kLookAround) {
    task = AgentTask::kNone;
    scans_.cancel();
    pairs_.reset();
  }
}

void ExplorationAgent::returnHome(TimePoint now) {
  if (ws_.status.phase != AgentPhase::kExploring) return;
  const auto est = odometry_.predicted(now);
  if (!est) return;
  ws_.status.paused = false;
  ws_.note(now, "operator: return home");
  ws_.end(now, EndReason::kOperatorReturn, "the operator sent the drone home before exploration ended");
  returning_.start(now, *est);
}

void ExplorationAgent::landNow(TimePoint now) {
  AgentStatus& status = ws_.status;
  if (status.phase != AgentPhase::kExploring && status.phase != AgentPhase::kReturning) return;
  // The operator takes responsibility for the ground below: no camera has checked it.
  link_.send(VehicleAction::kLand);
  ws_.flight.stopFollowing();
  status.task = AgentTask::kNone;
  status.phase = AgentPhase::kLanding;
  ws_.note(now, "operator: land here");
  ws_.end(now, EndReason::kOperatorLand, "the operator landed the drone");
}

void ExplorationAgent::setRegion(TimePoint now, const std::optional<planning::GroundRegion>& region) {
  ws_.scope.region = region;
  char text[160];
  if (region) {
    std::snprintf(text, sizeof text, "operator: region x %.1f..%.1f, y %.1f..%.1f assigned", region->min.x(), region->max.x(),
                  region->min.y(), region->max.y());
  } else {
    std::snprintf(text, sizeof text, "operator: region cleared, automatic assignment");
  }
  ws_.note(now, text);
  ws_.replan.target_changed = true;  // replan towards the region now
}

void ExplorationAgent::setPaused(TimePoint now, bool paused) {
  AgentStatus& status = ws_.status;
  if (status.paused == paused) return;
  status.paused = paused;
  if (paused) {
    if (const auto est = odometry_.predicted(now)) ws_.flight.hover(*est);
    ws_.note(now, "paused by the operator");
  } else {
    replanAfterStop(now);
    ws_.note(now, "resumed by the operator");
  }
}

}  // namespace parallax::mission
